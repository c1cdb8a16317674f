#!/usr/bin/env bash
# Runs the executor and sweep tests (--all: the whole suite) under ThreadSanitizer (gcc), linked with
# a oneTBB built with ThreadSanitizer too. Debian's libtbb is not instrumented, so TSan cannot see the
# ordering its atomics give and reports false races on data handed along flow-graph edges; the same
# oneTBB release as Debian's (2021.8.0) is fetched from Debian's archive, checked and built once into
# build-tsan/onetbb. Any report fails the run.   Usage: scripts/tsan.sh [--all]
set -euo pipefail
cd "$(dirname "$0")/.."
version=2021.8.0
sha256=7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef
tbb=build-tsan/onetbb
scripts/apt-install.sh curl xz-utils
if [ ! -f "$tbb/install/lib/cmake/TBB/TBBConfig.cmake" ]; then
  mkdir -p "$tbb"
  tarball="$tbb/onetbb_$version.orig.tar.xz"
  [ -f "$tarball" ] || curl -sSfL -o "$tarball" "http://deb.debian.org/debian/pool/main/o/onetbb/onetbb_$version.orig.tar.xz"
  echo "$sha256  $tarball" | sha256sum -c --quiet
  tar -xf "$tarball" -C "$tbb"
  cmake -S "$tbb/oneTBB-$version" -B "$tbb/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
      -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DCMAKE_INSTALL_PREFIX="$PWD/$tbb/install"
  cmake --build "$tbb/build" -j"$(nproc)"
  cmake --install "$tbb/build"
fi
# CGAL is left out: it adds minutes of TSan compile time and no threads.
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISORING_TSAN=ON -DISORING_WITH_CGAL=OFF \
    -DTBB_DIR="$PWD/$tbb/install/lib/cmake/TBB"
cmake --build build-tsan -j"$(nproc)" --target isoring_tests
filter=(-sf="*test_executor.cpp,*test_sweep.cpp")
[ "${1:-}" = "--all" ] && filter=()
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
(cd build-tsan && ./isoring_tests "${filter[@]}")
