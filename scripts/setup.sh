#!/usr/bin/env bash
# Installs the Debian packages the build needs (when missing) and builds isoring in Release.
# Usage: scripts/setup.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

scripts/apt-install.sh build-essential cmake ccache libtbb-dev libopenmesh-dev libeigen3-dev libyaml-cpp-dev \
    libfmt-dev doctest-dev libcli11-dev nlohmann-json3-dev libcgal-dev libspectra-dev \
    libpng-dev libosmesa6-dev libnanoflann-dev

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$(nproc)"
