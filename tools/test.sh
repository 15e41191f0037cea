#!/usr/bin/env bash
# Installs what the build needs, builds the release preset and runs every
# test, then the whole suite again under ASan + UBSan (the asan preset), then
# each libFuzzer target for a short bound (tools/fuzz.sh; run it with a larger
# SECONDS for a real fuzzing session).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
cmake --preset asan
cmake --build --preset asan
ctest --preset asan
bash tools/fuzz.sh "${RASTER_FUZZ_SECONDS:-60}"
