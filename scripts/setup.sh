#!/usr/bin/env bash
# Installs the Debian packages the build needs (when missing) and builds isoring in Release.
# Usage: scripts/setup.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

scripts/apt-install.sh build-essential cmake ccache libtbb-dev libopenmesh-dev libeigen3-dev libyaml-cpp-dev \
    libfmt-dev doctest-dev libcli11-dev nlohmann-json3-dev libcgal-dev libspectra-dev \
    libpng-dev libosmesa6-dev libnanoflann-dev pybind11-dev python3-dev python3-numpy python3-pandas \
    libopenmpi-dev openmpi-bin

# The Python module is built for Debian's python3 (the one python3-numpy is for), whatever else is on PATH.
python_args=()
[ -x /usr/bin/python3 ] && python_args=(-DPython_EXECUTABLE=/usr/bin/python3)
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${python_args[@]}"
cmake --build "$build_dir" -j"$(nproc)"
