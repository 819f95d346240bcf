#!/usr/bin/env bash
# The rendering table of docs/rendering.md: milliseconds per frame split into render (drawing up to the
# resolved frame), readback (glReadPixels), PNG encoding, the wait on ffmpeg's pipe and ffmpeg's own CPU
# time, at 1280x720 and 1920x1080, for the paper's scenario and for 10,000 robots; and the wall time of
# the paper scenario's whole video (30 s at 30 fps, 720p, heat map on), whose goal is under 60 s.
# Usage: tools/render_bench.sh   (after tools/build.sh; takes about five minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/tubeswarm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows="$work/rows"
: > "$rows"
run() {  # label, then tubeswarm render arguments
  local label=$1
  shift
  "$exe" render "$@" --out "$work/out" --no-plots -q
  python3 - "$label" "$work/out/summary.json" >> "$rows" <<'PY'
import json, sys
s = json.load(open(sys.argv[2]))
r = s["render"]
m = r["ms_per_frame"]
print(json.dumps({"label": sys.argv[1], "robots": s["robots"], "size": f'{r["width"]}x{r["height"]}',
                  "frames": r["frames"], **m, "wall": r["wall_seconds"]}))
PY
  rm -rf "$work/out"
  echo "done: $label $*" >&2
}
for size in "1280 720" "1920 1080"; do
  set -- $size
  run "paper_narrow, 10 s" scenes/paper_narrow.yaml --duration 10 --width "$1" --height "$2" --frames
  run "wide_10k, 2 s" scenes/wide_10k.yaml --duration 2 --width "$1" --height "$2" --frames
done
run "paper_narrow, whole video" scenes/paper_narrow.yaml
python3 - "$rows" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| run | robots | frame | frames | render | readback | PNG | wait on ffmpeg | ffmpeg CPU [ms/frame] | wall [s] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f'| {r["label"]} | {r["robots"]} | {r["size"]} | {r["frames"]} | {r["render"]:.1f} | {r["readback"]:.2f} | '
          f'{r["png"]:.1f} | {r["video"]:.1f} | {r["ffmpeg_cpu"]:.1f} | {r["wall"]:.1f} |')
PY
