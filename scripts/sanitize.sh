#!/usr/bin/env bash
# Runs the test suite built with clang, AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/,
# scripts/build-sanitized.sh); any sanitizer report fails the run.
# Usage: scripts/sanitize.sh [--fast]     (--fast: the loader, executor, scheduling, sweep, cache, mesh I/O, CLI, assignment, picture, zoomout and orientation tests)
set -euo pipefail
cd "$(dirname "$0")/.."
filter=()
tests=""
if [ "${1:-}" = "--fast" ]; then
  # Only these files are compiled into the sanitized isoring_tests, which keeps CI's second build short.
  tests="test_graph_loader;test_executor;test_sweep;test_persisted;test_mesh_io;test_cli;test_assignment;test_picture;test_zoomout;test_dag_run;test_orientation;test_map_regions"
  # Three cases took 5 of the set's 10 minutes under ASan (600 Lanczos eigenpairs, two full zoomout
  # runs); they run in the Release suite, and the code they reach is covered here by faster cases.
  filter=(-tce="a stop reaches inside the laplacian's Lanczos*,zoomout node: a mesh with half its faces turned over*,alternatives node: two maps labelled as hypotheses*")
fi
ISORING_TEST_FILES="$tests" scripts/build-sanitized.sh
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0"
(cd build-fuzz && ./isoring_tests "${filter[@]}")
