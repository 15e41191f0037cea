#!/usr/bin/env bash
# Installs what the build needs, builds the release preset and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
# The thread tests again under ThreadSanitizer (only raster_tests is built,
# and ctest runs only the `threads` test: see the tsan presets).
cmake --preset tsan
cmake --build --preset tsan
ctest --preset tsan
