#!/usr/bin/env bash
# The pictures of docs/rendering.md, made by tubeswarm's own commands (after tools/build.sh):
#   docs/images/frame_density.png   render, layer density, the frame at t = 12 s
#   docs/images/frame_error.png     render, layer error, the frame at t = 12 s
#   docs/images/compare_20s.png     compare (flow_adaptive above, baseline below), the frame at t = 20 s
#   docs/images/amd_comparison.png  compare's plots/amd_comparison.png over the whole 30 s
#   docs/images/aa_before_after.png  with OLD=path/to/old/tubeswarm: the t = 12 s density frame's crop
#                                    (300 x 170 px at (180, 240)) by OLD's 4-sample MSAA, left, and by this
#                                    build's shader anti-aliasing at 1 sample, right
#   docs/images/aa_zoom.png         the same two, an 80 x 50 px crop at (300, 330) enlarged 4 times (ffmpeg)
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
if [ -n "${OLD:-}" ]; then  # before (OLD) and after (this build), the same moment, side by side
  "$OLD" render scenes/paper_narrow.yaml --out "$work/old" --duration 12 --frames --no-video --no-plots -q
  "$exe" render scenes/paper_narrow.yaml --out "$work/new" --duration 12 --frames --no-video --no-plots -q
  two=(-i "$work/old/frames/frame_00360.png" -i "$work/new/frames/frame_00360.png")
  ffmpeg -v error -y "${two[@]}" -filter_complex \
    "[0]crop=300:170:180:240,pad=304:170:0:0:white[a];[1]crop=300:170:180:240[b];[a][b]hstack" docs/images/aa_before_after.png
  ffmpeg -v error -y "${two[@]}" -filter_complex \
    "[0]crop=80:50:300:330,pad=81:50:0:0:white[a];[1]crop=80:50:300:330[b];[a][b]hstack,scale=iw*4:ih*4:flags=neighbor" \
    docs/images/aa_zoom.png
fi
ls -l docs/images
