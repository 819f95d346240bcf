#!/usr/bin/env bash
# A scene's whole `run` process beside its floor: what starting the process, loading the scene and Box2D
# stepping the same bodies alone (bench's box2d_only_seconds: the velocities the run commanded, no
# controller, no metrics, no outputs) take. All measured here, medians of N rounds after one warm-up:
#   run      `EXE run SCENE -q --out DIR`, the whole process
#   start    `EXE --help`, the whole process (start-up and exit, nothing loaded)
#   load     `EXE validate SCENE` minus start (loading and checking the scene)
#   box2d    box2d_only_seconds of `EXE bench SCENE --repeat 1`, one per round
#   floor    start + load + box2d, and run / floor
# Given several executables (an older build, say), their commands alternate within each round, so that the
# machine's drift falls on all of them alike. First a check that both cores are free: two spin loops at once
# should each take about as long as one alone. Pure bash and awk (bash's EPOCHREALTIME clock): no python.
# Usage: tools/run_floor.sh [-n N] [EXECUTABLE ...] [SCENE.yaml]
#        (default: N = 10, build/tubeswarm, scenes/paper_narrow.yaml; SPIN_ITERATIONS=3000000 the spin loop)
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=10
exes=()
scene=scenes/paper_narrow.yaml
while [ $# -gt 0 ]; do
  case $1 in
    -n) rounds=$2; shift 2 ;;
    *.yaml) scene=$1; shift ;;
    *) exes+=("$1"); shift ;;
  esac
done
[ ${#exes[@]} -gt 0 ] || exes=(build/tubeswarm)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now_us() { local t=$EPOCHREALTIME; echo $((10#${t/./})); }  # [us] wall clock, no process started
spin() { local i; for ((i = 0; i < ${SPIN_ITERATIONS:-3000000}; i++)); do :; done; }
spin_seconds() { local t0; t0=$(now_us); spin; echo $(( $(now_us) - t0 )) > "$1"; }
spin_seconds "$work/alone"
spin_seconds "$work/a" & spin_seconds "$work/b" & wait
awk -v alone="$(cat "$work/alone")" -v a="$(cat "$work/a")" -v b="$(cat "$work/b")" 'BEGIN {
  both = a > b ? a : b
  printf "cores: one spin loop %.2f s, two at once %.2f s each at most (%s)\n", alone / 1e6, both / 1e6,
         both < 1.15 * alone ? "both cores free" : "the second core is busy: figures are not comparable"
}'

# Whole-process wall time of one command [us], its output discarded.
timed() {
  local t0 t1
  t0=$(now_us)
  "$@" > /dev/null
  t1=$(now_us)
  echo $((t1 - t0))
}

for ((k = 0; k <= rounds; k++)); do  # round 0 warms the page cache and is not counted
  for e in "${!exes[@]}"; do
    exe=${exes[$e]}
    rm -rf "$work/run"
    help=$(timed "$exe" --help)
    validate=$(timed "$exe" validate "$scene")
    run=$(timed "$exe" run "$scene" -q --out "$work/run")
    json=$("$exe" bench "$scene" --repeat 1)
    box2d=$(grep -o '"box2d_only_seconds":[-0-9.eE+][-0-9.eE+]*' <<< "$json" | head -1 | cut -d: -f2)  # the top-level field
    [ -n "$box2d" ] || { echo "run_floor.sh: no box2d_only_seconds in bench's JSON: $json" >&2; exit 1; }
    if [ "$k" -gt 0 ]; then
      echo "$help" >> "$work/help.$e"
      echo "$validate" >> "$work/validate.$e"
      echo "$run" >> "$work/run.$e"
      awk -v s="$box2d" 'BEGIN { printf "%.0f\n", s * 1e6 }' >> "$work/box2d.$e"
    fi
  done
done

median() { sort -n "$1" | awk '{ v[NR] = $1 } END { print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
range() { sort -n "$1" | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%.1f-%.1f", lo / 1e3, hi / 1e3 }'; }

echo
echo "$scene, medians of $rounds rounds [ms] (min-max)"
echo
echo "| executable | run | start (--help) | load (validate - start) | Box2D alone | floor | run / floor |"
echo "|---|---|---|---|---|---|---|"
for e in "${!exes[@]}"; do
  # load is the difference of two medians, so it has no range of its own
  awk -v exe="${exes[$e]}" -v run="$(median "$work/run.$e")" -v help="$(median "$work/help.$e")" \
      -v validate="$(median "$work/validate.$e")" -v box2d="$(median "$work/box2d.$e")" \
      -v run_range="$(range "$work/run.$e")" -v help_range="$(range "$work/help.$e")" \
      -v box2d_range="$(range "$work/box2d.$e")" 'BEGIN {
    load = validate - help
    floor = help + load + box2d
    printf "| %s | %.1f (%s) | %.1f (%s) | %.1f | %.1f (%s) | %.1f | %.2f |\n", exe, run / 1e3, run_range,
           help / 1e3, help_range, load / 1e3, box2d / 1e3, box2d_range, floor / 1e3, run / floor
  }'
done
