#!/usr/bin/env bash
# Installs the Debian 12 packages Raster builds and tests with (run as root).
#   --llvmpipe  also Mesa's OSMesa (llvmpipe), for the
#               optional reference renderer bench/llvmpipe and its parity test
set -euo pipefail
# clang and libclang-rt-14-dev: libFuzzer and its sanitizer runtimes (tools/fuzz.sh);
# clang-format: the layout check (tools/check-format.sh). libdeflate-dev: the PNG
# writer's CRC-32 and Adler-32 and its small mode. python3-numpy: the .npy
# tests read our files back with numpy.load; openexr: its exrmaketiled decodes our
# OpenEXR files through OpenEXR itself (both tests skip without them).
# libtinygltf-dev: the glTF 2.0 reader (raster/scene/gltf.cpp).
packages=(cmake ninja-build g++ pkgconf libglm-dev libstb-dev libbenchmark-dev doctest-dev nlohmann-json3-dev
  zlib1g-dev libdeflate-dev libtinyexr-dev libtinygltf-dev python3-numpy openexr clang libclang-rt-14-dev clang-format)
# The Python package (python/, built by the python preset) and its pytest suite;
# pip and setuptools for `pip install --no-build-isolation ./python`; Dask
# distributed for examples/dask_render.py and its test.
packages+=(python3-dev pybind11-dev python3-pytest python3-pip python3-setuptools python3-distributed)
for arg in "$@"; do
  case "$arg" in
    --llvmpipe) packages+=(libosmesa6-dev) ;;
    *) echo "install-deps.sh: unknown option '$arg' (expected --llvmpipe)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
