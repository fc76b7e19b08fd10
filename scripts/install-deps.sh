#!/usr/bin/env bash
# Installs the Debian packages the build needs, only when one is missing.
# Runs as root without interaction (CI and fresh developer machines).
set -euo pipefail
pkgs=(cmake g++ make pkg-config libopenmesh-dev libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
      libcli11-dev nlohmann-json3-dev libmeshoptimizer-dev libpng-dev libjpeg-dev
      clang libclang-rt-14-dev libomp-14-dev)  # clang, its libFuzzer and OpenMP runtimes: scripts/fuzz-smoke.sh
pkgs+=(libtinyobjloader-dev)  # the OBJ reader bench/io_bench measures ours against
pkgs+=(libtinygltf-dev)  # glTF in and out (its header, compiled into libbasin_io; JSON by nlohmann-json)
pkgs+=(python3-dev python3-pybind11 pybind11-dev python3-numpy)  # the Python module (python/) and its tests
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
