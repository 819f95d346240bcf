#!/usr/bin/env bash
# Installs the Debian packages tubeswarm needs, only those that are missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libbox2d-dev libeigen3-dev libyaml-cpp-dev libyaml-dev libmuparser-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev libomp-14-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core ffmpeg
  python3 python3-matplotlib
  pybind11-dev python3-numpy python3-pytest python3-pandas python3-scipy python3-cvxopt
  libhdf5-dev python3-h5py
  libboost-dev
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "tubeswarm: installing ${missing[*]}" >&2
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
