#!/usr/bin/env bash
# The figures of docs/performance.md: the start-up of each command (tools/startup.sh), then tubeswarm
# bench at 1,000, 10,000 and 100,000 robots on 1 and 2 threads (each the median of 3 repeats, with their
# spread), and the fitted growth exponent. First a check that both cores are free: two spin loops at once should each take as long
# as one alone, or the two-thread figures mean nothing.
# Usage: tools/scaling.sh [extra bench options, e.g. --set controller.kde_cutoff=5]
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/tubeswarm
out=$(mktemp)
trap 'rm -f "$out"' EXIT

python3 - <<'PY'
import multiprocessing as mp, time
def spin(q):
    t = time.perf_counter(); x = 0
    for i in range(20_000_000): x += i
    q.put(time.perf_counter() - t)
q = mp.Queue()
spin(q); alone = q.get()
ps = [mp.Process(target=spin, args=(q,)) for _ in range(2)]
[p.start() for p in ps]; [p.join() for p in ps]
both = max(q.get(), q.get())
print(f"cores: one spin loop {alone:.3f} s, two at once {both:.3f} s each at most "
      f"({'both cores free' if both < 1.15 * alone else 'the second core is busy: two-thread figures are not comparable'})")
PY

echo
tools/startup.sh "$exe"
echo

for threads in 1 2; do
  for spec in "scenes/wide_10k.yaml --robots 1000 --steps 1000" "scenes/wide_10k.yaml --steps 300" "scenes/wide_100k.yaml --steps 30"; do
    # shellcheck disable=SC2086
    $exe bench $spec --threads "$threads" --repeat 3 "$@" >> "$out"
    echo "done: $spec, $threads thread(s)" >&2
  done
done
python3 - "$out" <<'PY'
import json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| robots | threads | step [ms] (min-max of 3) | robot-steps/s | Box2D alone [ms/step] | step / Box2D (min-max) | projection | density | control | physics | contacts | metrics | safety [ms/step] | peak RSS / robot [B] |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    s = r["steps"]
    st = r["stage_seconds"]
    w = r["spread"]["wall_seconds"]; q = r["spread"]["step_over_box2d"]
    print(f"| {r['robots']:,} | {r['threads']} | {1e3*w['median']/s:.3f} ({1e3*w['min']/s:.3f}-{1e3*w['max']/s:.3f}) | "
          f"{r['robot_steps_per_second']:.3g} | {1e3*r['spread']['box2d_only_seconds']['median']/s:.3f} | "
          f"{q['median']:.2f} ({q['min']:.2f}-{q['max']:.2f}) | " +
          " | ".join(f"{1e3*st[k]/s:.3f}" for k in ("projection", "density", "control", "physics", "contacts", "metrics", "safety")) +
          f" | {r['peak_rss_bytes_per_robot']:,} |")
for t in (1, 2):
    pts = [(r["robots"], r["spread"]["wall_seconds"]["median"] / r["steps"]) for r in rows if r["threads"] == t]
    xs = [math.log(n) for n, _ in pts]; ys = [math.log(v) for _, v in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    k = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    b2 = [(r["robots"], r["spread"]["box2d_only_seconds"]["median"] / r["steps"]) for r in rows if r["threads"] == t]
    ys2 = [math.log(v) for _, v in b2]; my2 = sum(ys2) / len(ys2)
    k2 = sum((x - mx) * (y - my2) for x, y in zip(xs, ys2)) / sum((x - mx) ** 2 for x in xs)
    print(f"\nthreads {t}: step time grows as N^{k:.2f} from 1,000 to 100,000 robots (least squares on log-log); Box2D alone as N^{k2:.2f}")
PY
