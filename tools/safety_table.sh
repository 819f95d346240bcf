#!/usr/bin/env bash
# docs/safety.md's tables, regenerated: the safety filter against the controller's own barriers.
#  1. every shipped scene once, exact placements as shipped, every field at its default (wide_10k over 60 s
#     only with --wide: about 5 minutes on 2 cores);
#  2. cosine_neck's mirrored grid moved along the tube (first column at x = 0.8 .. 3 m), defaults;
#  3. the ensembles, through tubeswarm sweep (20 jittered repetitions a point): scenes/sweeps/safety/*.yaml,
#     filter on / off x section / euclidean x flow_adaptive / baseline, the makespans (until all exited,
#     at most 120 s) and the barrier rate.
# Usage: tools/safety_table.sh [--wide] [OUT] (default OUT: out/safety_table); needs build/tubeswarm. The
# tables go to standard output; 77 s on 2 cores without --wide (measured with time). Python: /usr/bin/python3.
set -euo pipefail
cd "$(dirname "$0")/.."
wide=0
if [ "${1:-}" = --wide ]; then wide=1; shift; fi
out=${1:-out/safety_table}
bin=build/tubeswarm
py=/usr/bin/python3
mkdir -p "$out"

scenes=(scenes/paper_narrow.yaml scenes/cosine_neck.yaml scenes/robotarium_annular.yaml scenes/gallery/*.yaml)
[ "$wide" = 1 ] && scenes+=(scenes/wide_10k.yaml)
runs=()
for s in "${scenes[@]}"; do
  name=$(basename "$s" .yaml)
  "$bin" run "$s" -q --out "$out/scenes/$name"
  runs+=("$out/scenes/$name")
done
for x in 0.8 1 1.5 2 2.5 3; do
  "$bin" run scenes/cosine_neck.yaml -q --set "robots.placement.0.grid.origin=[$x, -2.7]" --out "$out/grids/x$x"
  runs+=("$out/grids/x$x")
done
for spec in scenes/sweeps/safety/*.yaml; do
  "$bin" sweep "$spec" -q --jobs 2 --out "$out/sweeps/$(basename "$spec" .yaml)" >/dev/null
done

"$py" - "$out" "${runs[@]}" <<'PY'
import csv, json, math, sys
out, runs = sys.argv[1], sys.argv[2:]

def summary(d):
    return json.load(open(f"{d}/summary.json"))

def exits_by(s, t):
    return sum(1 for x in s["exit_times"] if x <= t + 1e-9)

def longest_stall(s):
    return max([(x["until"] if x["until"] is not None else s["t_reached"]) - x["since"] for x in s["stalls"]["longest"]] or [0.0])

print("Single runs, every field at its default, exact placements as shipped:\n")
print("| run | robots | exits | exits by 30 s | makespan [s] | contacts robot-robot / wall | breaches | longest stall [s] | min robot distance [m] | min wall distance [m] | robot-steps filtered | infeasible |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for d in runs:
    s = summary(d)
    t, f = s["throughput"], s["safety_filter"]
    mk = "-" if t["makespan"] is None else f"{t['makespan']:.2f}"
    print(f"| {d[len(out) + 1:]} | {s['robots']} | {s['exited']} | {exits_by(s, 30)} | {mk} | "
          f"{s['contacts']['robot_robot']} / {s['contacts']['robot_wall']} | {sum(s['envelope']['breaches'].values())} | "
          f"{longest_stall(s):.1f} | {s['min_robot_distance']:.3f} | {s['min_wall_distance']:.3f} | "
          f"{f.get('robot_steps_filtered', 0)} | {f.get('infeasible', 0)} |")

def cell(row, m, digits):
    mean, lo, hi = row[m + "_mean"], row[m + "_ci95_lo"], row[m + "_ci95_hi"]
    if mean == "":
        return "-"
    text = f"{float(mean):.{digits}f}"
    return text + (f" [{float(lo):.{digits}f}, {float(hi):.{digits}f}]" if lo != "" else "")

def wilson_upper(row):
    return f"{row['contact_runs']} / {row['done']} (upper {float(row['p_contact_ci95_hi']):.2f})"

for spec in ["paper_safety", "cosine_safety", "paper_makespan", "cosine_makespan", "paper_barrier_rate", "cosine_barrier_rate"]:
    folder = f"{out}/sweeps/{spec}"
    params = json.load(open(f"{folder}/sweep.json"))["parameters"]
    rows = list(csv.DictReader(open(f"{folder}/points.csv")))
    print(f"\n`tubeswarm sweep scenes/sweeps/safety/{spec}.yaml` (20 jittered repetitions a point; 95 % intervals, "
          "Student's t; runs with contact with Wilson's upper bound):\n")
    print("| " + " | ".join(params) + " | exits | time to 50 %, median [s] | makespan, median [s] | AMD mean [m] | min robot distance [m] | min wall distance [m] | runs with contact |")
    print("|" + "---|" * (len(params) + 7))
    for r in rows:
        mk = "-" if r["makespan_median"] == "" else f"{float(r['makespan_median']):.2f} ({r['makespan_reached']} reached)"
        t50 = "-" if r["time_to_50_median"] == "" else f"{float(r['time_to_50_median']):.2f} ({r['time_to_50_n']} reached)"
        print("| " + " | ".join(r[p] for p in params) + f" | {cell(r, 'exits', 2)} | {t50} | {mk} | "
              f"{cell(r, 'amd_mean', 3)} | {cell(r, 'min_robot_distance', 3)} | {cell(r, 'min_wall_distance', 3)} | {wilson_upper(r)} |")
PY
