#!/usr/bin/env bash
# SHA-256 of what each scene's run writes (metrics.csv, contacts.csv, violations.csv, stalls.csv and
# summary.json without its wall time), to show that a change leaves the outputs as they were, bit for bit.
# Usage: tools/output_digests.sh [EXECUTABLE] [extra run options]   (default build/tubeswarm)
# The 10k and 100k scenes run 2 s and 0.3 s of their 60 s, the others whole; paper_narrow also under the
# baseline controller and under the Euclidean tube keeping.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/tubeswarm}
shift || true
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
runs=()
for scene in scenes/*.yaml; do runs+=("$(basename "$scene" .yaml)"); done
runs+=(paper_narrow:baseline paper_narrow:euclidean)
for name in "${runs[@]}"; do
  scene=scenes/${name%%:*}.yaml
  options=()
  case $name in
    wide_10k) options=(--duration 2) ;;
    wide_100k) options=(--duration 0.3) ;;
    *:baseline) options=(--controller baseline) ;;
    *:euclidean) options=(--set controller.tube_keeping=euclidean) ;;
  esac
  "$exe" run "$scene" --out "$work/$name" --quiet "${options[@]}" "$@"
  for f in metrics.csv contacts.csv violations.csv stalls.csv; do
    echo "$(sha256sum < "$work/$name/$f" | cut -c1-16)  $name/$f"
  done
  echo "$(cut -d, -f1-6,8- "$work/$name/metrics.csv" | sha256sum | cut -c1-16)  $name/metrics.csv without density_l2_error"
  echo "$(grep -v '"wall_seconds"' "$work/$name/summary.json" | sha256sum | cut -c1-16)  $name/summary.json (without wall_seconds)"
done
