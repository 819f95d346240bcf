#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) into build-fuzz/ and runs each for SECONDS (default
# 60): scene_fuzzer on the scene loader, seeded by scenes/ and tests/bad_scenes/, and beside it sweep_spec_fuzzer
# on the sweep spec reader and planner, seeded by scenes/sweeps/ (its specs) and tests/bad_scenes/. A second
# argument runs only that target. New inputs go to build-fuzz/corpus*/; a crash or hang is written to
# build-fuzz/ and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
# `tools/fuzz.sh --build` builds both targets and runs nothing (tools/test.sh builds them beside other work).
if [ "${1:-}" = "--build" ]; then
  build_only=1 seconds=0 only=
else
  build_only=0 seconds=${1:-60} only=${2:-}
fi
targets=(scene_fuzzer sweep_spec_fuzzer)
if [ -n "$only" ]; then
  case $only in
    scene_fuzzer | sweep_spec_fuzzer) targets=("$only") ;;
    *) echo "tools/fuzz.sh: no fuzzer '$only' (scene_fuzzer or sweep_spec_fuzzer)" >&2; exit 2 ;;
  esac
fi
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUBESWARM_FUZZ=ON \
  -DTUBESWARM_BUILD_TESTS=OFF -DTUBESWARM_BUILD_BENCHMARKS=OFF -DTUBESWARM_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}" >/dev/null
[ "$build_only" = 1 ] && exit 0
# -timeout: an input that takes longer than 30 s counts as a hang (a valid 400 m tube takes 3.5 s under the
# sanitizers alone, and more than 10 s on a loaded machine); -rss_limit_mb bounds memory. The targets run side
# by side, one a core, each printing its end when both are done.
fuzz() {
  local target=$1 corpus=$2
  shift 2
  mkdir -p "$corpus"
  { echo "== $target, $seconds s"
    "build-fuzz/$target" "$corpus" "$@" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -max_len=8192 \
      -artifact_prefix=build-fuzz/ -print_final_stats=1 2>&1 | tail -n 12; } >"build-fuzz/$target.log"
}
pids=()
for target in "${targets[@]}"; do
  case $target in
    scene_fuzzer) fuzz scene_fuzzer build-fuzz/corpus scenes tests/bad_scenes & ;;
    sweep_spec_fuzzer) fuzz sweep_spec_fuzzer build-fuzz/corpus-sweep scenes/sweeps scenes/sweeps/safety tests/bad_scenes & ;;
  esac
  pids+=($!)
done
status=0
for k in "${!pids[@]}"; do
  wait "${pids[$k]}" || status=1
  cat "build-fuzz/${targets[$k]}.log"
done
exit $status
