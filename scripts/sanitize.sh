#!/usr/bin/env bash
# Builds isoring with clang, AddressSanitizer and UndefinedBehaviorSanitizer (and the libFuzzer targets)
# into build-fuzz/ and runs the test suite under them; any sanitizer report fails the run.
# Usage: scripts/sanitize.sh [--fast]     (--fast: the loader, executor, sweep, mesh I/O, CLI and assignment tests)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/apt-install.sh clang libclang-rt-14-dev  # the sanitizer and libFuzzer runtimes come apart from clang
# -O1: fast enough to run the tests, quick to compile; -g1: line numbers in reports.
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DISORING_FUZZ=ON >/dev/null
cmake --build build-fuzz -j"$(nproc)"
filter=()
if [ "${1:-}" = "--fast" ]; then
  filter=(-sf="*test_graph_loader.cpp,*test_executor.cpp,*test_sweep.cpp,*test_mesh_io.cpp,*test_cli.cpp,*test_assignment.cpp")
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd build-fuzz && ./isoring_tests "${filter[@]}")
