#!/usr/bin/env bash
# Runs the test suite built with clang, AddressSanitizer and UndefinedBehaviorSanitizer (build-fuzz/,
# scripts/build-sanitized.sh); any sanitizer report fails the run.
# Usage: scripts/sanitize.sh [--fast]     (--fast: the loader, executor, scheduling, sweep, cache, mesh I/O, CLI and assignment tests)
set -euo pipefail
cd "$(dirname "$0")/.."
filter=()
tests=""
if [ "${1:-}" = "--fast" ]; then
  # Only these files are compiled into the sanitized isoring_tests, which keeps CI's second build short:
  # the engine, the files it reads and writes, the command line and the assignment solvers. The
  # numerical tests (zoomout, orientation, map regions, pictures) run in the Release suite; under ASan
  # they took most of the set's time (600 Lanczos eigenpairs, full zoomout runs).
  tests="test_graph_loader;test_executor;test_sweep;test_persisted;test_mesh_io;test_cli;test_assignment;test_dag_run;test_single_node"
  filter=(-tce="a stop reaches inside the laplacian's Lanczos*")
fi
ISORING_TEST_FILES="$tests" scripts/build-sanitized.sh
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0"
(cd build-fuzz && ./isoring_tests "${filter[@]}")
