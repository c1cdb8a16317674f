#!/usr/bin/env bash
# Sets up (scripts/setup.sh), builds and runs the whole test suite through ctest.
# Tests that need ../shared/data skip with a message when it is not beside the repository; the
# Chromium test skips without chromium, except under CI (CI set), where it fails.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
scripts/apt-install.sh chromium  # tests/test_report.cpp opens the HTML reports in headless Chromium
ctest --test-dir build --output-on-failure -j"$(nproc)"
