#!/usr/bin/env bash
# Installs everything nullspace needs to build, test and plot, from Debian 12's
# package archive. Safe to run again; needs root (uses sudo when not root).
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache git pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev
  libgflags-dev libgoogle-glog-dev libunwind-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libnanoflann-dev libopenblas-dev
  libfast-float-dev libhdf5-dev libopenmpi-dev openmpi-bin
  liborocos-kdl-dev liburdfdom-dev libkdl-parser-dev
  clang libclang-rt-14-dev clang-format
  python3 python3-numpy python3-matplotlib
  pybind11-dev python3-dev python3-pytest python3-sklearn
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
  "${missing[@]}" >/dev/null
echo "setup: done"
