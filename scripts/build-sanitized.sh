#!/usr/bin/env bash
# Builds isoring with clang, AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer coverage into
# build-fuzz/: the one configuration scripts/sanitize.sh and scripts/fuzz.sh share.
# Usage: scripts/build-sanitized.sh [TARGET...]     (default: everything)
# ISORING_TEST_FILES (environment): the test files to build into isoring_tests (empty: all).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/apt-install.sh clang libclang-rt-14-dev  # the sanitizer and libFuzzer runtimes come apart from clang
# -O1: fast enough to run the tests, quick to compile; -g1: line numbers in reports.
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DISORING_FUZZ=ON \
    -DISORING_WITH_PYTHON=OFF -DISORING_WITH_MPI=OFF -DISORING_TEST_FILES="${ISORING_TEST_FILES:-}" >/dev/null
if [ $# -gt 0 ]; then
  cmake --build build-fuzz -j"$(nproc)" --target "$@"
else
  cmake --build build-fuzz -j"$(nproc)"
fi
