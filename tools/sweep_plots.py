#!/usr/bin/env python3
"""Plots of a tubeswarm sweep (matplotlib), as PNG files.

Usage: sweep_plots.py SWEEP_DIR

Reads SWEEP_DIR/sweep.json (the swept parameters) and SWEEP_DIR/points.csv, and writes, for each metric of
points.csv and each swept parameter, SWEEP_DIR/plots/<metric>_vs_<parameter>.png: the metric's mean against
the parameter with its 95 % interval as a band, one line per combination of the other parameters' values
(grid sweeps), or points with interval bars (random points, where the other fields keep the scene's values).
The probability of any contact is plotted the same way, with its Wilson interval. Each PNG carries the numbers
it draws as JSON in its "Description" text chunk ({"x": parameter, "metric": ..., "xlabel", "ylabel": the axes'
labels, each with its unit, "lines": [{"name", "x", "mean", "lo", "hi"}]}, NaN as null), so that a script, or a
test, reads what the picture shows.
Exit status 2 with a message if the files are missing or malformed, 3 if matplotlib is not installed.
"""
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
    print("sweep_plots.py: matplotlib is not installed (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(3)

COLOURS = ["#d1495b", "#00798c", "#edae49", "#30638e", "#66a182", "#8d96a3", "#2e4057", "#c97b84"]
MAX_LINES = len(COLOURS)  # more combinations than this are drawn as the first MAX_LINES
METRICS = [
    ("exits", "robots exited [robots]"),
    ("first_exit_time", "first exit time [s]"),
    ("amd_mean", "AMD mean [m]"),
    ("min_robot_distance", "minimum robot distance [m]"),
    ("min_wall_distance", "minimum wall distance [m]"),
    ("density_error", "final density L2 error [1/m]"),
    ("time_to_50", "time to 50 % exited, runs that reached it [s]"),
    ("makespan", "makespan, runs that emptied the tube [s]"),
    ("exit_rate", "exit rate over the run [robots/s]"),
    ("p_contact", "P(any contact) [fraction of runs]"),
]
# The unit of a swept scene field (docs/scene-format.md), by its last name: the x axis carries it. k2 and k3
# multiply a barrier's slope [1/m^2] into a velocity, k4 the density's relative gradient [1/m]; [1]: no unit.
FIELD_UNITS = {
    "k1": "m/s", "k2": "m^3/s", "k3": "m^3/s", "k4": "m^2/s", "h": "m", "v_max": "m/s", "eps_m": "1",
    "eps_s": "1", "eps_t": "1", "u4_cap": "1", "kde_cutoff": "bandwidths h", "sensing_radius": "m",
    "comm_radius": "m", "hop_steps": "steps", "message_loss": "1", "report_lifetime": "s",
    "safety_radius": "m", "avoidance_radius": "m", "body_radius": "m", "limit": "robots", "jitter": "m",
    "spacing": "m", "rows": "robots", "columns": "robots", "count": "robots", "radius": "m", "dt": "s",
    "duration": "s", "seed": "1", "threads": "threads", "barrier_rate": "1/s", "margin": "m",
    "stall_speed": "m/s", "stall_seconds": "s", "every": "steps", "amd_window_start": "s",
    "exit_rate_window": "s", "velocity": "m/s", "position": "m", "latency_steps": "steps", "dropout": "1",
    "lookahead": "m", "wheel_radius": "m", "axle_length": "m", "max_wheel_speed": "rad/s", "max_speed": "m/s",
    "max_turn_rate": "rad/s", "max_acceleration": "m/s^2", "length": "m", "angle": "deg", "heading": "deg",
    "corner_radius": "m", "r": "m",
}


def fail(message):
    print("sweep_plots.py: " + message, file=sys.stderr)
    sys.exit(2)


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def field_label(field):
    """The swept field with its unit: `controller.k4 [m^2/s]`."""
    name = [part for part in field.split(".") if not part.isdigit()][-1]
    unit = FIELD_UNITS.get(name, "m" if name.endswith("_radius") else None)
    return f"{field} [{unit}]" if unit else f"{field} [unit: docs/scene-format.md]"


def columns(metric):
    if metric == "p_contact":
        return "p_contact", "p_contact_ci95_lo", "p_contact_ci95_hi"
    return metric + "_mean", metric + "_ci95_lo", metric + "_ci95_hi"


def main():
    if len(sys.argv) != 2:
        fail("usage: sweep_plots.py SWEEP_DIR")
    folder = sys.argv[1]
    try:
        with open(os.path.join(folder, "sweep.json")) as f:
            parameters = json.load(f)["parameters"]
        with open(os.path.join(folder, "points.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, KeyError, ValueError) as e:
        fail(f"cannot read the sweep in {folder}: {e}")
    plots = os.path.join(folder, "plots")
    os.makedirs(plots, exist_ok=True)
    for name in os.listdir(plots):  # this sweep's plots only
        if name.endswith(".png"):
            os.remove(os.path.join(plots, name))
    numeric = [p for p in parameters if rows and all(not math.isnan(number(r[p])) for r in rows if r[p] != "")]
    for x in numeric:
        others = [p for p in parameters if p != x]
        # The rows that set x, grouped by the other parameters' values.
        groups = {}
        for r in rows:
            if r[x] == "":
                continue
            key = tuple(r[o] for o in others)
            groups.setdefault(key, []).append(r)
        random_points = all(len(g) == 1 for g in groups.values()) and len(groups) > 1
        for metric, label in METRICS:
            mean_c, lo_c, hi_c = columns(metric)
            fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
            drawn = []
            for k, (key, group) in enumerate(sorted(groups.items())[:MAX_LINES] if not random_points else [((), [r for g in groups.values() for r in g])]):
                group = sorted(group, key=lambda r: number(r[x]))
                xs = [number(r[x]) for r in group]
                ms = [number(r[mean_c]) for r in group]
                los = [number(r[lo_c]) for r in group]
                his = [number(r[hi_c]) for r in group]
                colour = COLOURS[k % len(COLOURS)]
                name = ", ".join(f"{o} = {v if v else '(scene)'}" for o, v in zip(others, key)) or None
                drawn.append({"name": name, "x": xs, "mean": ms, "lo": los, "hi": his})
                if random_points:
                    err = [[m - lo if not math.isnan(lo) else 0 for m, lo in zip(ms, los)],
                           [hi - m if not math.isnan(hi) else 0 for m, hi in zip(ms, his)]]
                    ax.errorbar(xs, ms, yerr=err, fmt="o", color=colour, ms=4, capsize=2)
                else:
                    ax.plot(xs, ms, "o-", color=colour, label=name, ms=4)
                    band = [(a, lo, hi) for a, lo, hi in zip(xs, los, his) if not (math.isnan(lo) or math.isnan(hi))]
                    if band:
                        ax.fill_between([b[0] for b in band], [b[1] for b in band], [b[2] for b in band],
                                        color=colour, alpha=0.2, linewidth=0)
            ax.set_xlabel(field_label(x))
            ax.set_ylabel(label)
            ax.set_title(f"{label} against {x} (95 % interval)", fontsize=10)
            ax.grid(alpha=0.3)
            if len(groups) > 1 and not random_points:
                ax.legend(fontsize=7)
            fig.tight_layout()
            finite = [{k: ([v if math.isfinite(v) else None for v in vs] if isinstance(vs, list) else vs)
                       for k, vs in line.items()} for line in drawn]
            numbers = json.dumps({"x": x, "metric": metric, "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                                  "lines": finite}, allow_nan=False)
            fig.savefig(os.path.join(plots, f"{metric}_vs_{x.replace('.', '_')}.png"), metadata={"Description": numbers})
            plt.close(fig)


if __name__ == "__main__":
    main()
