#!/usr/bin/env bash
# The scaling table of docs/performance.md: tubeswarm bench at 1,000, 10,000 and 100,000 robots on 1 and 2
# threads (the faster of two runs each, the machines being shared), and the fitted growth exponent.
# Usage: tools/scaling.sh [extra bench options, e.g. --set controller.kde_cutoff=5]
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/tubeswarm
out=$(mktemp)
for threads in 1 2; do
  for spec in "scenes/wide_10k.yaml --robots 1000 --steps 1000" "scenes/wide_10k.yaml --steps 300" "scenes/wide_100k.yaml --steps 30"; do
    best=""
    for attempt in 1 2; do
      # shellcheck disable=SC2086
      json=$($exe bench $spec --threads "$threads" "$@")
      best=$(python3 -c 'import json,sys
a, b = sys.argv[1], sys.argv[2]
print(a if not b or json.loads(a)["wall_seconds"] < json.loads(b)["wall_seconds"] else b)' "$json" "$best")
    done
    echo "$best" >> "$out"
    echo "done: $spec, $threads thread(s)" >&2
  done
done
python3 - "$out" <<'PY'
import json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| robots | threads | step [ms] | robot-steps/s | Box2D alone [ms/step] | step / Box2D | projection | density | control | physics | contacts | metrics [ms/step] | peak RSS / robot [B] |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    s = r["steps"]
    st = r["stage_seconds"]
    print(f"| {r['robots']:,} | {r['threads']} | {1e3*r['wall_seconds']/s:.3f} | {r['robot_steps_per_second']:.3g} | "
          f"{1e3*r['box2d_only_seconds']/s:.3f} | {r['step_over_box2d']:.2f} | " +
          " | ".join(f"{1e3*st[k]/s:.3f}" for k in ("projection", "density", "control", "physics", "contacts", "metrics")) +
          f" | {r['peak_rss_bytes_per_robot']:,} |")
for t in (1, 2):
    pts = [(r["robots"], r["wall_seconds"] / r["steps"]) for r in rows if r["threads"] == t]
    xs = [math.log(n) for n, _ in pts]; ys = [math.log(v) for _, v in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    b2 = [(r["robots"], r["box2d_only_seconds"] / r["steps"]) for r in rows if r["threads"] == t]
    ys2 = [math.log(v) for _, v in b2]; my2 = sum(ys2) / len(ys2)
    k2 = sum((x - mx) * (y - my2) for x, y in zip(xs, ys2)) / sum((x - mx) ** 2 for x in xs)
    print(f"\nthreads {t}: step time grows as N^{k:.2f} from 1,000 to 100,000 robots (least squares on log-log); Box2D alone as N^{k2:.2f}")
PY
rm -f "$out"
