#!/usr/bin/env bash
# The pictures of docs/rendering.md, made by tubeswarm's own commands (after tools/build.sh):
#   docs/images/frame_density.png   render, layer density, the frame at t = 12 s
#   docs/images/frame_error.png     render, layer error, the frame at t = 12 s
#   docs/images/compare_20s.png     compare (flow_adaptive above, baseline below), the frame at t = 20 s
#   docs/images/amd_comparison.png  compare's plots/amd_comparison.png over the whole 30 s
# and of docs/safety.md:
#   docs/images/safety_breach.png   render of the cosine neck under the former defaults (exact u4 scaling,
#                                   section keeping), robot ids, the frame at t = 7.9 s: two robots in breach
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/tubeswarm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/images
for layer in density error; do
  "$exe" render scenes/paper_narrow.yaml --out "$work/$layer" --layer "$layer" --duration 12 --frames --no-video --no-plots -q
  cp "$work/$layer/frames/frame_00360.png" "docs/images/frame_$layer.png"
done
"$exe" compare scenes/paper_narrow.yaml --out "$work/compare" --frames --no-video -q
cp "$work/compare/frames/frame_00600.png" docs/images/compare_20s.png
cp "$work/compare/plots/amd_comparison.png" docs/images/amd_comparison.png
"$exe" render scenes/cosine_neck.yaml --out "$work/breach" --set controller.u4_scaling=exact \
  --set controller.tube_keeping=section --set 'robots.placement.0.grid.origin=[1.5, -2.7]' --duration 8 \
  --layer none --labels ids --camera follow --frames --no-video --no-plots -q
cp "$work/breach/frames/frame_00237.png" docs/images/safety_breach.png
# and of docs/gallery.md: a frame of each of the two scenes whose frames the renderer's tests check
"$exe" render scenes/gallery/hairpin.yaml --out "$work/hairpin" --duration 12 --frames --no-video --no-plots -q
cp "$work/hairpin/frames/frame_00300.png" docs/images/gallery_hairpin_frame.png
"$exe" render scenes/gallery/corridor.yaml --out "$work/corridor" --duration 24 --frames --no-video --no-plots -q
cp "$work/corridor/frames/frame_00720.png" docs/images/gallery_corridor_frame.png
ls -l docs/images
