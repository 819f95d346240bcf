#!/usr/bin/env bash
# Configures and builds tubeswarm into build/ (Release), using both cores. Without arguments everything:
# the tests, the benchmarks and the Python module too. `tools/build.sh --main` only what the main job runs
# (the executable, the renderer and the trajectory writer it loads), without configuring the tests, so that
# GoogleTest, Google Benchmark and pybind11 need not be installed (tools/install-deps.sh --main).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--main" ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTUBESWARM_BUILD_TESTS=OFF -DTUBESWARM_BUILD_BENCHMARKS=OFF \
    -DTUBESWARM_BUILD_PYTHON=OFF >/dev/null
  cmake --build build -j "$(nproc)" --target tubeswarm tubeswarm_render tubeswarm_trajectories
else
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTUBESWARM_BUILD_TESTS=ON -DTUBESWARM_BUILD_BENCHMARKS=ON \
    -DTUBESWARM_BUILD_PYTHON=ON >/dev/null
  cmake --build build -j "$(nproc)"
fi
