#!/usr/bin/env bash
# Installs the Debian packages tubeswarm needs, only those that are missing.
set -euo pipefail

# What the main job (tools/main.sh: build the executable and the renderer, render and plot the compare) needs.
packages=(
  build-essential cmake pkg-config
  libbox2d-dev libeigen3-dev libyaml-cpp-dev libyaml-dev libmuparser-dev
  libcli11-dev nlohmann-json3-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core ffmpeg
  python3 python3-matplotlib
  libhdf5-dev libboost-dev
)
# What the tests add (tools/test.sh): GoogleTest and the benchmarks, clang's sanitizers and fuzzer, the Python
# module and its tests, and a Slurm cluster to start. `tools/install-deps.sh --main` leaves them out.
if [ "${1:-}" != "--main" ]; then
  packages+=(
    libgtest-dev libbenchmark-dev
    clang libclang-rt-14-dev libomp-14-dev
    pybind11-dev python3-numpy python3-pytest python3-pandas python3-scipy python3-cvxopt python3-h5py
    slurm-wlm munge
  )
fi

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
