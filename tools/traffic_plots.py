#!/usr/bin/env python3
"""The fundamental diagram of a tubeswarm sweep over inflow runs (docs/traffic.md), as PNG files.

Usage: /usr/bin/python3 tools/traffic_plots.py SWEEP_DIR [--by FIELD]

Reads SWEEP_DIR/sweep.json (the swept parameters), SWEEP_DIR/runs.csv (each run's swept fields) and each
run's runs/<id>/summary.json ("flow": the flux, density and speed of every output.sections entry and of the exit over the measurement window) and writes to
SWEEP_DIR/traffic/:
- flux_density_<k>.png: flux [robots/s] against density [robots/m] at section k, one line per value of FIELD
  (default: controller.k4, else the first swept field that is not the inflow rate), each point one rate, with
  95 % Student t intervals of both means over the repetitions;
- speed_density_<k>.png: mean speed dl/dt [m/s] against density the same way;
- exit_flux.png: the flux through the exit C(L) against the inflow rate [robots/s], with the line flux = rate;
- traffic.md: the same numbers as tables, and each line's capacity (its largest mean exit flux).
Each PNG carries the numbers it draws as JSON in its "Description" text chunk (NaN as null).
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
    print("traffic_plots.py: matplotlib is not installed (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(3)

RATE = "robots.inflow.rate"
COLOURS = ["#d1495b", "#00798c", "#edae49", "#30638e", "#66a182", "#8d96a3", "#2e4057", "#c97b84"]
# Student's t(0.975, dof) for dof = 1..30, to the double (the sweep's points.csv uses the same quantiles);
# above 30 the normal 1.96 is within 2 %.
T975 = [12.706204736432095, 4.302652729911275, 3.182446305284263, 2.7764451051977987, 2.5705818366147395,
        2.4469118487916806, 2.3646242510102993, 2.3060041350333704, 2.2621571627409915, 2.2281388519649385,
        2.200985160082949, 2.1788128296634177, 2.1603686564610127, 2.1447866879169273, 2.131449545559323,
        2.1199052992210112, 2.1098155778331806, 2.10092204024096, 2.093024054408263, 2.0859634472658364,
        2.079613844727662, 2.0738730679040147, 2.0686576104190406, 2.0638985616280205, 2.059538552753294,
        2.055529438642871, 2.0518305164802833, 2.048407141795244, 2.045229642132703, 2.0422724563012373]


def fail(message):
    print("traffic_plots.py: " + message, file=sys.stderr)
    sys.exit(2)


def interval(values):
    """Mean and the 95 % t interval's half-width of the finite values (NaN: none; 0 width: one)."""
    v = [x for x in values if x is not None and math.isfinite(x)]
    if not v:
        return math.nan, math.nan, 0
    mean = sum(v) / len(v)
    if len(v) < 2:
        return mean, 0.0, len(v)
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1))
    t = T975[len(v) - 2] if len(v) - 1 <= len(T975) else 1.96
    return mean, t * sd / math.sqrt(len(v)), len(v)


def plain(x):
    return None if isinstance(x, float) and not math.isfinite(x) else x


def read_runs(sweep):
    path = os.path.join(sweep, "runs.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror} (expected the folder of a finished tubeswarm sweep)")
    if not rows or "run" not in rows[0]:
        fail(f"{path} has no runs")
    runs = []
    for row in rows:
        if row.get("status") != "done":
            continue
        summary_path = os.path.join(sweep, "runs", row["run"], "summary.json")
        try:
            with open(summary_path) as f:
                summary = json.load(f)
        except (OSError, ValueError) as e:
            fail(f"cannot read {summary_path}: {e}")
        if "flow" not in summary:
            fail(f"{summary_path} has no flow figures: expected runs with robots.inflow or output.sections")
        runs.append((row, summary))
    if not runs:
        fail(f"{path}: no run is done")
    return runs


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    sweep = argv[1]
    by = None
    if len(argv) == 4 and argv[2] == "--by":
        by = argv[3]
    elif len(argv) != 2:
        fail("usage: traffic_plots.py SWEEP_DIR [--by FIELD]")
    runs = read_runs(sweep)
    # The swept fields are the manifest's parameters: runs.csv's other dotted columns are summary fields.
    manifest_path = os.path.join(sweep, "sweep.json")
    try:
        with open(manifest_path) as f:
            swept = list(json.load(f)["parameters"])
    except (OSError, ValueError, KeyError, TypeError) as e:
        fail(f"cannot read the swept parameters from {manifest_path}: {e}")
    if RATE not in runs[0][0]:
        fail(f"the sweep does not sweep {RATE}: expected a sweep of the inflow rate (scenes/sweeps/fundamental_diagram.yaml)")
    if by is None:
        others = [k for k in swept if k != RATE and k in runs[0][0] and any(r[0][k] for r in runs)]
        by = "controller.k4" if "controller.k4" in others else (others[0] if others else None)
    elif by not in runs[0][0]:
        fail(f"--by {by}: the sweep has no such field (its fields: {', '.join(swept)})")

    # Per line (FIELD's value) and rate: the repetitions' figures.
    groups = {}
    for row, s in runs:
        key = (row[by] if by else "", float(row[RATE]))
        groups.setdefault(key, []).append(s["flow"])
    lines = sorted({k[0] for k in groups}, key=lambda v: (float(v) if v.replace(".", "", 1).isdigit() else math.inf, v))
    sections = runs[0][1]["flow"]["sections"]
    out = os.path.join(sweep, "traffic")
    os.makedirs(out, exist_ok=True)
    label = by or "line"
    tables = []

    def series(line, pick):
        rates = sorted(r for (v, r) in groups if v == line)
        pts = []
        for rate in rates:
            flows = groups[(line, rate)]
            # x None: the rate itself, set by the sweep rather than measured
            pts.append((rate,) + tuple((rate, 0.0, len(flows)) if pick_one is None else interval([pick_one(f) for f in flows])
                                       for pick_one in pick))
        return pts

    def draw(name, xlabel, ylabel, title, picks, identity=False):
        fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=110)
        numbers = {"x": xlabel, "y": ylabel, "by": label, "lines": []}
        for n, line in enumerate(lines):
            pts = series(line, picks)
            xs = [p[1][0] for p in pts]
            ys = [p[2][0] for p in pts]
            colour = COLOURS[n % len(COLOURS)]
            ax.errorbar(xs, ys, xerr=[p[1][1] for p in pts], yerr=[p[2][1] for p in pts], color=colour, marker="o",
                        markersize=4, capsize=2, linewidth=1.2, label=f"{label} = {line}")
            numbers["lines"].append({"name": line, "rate": [p[0] for p in pts],
                                     "x": [plain(x) for x in xs], "x_half_width": [plain(p[1][1]) for p in pts],
                                     "y": [plain(y) for y in ys], "y_half_width": [plain(p[2][1]) for p in pts],
                                     "runs": [p[2][2] for p in pts]})
        if identity:
            top = max(r for (_, r) in groups)
            ax.plot([0, top], [0, top], color="#999999", linestyle=":", linewidth=1, label="flux = rate")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), metadata={"Description": json.dumps(numbers, allow_nan=False)})
        plt.close(fig)
        return numbers

    for k, sec in enumerate(sections, start=1):
        where = f"section {k} (l = {sec['l']:.2f} m)"
        density = lambda f, k=k: f["sections"][k - 1]["density_mean"]
        flux = lambda f, k=k: f["sections"][k - 1]["flux"]
        speed = lambda f, k=k: f["sections"][k - 1]["speed_mean"]
        fd = draw(f"flux_density_{k}.png", "density [robots/m]", "flux [robots/s]", f"flux against density, {where}",
                  (density, flux))
        draw(f"speed_density_{k}.png", "density [robots/m]", "speed dl/dt [m/s]", f"speed against density, {where}",
             (density, speed))
        tables.append((where, fd))
    exit_numbers = draw("exit_flux.png", "inflow rate [robots/s]", "exit flux [robots/s]",
                        "flux through the exit C(L) against the inflow rate", (None, lambda f: f["exit"]["flux"]),
                        identity=True)
    md = [f"# Traffic of {os.path.basename(os.path.normpath(sweep))}", "",
          "Means over the repetitions with 95 % Student t half-widths; the measurement window is summary.json's "
          "flow.measure_from to the run's end.", "", "## Exit flux [robots/s] and capacity", "",
          f"| {label} | " + " | ".join(f"rate {r:g}" for r in exit_numbers["lines"][0]["rate"]) + " | capacity |",
          "|---|" + "---|" * (len(exit_numbers["lines"][0]["rate"]) + 1)]
    for line in exit_numbers["lines"]:
        cells = [f"{y:.3f} ± {h:.3f}" if y is not None else "-" for y, h in zip(line["y"], line["y_half_width"])]
        finite = [y for y in line["y"] if y is not None]
        md.append(f"| {line['name']} | " + " | ".join(cells) + f" | {max(finite):.3f} |")
    for where, numbers in tables:
        md += ["", f"## {where}: density [robots/m] and flux [robots/s]", "",
               f"| {label} | rate | density | flux |", "|---|---|---|---|"]
        for line in numbers["lines"]:
            for r, x, xh, y, yh in zip(line["rate"], line["x"], line["x_half_width"], line["y"], line["y_half_width"]):
                d = f"{x:.3f} ± {xh:.3f}" if x is not None else "-"
                q = f"{y:.3f} ± {yh:.3f}" if y is not None else "-"
                md.append(f"| {line['name']} | {r:g} | {d} | {q} |")
    with open(os.path.join(out, "traffic.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"traffic_plots.py: wrote {out}/ ({2 * len(sections) + 1} plots, traffic.md)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
