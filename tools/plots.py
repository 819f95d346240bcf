#!/usr/bin/env python3
"""Plots of tubeswarm runs (matplotlib), as PNG files.

Usage: plots.py --out PLOT_DIR [--section L] [--quiet] RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR holds metrics.csv and summary.json of `tubeswarm run`, `render` or `compare`. Writes:
  amd.png            AMD over time (model.md section 7); with several runs amd_comparison.png, the paper's
                     comparison of the controllers in one plot
  distances.png      the minimum robot-robot distance against 2 r_s and the minimum robot-wall distance
                     against r_s, over time
  density_error.png  ||rho_hat - rho_d||_L2(R_O) over time
  exits.png          the cumulative count of robots that left the tube, against t (summary.json's exit_times)
and, from trajectories.h5 (a run with output.trajectories: true; a run without it is said and skipped):
  spacetime.png      each robot's l against t while it is in the tube, the narrow sections shaded
  lateral.png        the lateral distribution at one cross-section l: a histogram of the lambda at which the
                     robots first crossed it (interpolated between output rows); --section L chooses l [m],
                     else the tube's narrowest cross-section (smallest r_u + r_d), or its middle if the widths
                     never change
With several runs spacetime_LABEL.png is drawn for each, and exits.png and lateral.png hold them all.
Every PNG carries the numbers it draws as strict JSON in its "Description" text chunk: {"plot", "axes": the
labels of every axis, each with its unit, "runs": [{"label", ...}]}, so that a script, or a test, reads what the
picture shows.
Exit status 2 with a message if a run's files are missing or malformed or --section is off the tube, 3 if
matplotlib is not installed.
"""
import argparse
import csv
import json
import math
import os
import re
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
# Widths that vary by less than this relative amount are constant: the lateral plot then takes the middle.
CONSTANT_WIDTH = 1e-9
LATERAL_BINS = 20


def fail(message):
    print("plots.py: " + message, file=sys.stderr)
    sys.exit(2)


def read_run(spec):
    path, _, label = spec.partition("=")
    try:
        with open(os.path.join(path, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(path, "metrics.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        columns = {k: [float(r[k]) for r in rows] for k in ("t", "amd", "min_robot_distance", "min_wall_distance",
                                                             "density_l2_error")}
        exit_times = sorted(float(t) for t in summary.get("exit_times", []))
    except (OSError, ValueError, KeyError, TypeError, json.JSONDecodeError) as e:
        fail(f"{path}: cannot read its run: {e}")
    return {"path": path, "label": label or summary.get("controller", path), "summary": summary,
            "exit_times": exit_times, **columns}


def read_trajectories(run, quiet):
    """The run's trajectories.h5 as arrays, or None (said unless quiet) when the run did not write it."""
    path = os.path.join(run["path"], "trajectories.h5")
    if not os.path.exists(path):
        if not quiet:
                print(f"plots.py: {run['path']} has no trajectories.h5 (the run did not write it: --set "
                  "output.trajectories=true): its space-time and lateral plots are not drawn", file=sys.stderr)
        return None
    try:
        import h5py
    except ImportError:
        print("plots.py: h5py is not installed (apt-get install python3-h5py): the space-time and lateral plots "
              "are not drawn", file=sys.stderr)
        return None
    try:
        with h5py.File(path, "r") as f:
            tube = f["tube"]
            return {"t": f["t"][:], "l": f["l"][:], "lambda": f["lambda"][:], "in_tube": f["in_tube"][:] != 0,
                    "tube_l": tube["l"][:], "r_u": tube["r_u"][:], "r_d": tube["r_d"][:],
                    "narrow": tube["narrow_sections"][:].reshape(-1, 4), "length": float(tube.attrs["length"]),
                    "closed": bool(tube.attrs["closed"])}
    except (OSError, KeyError, ValueError) as e:
        fail(f"{path}: cannot read it: {e}")


def finite(xs, ys):
    pairs = [(x, y) for x, y in zip(xs, ys) if not math.isnan(y)]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def strict(value):
    """`value` with every non-finite number as None, for strict JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    return value


def figure(title, ylabel, xlabel="t [s]"):
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=DPI)
    ax.set_title(title, fontsize=11)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    return fig, ax


def save(fig, out, name, runs_drawn):
    """Writes the PNG with the numbers it draws and every axis's labels in its Description."""
    fig.tight_layout()
    axes = [{"xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel()} for ax in fig.get_axes()]
    numbers = json.dumps(strict({"plot": name[:-len(".png")], "axes": axes, "runs": runs_drawn}), allow_nan=False)
    path = os.path.join(out, name)
    fig.savefig(path + ".partial.png", metadata={"Software": None, "Description": numbers})
    os.replace(path + ".partial.png", path)
    plt.close(fig)
    return path


def exits_plot(runs, scene, out):
    """The cumulative exits: a step up at each exit time, held to the end of the run."""
    fig, ax = figure(f"Robots that left the tube, {scene}", "exited [robots]")
    drawn = []
    for k, run in enumerate(runs):
        end = float(run["summary"].get("t_reached", run["t"][-1] if run["t"] else 0.0))
        ts = [0.0] + run["exit_times"] + [max([end] + run["exit_times"])]
        counts = [0] + list(range(1, len(run["exit_times"]) + 1)) + [len(run["exit_times"])]
        ax.step(ts, counts, where="post", color=COLOURS[k % len(COLOURS)], linewidth=1.6, label=run["label"])
        drawn.append({"label": run["label"], "t": run["exit_times"], "exited": counts[1:-1],
                      "robots": run["summary"].get("robots"), "t_end": end})
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(frameon=False)
    return save(fig, out, "exits.png", drawn)


def file_label(label):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", label) or "run"


def spacetime_plot(run, h5, scene, out, name):
    """Each robot's l against t, drawn only while it is in the tube (it keeps its last l once it left)."""
    fig, ax = figure(f"Space-time diagram, {run['label']}, {scene}", "l [m]")
    for a, b, _at, _r in h5["narrow"]:
        ax.axhspan(a, b, color="#edae49", alpha=0.25, linewidth=0)
    lines = []
    robots = h5["l"].shape[1]
    for i in range(robots):
        inside = h5["in_tube"][:, i]
        ts = [float(t) if on else math.nan for t, on in zip(h5["t"], inside)]
        ls = [float(l) if on else math.nan for l, on in zip(h5["l"][:, i], inside)]
        ax.plot(ts, ls, color=COLOURS[i % len(COLOURS)], linewidth=0.8)
        kept = [k for k, on in enumerate(inside) if on]
        lines.append({"robot": i, "points": len(kept),
                      "t_first": ts[kept[0]] if kept else None, "l_first": ls[kept[0]] if kept else None,
                      "t_last": ts[kept[-1]] if kept else None, "l_last": ls[kept[-1]] if kept else None})
    ax.set_ylim(0, h5["length"])
    return save(fig, out, name, [{"label": run["label"], "robots": robots, "lines": lines,
                                  "narrow_sections": h5["narrow"].tolist()}])


def chosen_section(h5, given):
    """The cross-section of the lateral plot [m] and how it was chosen."""
    if given is not None:
        if not 0.0 <= given <= h5["length"]:
            fail(f"command line (--section {given:g}): expected an l from 0 to the tube's length "
                 f"{h5['length']:g} m")
        return given, "given"
    widths = h5["r_u"] + h5["r_d"]
    if widths.max() - widths.min() <= CONSTANT_WIDTH * widths.max():
        return h5["length"] / 2.0, "middle"
    return float(h5["tube_l"][int(widths.argmin())]), "narrowest"


def crossings(h5, section):
    """(robot, lambda) at each robot's first crossing of l = section in the +l direction, interpolated."""
    found = []
    l, lam, inside, half = h5["l"], h5["lambda"], h5["in_tube"], h5["length"] / 2.0
    for i in range(l.shape[1]):
        for k in range(1, l.shape[0]):
            a, b = float(l[k - 1, i]), float(l[k, i])
            # A step of more than half the loop is a wrap of l at C(0) on a closed tube, not a crossing.
            if inside[k - 1, i] and a < section <= b and b - a < half:
                w = (section - a) / (b - a)
                found.append((i, float(lam[k - 1, i] + w * (lam[k, i] - lam[k - 1, i]))))
                break
    return found


def lateral_plot(runs_h5, scene, out, given):
    fig, ax = figure("", "robots that crossed [robots]", xlabel="lambda [m]")
    drawn = []
    for k, (run, h5) in enumerate(runs_h5):
        section, how = chosen_section(h5, given)
        at = min(range(len(h5["tube_l"])), key=lambda j: abs(h5["tube_l"][j] - section))
        r_u, r_d = float(h5["r_u"][at]), float(h5["r_d"][at])
        found = crossings(h5, section)
        values = [v for _, v in found]
        edges = [-r_d + (r_u + r_d) * j / LATERAL_BINS for j in range(LATERAL_BINS + 1)]
        counts = [0] * LATERAL_BINS
        for v in values:
            counts[min(LATERAL_BINS - 1, max(0, int((v + r_d) / (r_u + r_d) * LATERAL_BINS)))] += 1
        colour = COLOURS[k % len(COLOURS)]
        ax.stairs(counts, edges, color=colour, linewidth=1.6, label=f"{run['label']}: {len(values)} robots")
        if k == 0:
            ax.axvline(r_u, color="black", linestyle="--", linewidth=1, label=f"walls, r_u = {r_u:.3g} m, r_d = {r_d:.3g} m")
            ax.axvline(-r_d, color="black", linestyle="--", linewidth=1)
            ax.set_title(f"Lateral distribution at l = {section:.2f} m ({how}), {scene}", fontsize=10)
        drawn.append({"label": run["label"], "l": section, "chosen": how, "r_u": r_u, "r_d": r_d,
                      "robot": [i for i, _ in found], "lambda": values, "bins": edges, "counts": counts})
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(frameon=False, fontsize=8)
    return save(fig, out, "lateral.png", drawn)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="folder for the PNG files (created if missing)")
    parser.add_argument("--section", type=float, default=None,
                        help="l [m] of the cross-section of lateral.png (default: the narrowest, else the middle)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    parser.add_argument("runs", nargs="+", help="RUN_DIR[=LABEL]")
    args = parser.parse_args()
    if args.section is not None and not math.isfinite(args.section):
        fail(f"command line (--section {args.section}): expected a finite l [m]")
    runs = [read_run(spec) for spec in args.runs]
    with_h5 = [(run, h5) for run in runs for h5 in [read_trajectories(run, args.quiet)] if h5 is not None]
    for _, h5 in with_h5:  # before any file is written
        chosen_section(h5, args.section)
    os.makedirs(args.out, exist_ok=True)
    scene = runs[0]["summary"].get("scene", "")
    written = []

    fig, ax = figure(f"Average minimum distance, {scene}", "AMD [m]")
    for k, run in enumerate(runs):
        ax.plot(*finite(run["t"], run["amd"]), color=COLOURS[k % len(COLOURS)], linewidth=1.6, label=run["label"])
    ax.legend(frameon=False)
    written.append(save(fig, args.out, "amd_comparison.png" if len(runs) > 1 else "amd.png",
                        [{"label": r["label"], "t": r["t"], "amd": r["amd"]} for r in runs]))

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
    written.append(save(fig, args.out, "distances.png",
                        [{"label": r["label"], "t": r["t"], "min_robot_distance": r["min_robot_distance"],
                          "min_wall_distance": r["min_wall_distance"], "safety_radius": r_s} for r in runs]))

    fig, ax = figure(f"Density tracking error, {scene}", "||ρ̂ − ρd|| over R_O [1/m]")
    for k, run in enumerate(runs):
        ax.plot(*finite(run["t"], run["density_l2_error"]), color=COLOURS[k % len(COLOURS)], linewidth=1.6,
                label=run["label"])
    ax.legend(frameon=False)
    written.append(save(fig, args.out, "density_error.png",
                        [{"label": r["label"], "t": r["t"], "density_l2_error": r["density_l2_error"]} for r in runs]))

    written.append(exits_plot(runs, scene, args.out))

    for run, h5 in with_h5:
        name = "spacetime.png" if len(runs) == 1 else f"spacetime_{file_label(run['label'])}.png"
        written.append(spacetime_plot(run, h5, scene, args.out, name))
    if with_h5:
        written.append(lateral_plot(with_h5, scene, args.out, args.section))
    for path in written if not args.quiet else []:
        print(path)


if __name__ == "__main__":
    main()
