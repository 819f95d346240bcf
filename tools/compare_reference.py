#!/usr/bin/env python3
"""Compare a tubeswarm run of the paper's main scenario with the authors' time series.

Usage: tools/compare_reference.py OUR_DIR REFERENCE_CSV [--label NAME]

OUR_DIR holds metrics.csv and summary.json from `tubeswarm run` (use --set output.every=1 for the
reference's 0.01 s rows); REFERENCE_CSV is one of ../shared/reference/paper_narrow_*.csv. Prints a
Markdown table: AMD at t = 5, 10, 20, 30 s, minimum distances, exit times, with relative differences.
"""
import argparse
import csv
import json
import math
import sys


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def at_time(rows, t, column):
    # The reference's clock drifts (29.990000000001888) and its last row is t = 29.99: nearest within a step.
    best = min(rows, key=lambda r: abs(float(r["t"]) - t))
    if abs(float(best["t"]) - t) > 0.0101:
        sys.exit(f"no row near t = {t} in the metrics (run with --set output.every=1)")
    return float(best[column])


def ref_exit_times(rows):
    times, last = [], 0
    for r in rows:
        n = int(float(r["exits_cum"]))
        times += [float(r["t"])] * (n - last)
        last = n
    return times


def rel(ours, theirs):
    return "" if theirs == 0 or math.isnan(ours) else f"{100.0 * (ours - theirs) / theirs:+.1f} %"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ours")
    ap.add_argument("reference")
    ap.add_argument("--label", default="")
    a = ap.parse_args()
    ours = read_rows(f"{a.ours}/metrics.csv")
    with open(f"{a.ours}/summary.json") as f:
        summary = json.load(f)
    ref = read_rows(a.reference)

    print(f"| {a.label} | tubeswarm | reference | difference |")
    print("|---|---|---|---|")
    for t in (5, 10, 20, 30):
        o, r = at_time(ours, t, "amd"), at_time(ref, t, "AMD")
        print(f"| AMD at t = {t} s [m] | {o:.3f} | {r:.3f} | {rel(o, r)} |")
    o, r = summary["min_robot_distance"], min(float(x["min_dist_robots"]) for x in ref)
    print(f"| min robot distance [m] | {o:.3f} | {r:.3f} | {rel(o, r)} |")
    r = min(float(x["min_dist_tube_orig"]) for x in ref)
    o = summary["min_section_wall_distance"]
    print(f"| min wall distance along C(l), d_t [m] | {o:.3f} | {r:.3f} | {rel(o, r)} |")
    o = summary["min_wall_distance"]
    print(f"| min wall distance, Euclidean [m] | {o:.3f} | not measured | |")
    exits_o = ", ".join(f"{t:.2f}" for t in summary["exit_times"]) or "none"
    exits_r = ", ".join(f"{t:.2f}" for t in ref_exit_times(ref)) or "none"
    print(f"| exit times [s] | {exits_o} | {exits_r} | |")
    print(f"| contacts robot-robot / robot-wall (Box2D) | {summary['contacts']['robot_robot']} / "
          f"{summary['contacts']['robot_wall']} | not measured | |")
    amd_o = sum(float(x["amd"]) for x in ours if float(x["t"]) >= 5) / sum(1 for x in ours if float(x["t"]) >= 5)
    amd_r = sum(float(x["AMD"]) for x in ref if float(x["t"]) >= 5) / sum(1 for x in ref if float(x["t"]) >= 5)
    print(f"| mean AMD over [5, 30] s [m] | {amd_o:.3f} | {amd_r:.3f} | {rel(amd_o, amd_r)} |")


if __name__ == "__main__":
    main()
