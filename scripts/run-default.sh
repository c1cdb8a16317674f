#!/usr/bin/env bash
# Sets up (scripts/setup.sh), builds and runs the default job: the paper graph on a procedural
# near-isometric pair (a creature and its bent copy, identity ground truth), printing the results.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
./build/isoring run graphs/paper.yaml --out runs/default "$@"
