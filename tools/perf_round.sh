#!/usr/bin/env bash
# The rows of docs/performance.md's first table, for two builds side by side in one run: the 10,000-robot
# step against Box2D alone on one and two threads, the 720p frame of wide_10k, the paper's compare, the
# paper's run beside its floor, and a 1,000-run sweep. Each pair alternates OLD and NEW, so that the
# machine's drift falls on both. First the two-loop check that both cores are free.
#   tools/perf_round.sh OLD/tubeswarm NEW/tubeswarm [NEW_SETTING ...]
# NEW_SETTING: --set overrides given to NEW's bench only (say controller.kde_method=fast). ROUNDS=N: N pairs
# of each row (2 by default).
# Bash, awk and Debian's /usr/bin/python3 (for reading JSON).
set -euo pipefail
old=$(realpath "$1") new=$(realpath "$2")
shift 2
extra=()
for s in "$@"; do extra+=(--set "$s"); done
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

spin() { local i; for ((i = 0; i < 3000000; i++)); do :; done; }
spin_check() {
  local t0 t1
  t0=$EPOCHREALTIME; spin; t1=$EPOCHREALTIME
  local alone; alone=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  ( t0=$EPOCHREALTIME; spin; awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f\n", b - a }' >"$work/s1" ) &
  ( t0=$EPOCHREALTIME; spin; awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f\n", b - a }' >"$work/s2" ) &
  wait
  echo "cores at $(date +%H:%M): one spin loop ${alone} s alone, $(cat "$work/s1") s and $(cat "$work/s2") s two at once"
}
spin_check

# bench EXE THREADS [SET...]: step / Box2D alone (median of 3 repeats) and the step [ms]
bench() {
  local exe=$1 threads=$2
  shift 2
  "$exe" bench scenes/wide_10k.yaml --steps 200 --threads "$threads" "$@" | $py -c '
import json, sys
j = json.load(sys.stdin)
print("%.2f (step %.2f ms, Box2D alone %.2f ms, density %.2f ms)" % (j["spread"]["step_over_box2d"]["median"],
      1e3 * j["wall_seconds"] / j["steps"], 1e3 * j["box2d_only_seconds"] / j["steps"],
      1e3 * j["stage_seconds"]["density"] / j["steps"]))'
}
rounds=${ROUNDS:-2}  # pairs of each row; ROUNDS=1 halves the run
for threads in 1 2; do
  for ((round = 1; round <= rounds; round++)); do
    echo "10k, $threads thread(s), step / Box2D alone, round $round: old $(bench "$old" $threads) | new $(bench "$new" $threads ${extra[@]+"${extra[@]}"})"
  done
done

# The density methods of NEW side by side (docs/performance.md, the density methods).
echo "10k, 1 thread, NEW under kde_method cutoff: $(bench "$new" 1 --set controller.kde_method=cutoff) | fast: $(bench "$new" 1 --set controller.kde_method=fast)"

frame() {  # frame EXE: render.ms_per_frame.render of a 1 s render of wide_10k at 720p
  rm -rf "$work/r"
  "$1" render scenes/wide_10k.yaml --duration 1 --out "$work/r" -q >/dev/null 2>&1
  $py -c 'import json, sys; print("%.1f ms" % json.load(open(sys.argv[1]))["render"]["ms_per_frame"]["render"])' "$work/r/summary.json"
}
for ((round = 1; round <= rounds; round++)); do echo "720p frame of wide_10k, round $round: old $(frame "$old") | new $(frame "$new")"; done

seconds() {  # seconds COMMAND...: the whole command's wall time
  local t0=$EPOCHREALTIME
  "$@" >/dev/null 2>&1
  awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f s", b - a }'
}
for ((round = 1; round <= rounds; round++)); do
  rm -rf "$work/c"
  o=$(seconds "$old" compare scenes/paper_narrow.yaml --out "$work/c" -q)
  rm -rf "$work/c"
  n=$(seconds "$new" compare scenes/paper_narrow.yaml --out "$work/c" -q)
  echo "compare scenes/paper_narrow.yaml, whole command, round $round: old $o | new $n"
done

echo "the paper's run beside its floor (tools/run_floor.sh, medians of $((5 * rounds))):"
tools/run_floor.sh -n $((5 * rounds)) "$old" "$new" scenes/paper_narrow.yaml | sed 's/^/  /'

for ((round = 1; round <= rounds; round++)); do
  rm -rf "$work/k"
  o=$(seconds "$old" sweep scenes/sweeps/paper_k4_1000.yaml --out "$work/k" -q --jobs 2)
  rm -rf "$work/k"
  n=$(seconds "$new" sweep scenes/sweeps/paper_k4_1000.yaml --out "$work/k" -q --jobs 2)
  echo "1,000-run sweep of the paper scene, --jobs 2, round $round: old $o | new $n"
done
spin_check
