#!/usr/bin/env bash
# Installs what the build needs (with Mesa's OSMesa, so the llvmpipe parity
# test is built and registered), builds the release preset and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --llvmpipe
cmake --preset release -DRASTER_BUILD_LLVMPIPE=ON
cmake --build --preset release
ctest --preset release
