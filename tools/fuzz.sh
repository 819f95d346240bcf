#!/usr/bin/env bash
# Builds the scene loader's libFuzzer target with clang (ASan + UBSan) into build-fuzz/ and runs it for
# SECONDS (default 60) on the seed corpus: scenes/ and tests/bad_scenes/ (the bad scenes of the tests).
# New inputs go to build-fuzz/corpus; a crash or hang is written to build-fuzz/ and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUBESWARM_FUZZ=ON \
  -DTUBESWARM_BUILD_TESTS=OFF -DTUBESWARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target scene_fuzzer >/dev/null
mkdir -p build-fuzz/corpus
# -timeout: a scene that takes longer than 30 s to load counts as a hang (a valid 400 m tube takes 3.5 s under
# the sanitizers alone, and more than 10 s on a loaded machine); -rss_limit_mb bounds memory.
build-fuzz/scene_fuzzer build-fuzz/corpus scenes tests/bad_scenes \
  -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -max_len=8192 \
  -artifact_prefix=build-fuzz/ -print_final_stats=1 2>&1 | tail -n 12
