#!/usr/bin/env bash
# Installs the Debian 12 packages Raster builds and tests with (run as root).
set -euo pipefail
# clang and libclang-rt-14-dev: libFuzzer and its sanitizer runtimes (tools/fuzz.sh).
packages=(cmake ninja-build g++ libglm-dev libstb-dev libbenchmark-dev doctest-dev nlohmann-json3-dev
  clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
