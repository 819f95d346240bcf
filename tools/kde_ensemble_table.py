#!/usr/bin/python3
"""The density methods' ensemble table of docs/performance.md, from the sweeps of scenes/sweeps/kde/:

    build/tubeswarm sweep scenes/sweeps/kde/paper_narrow.yaml --out out/kde_paper
    build/tubeswarm sweep scenes/sweeps/kde/cosine_neck.yaml --out out/kde_neck
    build/tubeswarm sweep scenes/sweeps/kde/wide_10k.yaml --out out/kde_10k
    /usr/bin/python3 tools/kde_ensemble_table.py out/kde_paper out/kde_neck out/kde_10k

Each row is one method on one scene: the mean of each metric over the runs with its 95 % Student t interval
(points.csv), the runs with any contact, and whether each interval overlaps the reference method's (exact
where the sweep has it, else cutoff). Standard library only; Debian's /usr/bin/python3."""

import csv
import os
import sys

METRICS = [  # points.csv's column stem, the table's heading
    ("exits", "exits"),
    ("first_exit_time", "first exit [s]"),
    ("mean_exit_time", "mean exit time [s]"),
    ("makespan", "makespan [s]"),
    ("amd_mean", "AMD [m]"),
    ("min_robot_distance", "min robot distance [m]"),
    ("min_wall_distance", "min wall distance [m]"),
]


def interval(row, stem):
    """(mean, lo, hi, n) of a metric, or None when no run reached it."""
    if not row.get(stem + "_mean"):
        return None
    lo, hi = row.get(stem + "_ci95_lo"), row.get(stem + "_ci95_hi")
    mean = float(row[stem + "_mean"])
    return (mean, float(lo) if lo else mean, float(hi) if hi else mean, int(row[stem + "_n"]))


def shown(value):
    return "%.4g" % value


def main(folders):
    if not folders:
        sys.exit(__doc__)
    print("| scene | kde_method | runs | " + " | ".join(h for _, h in METRICS) + " | runs with a contact |")
    print("|---" * (4 + len(METRICS)) + "|")
    overlaps_all = True
    for folder in folders:
        with open(os.path.join(folder, "points.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(folder, "runs.csv"), newline="") as f:
            scene = next(csv.DictReader(f)).get("scene", os.path.basename(folder.rstrip("/")))
        methods = [r["controller.kde_method"] for r in rows]
        reference = rows[methods.index("exact")] if "exact" in methods else rows[methods.index("cutoff")]
        for row in rows:
            cells = []
            for stem, _ in METRICS:
                got, ref = interval(row, stem), interval(reference, stem)
                if got is None:
                    cells.append("none reached")
                    continue
                text = "%s [%s, %s]" % (shown(got[0]), shown(got[1]), shown(got[2]))
                if got[3] != int(row["done"]):
                    text += " (%d runs)" % got[3]
                if row is not reference and ref is not None:
                    overlap = got[1] <= ref[2] and ref[1] <= got[2]
                    overlaps_all = overlaps_all and overlap
                    text += "" if overlap else " **no overlap**"
                cells.append(text)
            print("| %s | %s | %s | %s | %s |" % (scene, row["controller.kde_method"], row["done"], " | ".join(cells),
                                                  row["contact_runs"]))
    print()
    print("every interval overlaps the reference's" if overlaps_all else "some intervals do not overlap the reference's")


if __name__ == "__main__":
    main(sys.argv[1:])
