#!/usr/bin/env python3
"""Plots of tubeswarm runs (matplotlib), as PNG files.

Usage: plots.py --out PLOT_DIR RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR holds metrics.csv and summary.json of `tubeswarm run`, `render` or `compare`. Writes:
  amd.png            AMD over time (model.md section 7); with several runs amd_comparison.png, the paper's
                     comparison of the controllers in one plot
  distances.png      the minimum robot-robot distance against 2 r_s and the minimum robot-wall distance
                     against r_s, over time
  density_error.png  ||rho_hat - rho_d||_L2(R_O) over time
Exit status 2 with a message if a run's files are missing or malformed, 3 if matplotlib is not installed.
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plots.py: matplotlib is not installed (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(3)

COLOURS = ["#d1495b", "#00798c", "#edae49", "#30638e", "#66a182"]
DPI = 150


def read_run(spec):
    path, _, label = spec.partition("=")
    try:
        with open(os.path.join(path, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(path, "metrics.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        columns = {k: [float(r[k]) for r in rows] for k in ("t", "amd", "min_robot_distance", "min_wall_distance",
                                                             "density_l2_error")}
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"plots.py: {path}: cannot read its run: {e}", file=sys.stderr)
        sys.exit(2)
    return {"label": label or summary.get("controller", path), "summary": summary, **columns}


def finite(xs, ys):
    pairs = [(x, y) for x, y in zip(xs, ys) if not math.isnan(y)]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def figure(title, ylabel):
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=DPI)
    ax.set_title(title, fontsize=11)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    return fig, ax


def save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path + ".partial.png", metadata={"Software": None})
    os.replace(path + ".partial.png", path)
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="folder for the PNG files (created if missing)")
    parser.add_argument("runs", nargs="+", help="RUN_DIR[=LABEL]")
    args = parser.parse_args()
    runs = [read_run(spec) for spec in args.runs]
    os.makedirs(args.out, exist_ok=True)
    scene = runs[0]["summary"].get("scene", "")
    written = []

    fig, ax = figure(f"Average minimum distance, {scene}", "AMD [m]")
    for k, run in enumerate(runs):
        ax.plot(*finite(run["t"], run["amd"]), color=COLOURS[k % len(COLOURS)], linewidth=1.6, label=run["label"])
    ax.legend(frameon=False)
    written.append(save(fig, args.out, "amd_comparison.png" if len(runs) > 1 else "amd.png"))

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 5.2), dpi=DPI, sharex=True)
    r_s = runs[0]["summary"].get("safety_radius")
    for k, run in enumerate(runs):
        colour = COLOURS[k % len(COLOURS)]
        top.plot(*finite(run["t"], run["min_robot_distance"]), color=colour, linewidth=1.4, label=run["label"])
        bottom.plot(*finite(run["t"], run["min_wall_distance"]), color=colour, linewidth=1.4, label=run["label"])
    if r_s:
        top.axhline(2 * r_s, color="black", linestyle="--", linewidth=1, label=f"2 r_s = {2 * r_s:g} m")
        bottom.axhline(r_s, color="black", linestyle="--", linewidth=1, label=f"r_s = {r_s:g} m")
    top.set_title(f"Minimum distances, {scene}", fontsize=11)
    top.set_ylabel("robot-robot [m]")
    bottom.set_ylabel("robot-wall [m]")
    bottom.set_xlabel("t [s]")
    for ax in (top, bottom):
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.legend(frameon=False, fontsize=8)
    written.append(save(fig, args.out, "distances.png"))

    fig, ax = figure(f"Density tracking error, {scene}", "||ρ̂ − ρd|| over R_O")
    for k, run in enumerate(runs):
        ax.plot(*finite(run["t"], run["density_l2_error"]), color=COLOURS[k % len(COLOURS)], linewidth=1.6,
                label=run["label"])
    ax.legend(frameon=False)
    written.append(save(fig, args.out, "density_error.png"))
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
