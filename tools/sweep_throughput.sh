#!/usr/bin/env bash
# Throughput of `tubeswarm sweep` (docs/sweeps.md): a 1,000-run sweep of the paper's scenario through the
# local executor on every core, the fixed cost per run (a run of one step: process start, scene load,
# outputs), and, if SLURM_CONF names a running cluster (tools/slurm_cluster.sh start DIR), the same
# 100-run sweep through Slurm and locally. With a second executable (an earlier build), only the 1,000-run
# sweep on every core, timed for each executable in turn, twice, after a check that the cores are free.
#   tools/sweep_throughput.sh [EXE [OTHER_EXE]]
set -euo pipefail
exe=$(realpath "${1:-build/tubeswarm}")
other=${2:+$(realpath "$2")}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

spec() {  # spec NAME RUNS DURATION: RUNS runs of the paper scene, 20 repetitions a point
  local values="" points=$(( $2 / 20 ))
  for ((k = 0; k < points; k++)); do values+="${values:+, }$(echo "scale=3; 8 * $k / $points" | bc)"; done
  printf 'scene: %s/scenes/paper_narrow.yaml\nset: {simulation.duration: %s}\ngrid: {controller.k4: [%s]}\nrepetitions: 20\n' \
    "$root" "$3" "$values" >"$work/$1.yaml"
}
timed() {  # timed LABEL RUNS COMMAND...: wall time and runs per second
  local label=$1 runs=$2
  shift 2
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1 || true
  end=$(date +%s.%N)
  echo "$label: $runs runs in $(echo "$end - $start" | bc -l | xargs printf '%.1f') s, $(echo "$runs / ($end - $start)" | bc -l | xargs printf '%.1f') runs/s"
}

spin() {  # the brief's check that both cores are free: two loops at once take as long as one alone
  local one two
  one=$( { /usr/bin/time -f %e bash -c 'for((i=0;i<3000000;i++));do :;done'; } 2>&1 )
  two=$( { for i in 1 2; do /usr/bin/time -f %e bash -c 'for((i=0;i<3000000;i++));do :;done' & done; wait; } 2>&1 | tr '\n' ' ')
  echo "spin loop: $one s alone, $two s two at once"
}

echo "cores: $(nproc)"
spec paper 1000 30
if [ -n "$other" ]; then
  spin
  for round in 1 2; do
    for e in "$exe" "$other"; do
      rm -rf "$work/a"
      timed "round $round, $e, paper scenario (30 s), --jobs $(nproc)" 1000 "$e" sweep "$work/paper.yaml" --out "$work/a" -q
    done
  done
  spin
  exit 0
fi
timed "local, paper scenario (30 s), --jobs $(nproc)" 1000 "$exe" sweep "$work/paper.yaml" --out "$work/a" -q
timed "local, paper scenario (30 s), --jobs 1" 1000 "$exe" sweep "$work/paper.yaml" --out "$work/b" -q --jobs 1
spec fixed 1000 0.01
timed "local, one step a run (the fixed cost), --jobs 1" 1000 "$exe" sweep "$work/fixed.yaml" --out "$work/c" -q --jobs 1
# The sweep's own part: a resumed sweep with every run done (manifest, tables, plots).
timed "resume of the 1000-run sweep, nothing to run" 1000 "$exe" sweep "$work/paper.yaml" --out "$work/a" -q

if [ -n "${SLURM_CONF:-}" ] && sinfo >/dev/null 2>&1; then
  spec hundred 100 30
  timed "slurm, paper scenario (30 s), default tasks" 100 "$exe" sweep "$work/hundred.yaml" --out "$work/s" -q --executor slurm
  timed "slurm, the same, --runs-per-task 50 (two tasks)" 100 "$exe" sweep "$work/hundred.yaml" --out "$work/s2" -q --executor slurm --runs-per-task 50
  timed "local, the same 100 runs" 100 "$exe" sweep "$work/hundred.yaml" --out "$work/l" -q
  cmp -s "$work/s/points.csv" "$work/l/points.csv" && echo "points.csv: slurm and local identical"
fi
