#!/usr/bin/env bash
# Runs the test suite built with clang, AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/,
# scripts/build-sanitized.sh); any sanitizer report fails the run.
# Usage: scripts/sanitize.sh [--fast]     (--fast: the loader, executor, scheduling, sweep, mesh I/O, CLI, assignment, picture, zoomout and orientation tests)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build-sanitized.sh
filter=()
if [ "${1:-}" = "--fast" ]; then
  # Three cases took 5 of the set's 10 minutes under ASan (600 Lanczos eigenpairs, two full zoomout
  # runs); they run in the Release suite, and the code they reach is covered here by faster cases.
  filter=(-sf="*test_graph_loader.cpp,*test_executor.cpp,*test_sweep.cpp,*test_mesh_io.cpp,*test_cli.cpp,*test_assignment.cpp,*test_picture.cpp,*test_zoomout.cpp,*test_dag_run.cpp,*test_orientation.cpp,*test_map_regions.cpp"
          -tce="a stop reaches inside the laplacian's Lanczos*,zoomout node: a mesh with half its faces turned over*,alternatives node: two maps labelled as hypotheses*")
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0"
(cd build-fuzz && ./isoring_tests "${filter[@]}")
