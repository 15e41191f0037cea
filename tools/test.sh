#!/usr/bin/env bash
# Installs what the build needs, builds the release preset and runs every test,
# then the consumer test: install, find_package and pkg-config builds of
# tests/consumer/ against the static release build and one shared build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
bash tools/consumer-test.sh build build-shared
