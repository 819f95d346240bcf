#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) into build-fuzz/ and runs each for SECONDS (default
# 60): scene_fuzzer on the scene loader, seeded by scenes/ and tests/bad_scenes/, then sweep_spec_fuzzer on
# the sweep spec reader and planner, seeded by scenes/sweeps/ (its specs) and tests/bad_scenes/. A second
# argument runs only that target. New inputs go to build-fuzz/corpus*/; a crash or hang is written to
# build-fuzz/ and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
only=${2:-}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUBESWARM_FUZZ=ON \
  -DTUBESWARM_BUILD_TESTS=OFF -DTUBESWARM_BUILD_BENCHMARKS=OFF -DTUBESWARM_BUILD_PYTHON=OFF >/dev/null
# -timeout: an input that takes longer than 30 s counts as a hang (a valid 400 m tube takes 3.5 s under the
# sanitizers alone, and more than 10 s on a loaded machine); -rss_limit_mb bounds memory.
fuzz() {
  local target=$1 corpus=$2
  shift 2
  cmake --build build-fuzz -j "$(nproc)" --target "$target" >/dev/null
  mkdir -p "$corpus"
  echo "== $target, $seconds s"
  "build-fuzz/$target" "$corpus" "$@" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -max_len=8192 \
    -artifact_prefix=build-fuzz/ -print_final_stats=1 2>&1 | tail -n 12
}
if [ -z "$only" ] || [ "$only" = scene_fuzzer ]; then fuzz scene_fuzzer build-fuzz/corpus scenes tests/bad_scenes; fi
if [ -z "$only" ] || [ "$only" = sweep_spec_fuzzer ]; then
  fuzz sweep_spec_fuzzer build-fuzz/corpus-sweep scenes/sweeps scenes/sweeps/safety tests/bad_scenes
fi
