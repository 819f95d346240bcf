#!/usr/bin/env bash
# The u4 scalings and tube keeping barriers alone (safety.filter: none) against Box2D's contacts (docs/safety.md), two tables:
#  1. scenes/cosine_neck.yaml's symmetric 5 x 5 grid with its first column at x = 0.8 .. 3 m (6 runs each);
#  2. SEEDS random placements of 25 robots over l in [1, 8] m of scenes/cosine_neck.yaml and of the paper scene.
# Each row: runs with any contact, contacts begun (robot-robot / robot-wall), envelope breaches, the smallest
# distances, mean exits and stalls per run. Usage: tools/safety_ensemble.sh [SEEDS] (default 20); needs
# build/tubeswarm. About a minute on 2 cores at the default.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-20}
bin=build/tubeswarm
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
combos=("baseline section" "exact section" "steps section" "capped section" "baseline euclidean" "exact euclidean"
        "steps euclidean" "capped euclidean")

# Runs one combination over the placements given as --set values; prints its table row.
row() {
  local scene=$1 scaling=$2 keeping=$3; shift 3
  # The controller's own barriers, without the safety filter (tools/safety_table.sh measures the filter).
  local args=(--set controller.tube_keeping="$keeping" --set safety.filter=none) n=0
  if [ "$scaling" = baseline ]; then args+=(--set controller.type=baseline)
  else args+=(--set controller.type=flow_adaptive --set controller.u4_scaling="$scaling"); fi
  for placement in "$@"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    "$bin" run "scenes/$scene.yaml" --out "$tmp/$n" -q "${args[@]}" $placement &
    [ $((n % 2)) -eq 0 ] && wait
  done
  wait
  python3 - "$tmp" "$n" "$scene" "$scaling" "$keeping" <<'PY'
import json, sys
tmp, n, scene, scaling, keeping = sys.argv[1], int(sys.argv[2]), *sys.argv[3:]
s = [json.load(open(f"{tmp}/{k}/summary.json")) for k in range(1, n + 1)]
touched = sum(1 for x in s if x["contacts"]["robot_robot"] + x["contacts"]["robot_wall"] > 0)
rr = sum(x["contacts"]["robot_robot"] for x in s); rw = sum(x["contacts"]["robot_wall"] for x in s)
breaches = sum(sum(x["envelope"]["breaches"].values()) for x in s)
ctrl, sc = ("baseline", "-") if scaling == "baseline" else ("flow_adaptive", scaling)
print(f"| {scene} | {ctrl} | {keeping} | {sc} | {touched} / {n} | {rr} / {rw} | {breaches} | "
      f"{min(x['min_robot_distance'] for x in s):.3f} | {min(x['min_wall_distance'] for x in s):.3f} | "
      f"{sum(x['exited'] for x in s) / n:.1f} | {sum(x['stalls']['count'] for x in s) / n:.1f} |")
PY
}

header() {
  echo "| scene | controller | tube keeping | u4 scaling | runs with contact | contacts (robot-robot / wall) | breaches | min robot distance [m] | min wall distance [m] | mean exits | mean stalls |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
}

echo "Symmetric grid (scenes/cosine_neck.yaml, first column at x = 0.8, 1, 1.5, 2, 2.5, 3 m):"
echo
header
grids=()
for x in 0.8 1 1.5 2 2.5 3; do grids+=("--set robots.placement.0.grid.origin=[$x,-2.7]"); done
for c in "${combos[@]}"; do row cosine_neck $c "${grids[@]}"; done

echo
echo "Random placements (25 robots, l in [1, 8] m, seeds 1 .. $seeds):"
echo
header
randoms=()
for seed in $(seq 1 "$seeds"); do
  randoms+=("--set simulation.seed=$seed --set robots.placement.0={\"random\":{\"count\":25,\"from\":1,\"to\":8}} --set controller.kde_cutoff=8")
done
for scene in cosine_neck paper_narrow; do
  for c in "${combos[@]}"; do row "$scene" $c "${randoms[@]}"; done
done
