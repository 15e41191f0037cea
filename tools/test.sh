#!/usr/bin/env bash
# Installs what the build needs (with Mesa's OSMesa, so the llvmpipe parity
# test is built and registered), checks the C++ layout (tools/check-format.sh),
# then builds and tests, in turn:
# - the release preset: the suite once per ISA the CPU has, the thread,
#   allocation, demo and llvmpipe parity tests;
# - the scalar preset (SIMD backends compiled out, RASTER_SIMD=OFF);
# - the python preset: the Python package (python/) and its pytest suite,
#   with Debian's /usr/bin/python3;
# - the consumer test: install, find_package and pkg-config builds of
#   tests/consumer/ against the static release build and one shared build;
# - the thread tests under ThreadSanitizer (the tsan preset builds only
#   raster_tests, and ctest runs only the `threads` test);
# - the whole suite under ASan + UBSan (the asan preset);
# - each libFuzzer target for a short bound (tools/fuzz.sh; run it with a
#   larger SECONDS for a real fuzzing session).
# ctest runs as many tests at once as there are cores: each test works in
# its own temporary folder.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step's start, in seconds since this script's, so that the CI log shows
# where its time goes (the budget: README, after the two commands).
stage() { echo "== tools/test.sh at $SECONDS s: $*"; }
stage dependencies
bash tools/install-deps.sh --llvmpipe
bash tools/check-format.sh
cmake --preset release -DRASTER_BUILD_LLVMPIPE=ON
cmake --preset scalar
cmake --preset python
for preset in release scalar python; do
  stage "build $preset"
  cmake --build --preset "$preset"
  stage "test $preset"
  ctest --preset "$preset" -j "$(nproc)"
done
stage "consumer test"
bash tools/consumer-test.sh build build-shared
for preset in tsan asan; do
  stage "build $preset"
  cmake --preset "$preset"
  cmake --build --preset "$preset"
  stage "test $preset"
  ctest --preset "$preset" -j "$(nproc)"
done
stage fuzz
bash tools/fuzz.sh "${RASTER_FUZZ_SECONDS:-60}"
stage done
