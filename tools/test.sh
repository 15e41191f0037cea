#!/usr/bin/env bash
# Installs what the build needs (with Mesa's OSMesa, so the llvmpipe parity
# test is built and registered), then builds and runs every test twice: the
# release preset (the suite once per ISA the CPU has, and the parity test) and
# the scalar preset (SIMD backends compiled out, RASTER_SIMD=OFF); then the
# consumer test: install, find_package and pkg-config builds of
# tests/consumer/ against the static release build and one shared build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh --llvmpipe
cmake --preset release -DRASTER_BUILD_LLVMPIPE=ON
cmake --preset scalar
for preset in release scalar; do
  cmake --build --preset "$preset"
  ctest --preset "$preset"
done
bash tools/consumer-test.sh build build-shared
# The thread tests again under ThreadSanitizer (only raster_tests is built,
# and ctest runs only the `threads` test: see the tsan presets).
cmake --preset tsan
cmake --build --preset tsan
ctest --preset tsan
