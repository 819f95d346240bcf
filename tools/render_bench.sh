#!/usr/bin/env bash
# The rendering table of docs/rendering.md: milliseconds per frame split into render (drawing up to the
# resolved frame), readback (glReadPixels), PNG encoding, the wait on ffmpeg's pipe and ffmpeg's own CPU
# time, at 1280x720 and 1920x1080, for the paper's scenario and for 10,000 robots; and the wall time of
# the paper scenario's whole video (30 s at 30 fps, 720p, heat map on), whose goal is under 60 s.
# Usage: tools/render_bench.sh   (after tools/build.sh; takes about five minutes)
#        tools/render_bench.sh --against OLD/tubeswarm   before and after in one run: the spin test, then
#        the wide_10k 720p frame (render.ms_per_frame.render) and the paper compare's whole command (wall
#        seconds), old and new builds alternating, 3 repetitions each (about ten minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/tubeswarm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ "${1:-}" = --against ]; then
  old=$2
  spin() { local t0; t0=$(date +%s.%N); for ((i = 0; i < 3000000; i++)); do :; done; echo "$(date +%s.%N) - $t0" | bc; }
  echo "spin test: one alone $(spin) s; two at once: $( (spin & spin & wait) | tr '\n' ' ')s"
  for rep in 1 2 3; do
    for build in "$old" "$exe"; do
      "$build" render scenes/wide_10k.yaml --duration 1 --out "$work/w" > /dev/null
      frame=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["render"]["ms_per_frame"]["render"])' "$work/w/summary.json")
      /usr/bin/time -f %e -o "$work/time" "$build" compare scenes/paper_narrow.yaml --out "$work/c" -q
      wall=$(cat "$work/time")
      printf '%s\trep %d\twide_10k 720p render %.1f ms/frame\tpaper compare %.1f s\n' "$build" "$rep" "$frame" "$wall"
      rm -rf "$work/w" "$work/c"
    done
  done
  echo "spin test after: one alone $(spin) s; two at once: $( (spin & spin & wait) | tr '\n' ' ')s"
  exit 0
fi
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
