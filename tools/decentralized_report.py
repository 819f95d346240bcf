#!/usr/bin/python3
"""The decentralized controller against the centralized one (docs/decentralized.md), from two sweeps' runs.csv.

    tools/decentralized_report.py out/dec out/dec_ref docs/images [RUN]

out/dec: tubeswarm sweep scenes/sweeps/paper_decentralized.yaml; out/dec_ref: ... paper_decentralized_reference.yaml.
Prints the Markdown tables (per point: mean over its repetitions, and the t interval of AMD's mean) and draws
decentralized_amd.png, decentralized_estimates.png and decentralized_sensing.png into the images folder; with
RUN (a run's output folder), also decentralized_timeline.png of its metrics.csv: the graph's components, the
robots' N estimates and their R_O errors over time.
"""
import csv
import math
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

T95 = {4: 2.776, 19: 2.093}  # Student's t, 97.5 % quantile, by degrees of freedom (n = 5 and n = 20)


def rows(folder):
    with open(f"{folder}/runs.csv", newline="") as f:
        return [r for r in csv.DictReader(f) if r["status"] == "done"]


def number(r, key):
    v = r.get(key, "")
    return float(v) if v not in ("", "nan", "null") else math.nan


def mean_ci(values):
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, math.nan
    return m, T95.get(len(values) - 1, 2.0) * statistics.stdev(values) / math.sqrt(len(values))


def contacts(r):
    return number(r, "contacts.robot_robot") + number(r, "contacts.robot_wall")


def main(dec_dir, ref_dir, images):
    ref = rows(ref_dir)
    ref_amd, ref_amd_ci = mean_ci([number(r, "amd_mean") for r in ref])
    ref_exits = statistics.fmean(number(r, "exited") for r in ref)
    ref_err = statistics.fmean(number(r, "density_l2_error_final") for r in ref)
    ref_contacts = sum(contacts(r) > 0 for r in ref)
    points = defaultdict(list)
    for r in rows(dec_dir):
        key = (number(r, "controller.sensing_radius"), number(r, "controller.comm_radius"), number(r, "controller.message_loss"))
        points[key].append(r)

    print(f"flow_adaptive (centralized), {len(ref)} runs: exits {ref_exits:.2f}, AMD {ref_amd:.3f} +- {ref_amd_ci:.3f} m, "
          f"final density error {ref_err:.4f}, runs with a contact {ref_contacts}\n")
    print("| sensing [m] | comm [m] | loss | runs | exits | AMD [m] (95 %) | final density error | runs with a contact | "
          "\\|l_b,i - l_b\\| [m] | \\|l_f,i - l_f\\| [m] | \\|rho_hat_i - rho_hat(p_i)\\| [1/m^2] | \\|N_i - N\\| | components (most) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    table = {}
    for key in sorted(points):
        rs = points[key]
        amd, ci = mean_ci([number(r, "amd_mean") for r in rs])
        row = {
            "runs": len(rs),
            "exits": statistics.fmean(number(r, "exited") for r in rs),
            "amd": amd, "amd_ci": ci,
            "err": statistics.fmean(number(r, "density_l2_error_final") for r in rs),
            "contact_runs": sum(contacts(r) > 0 for r in rs),
            "lb": statistics.fmean(number(r, "estimates.l_b_error_mean") for r in rs),
            "lf": statistics.fmean(number(r, "estimates.l_f_error_mean") for r in rs),
            "rho": statistics.fmean(number(r, "estimates.rho_hat_error_mean") for r in rs),
            "n": statistics.fmean(number(r, "estimates.n_error_mean") for r in rs),
            "components": max(number(r, "estimates.graph_components_max") for r in rs),
        }
        table[key] = row
        sensing, comm, loss = key
        print(f"| {sensing:g} | {comm:g} | {loss:g} | {row['runs']} | {row['exits']:.2f} | {amd:.3f} +- {ci:.3f} | "
              f"{row['err']:.4f} | {row['contact_runs']} | {row['lb']:.3f} | {row['lf']:.3f} | {row['rho']:.2e} | "
              f"{row['n']:.2f} | {row['components']:g} |")

    radii = sorted({k[1] for k in table})
    losses = sorted({k[2] for k in table})
    h = 2.0
    # AMD and exits with sensing = comm, a line per loss, the centralized band behind.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for loss in losses:
        xs = [r / h for r in radii if (r, r, loss) in table]
        axes[0].errorbar(xs, [table[(r, r, loss)]["amd"] for r in radii if (r, r, loss) in table],
                         yerr=[table[(r, r, loss)]["amd_ci"] for r in radii if (r, r, loss) in table],
                         marker="o", capsize=3, label=f"decentralized, loss {loss:g}")
        axes[1].plot(xs, [table[(r, r, loss)]["exits"] for r in radii if (r, r, loss) in table], marker="o",
                     label=f"loss {loss:g}")
    for ax, value, band in ((axes[0], ref_amd, ref_amd_ci), (axes[1], ref_exits, 0.0)):
        ax.axhspan(value - band, value + band, color="0.85")
        ax.axhline(value, color="0.3", linestyle="--", label="flow_adaptive (centralized)")
        ax.set_xlabel("sensing = communication radius [h]")
    axes[0].set_ylabel("mean AMD, t >= 5 s [m]")
    axes[1].set_ylabel("robots exited by t = 30 s")
    axes[0].legend(fontsize=8)
    fig.suptitle("Paper's main scenario: decentralized against centralized (5 runs a point, 20 centralized)")
    fig.tight_layout()
    fig.savefig(f"{images}/decentralized_amd.png", dpi=110)

    # What the estimates do: R_O's ends and N, against the communication radius (sensing = 16 m).
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    top = max(k[0] for k in table)
    for loss in losses:
        keys = [(top, r, loss) for r in radii if (top, r, loss) in table]
        xs = [k[1] / h for k in keys]
        axes[0].plot(xs, [table[k]["lb"] for k in keys], marker="o", label=f"loss {loss:g}")
        axes[1].plot(xs, [table[k]["lf"] for k in keys], marker="o", label=f"loss {loss:g}")
        axes[2].plot(xs, [table[k]["n"] for k in keys], marker="o", label=f"loss {loss:g}")
    for ax, label in zip(axes, ["mean |l_b,i - l_b| [m]", "mean |l_f,i - l_f| [m]", "mean |N_i - N|"]):
        ax.set_xlabel(f"communication radius [h] (sensing {top:g} m)")
        ax.set_ylabel(label)
        ax.set_yscale("log")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{images}/decentralized_estimates.png", dpi=110)

    # The density estimate's own radius: AMD against sensing radius, communication 16 m.
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    comm = max(radii)
    for loss in losses:
        keys = [(s, comm, loss) for s in sorted({k[0] for k in table}) if (s, comm, loss) in table]
        ax.errorbar([k[0] / h for k in keys], [table[k]["amd"] for k in keys], yerr=[table[k]["amd_ci"] for k in keys],
                    marker="o", capsize=3, label=f"loss {loss:g}")
    ax.axhspan(ref_amd - ref_amd_ci, ref_amd + ref_amd_ci, color="0.85")
    ax.axhline(ref_amd, color="0.3", linestyle="--", label="flow_adaptive")
    ax.set_xlabel(f"sensing radius [h] (communication {comm:g} m)")
    ax.set_ylabel("mean AMD, t >= 5 s [m]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{images}/decentralized_sensing.png", dpi=110)


def timeline(run, images):
    with open(f"{run}/metrics.csv", newline="") as f:
        rs = [r for r in csv.DictReader(f) if r["graph_components"] != "nan"]
    t = [float(r["t"]) for r in rs]
    col = lambda name: [float(r[name]) for r in rs]  # noqa: E731
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    axes[0].plot(t, col("graph_components"), color="tab:purple")
    axes[0].set_ylabel("graph components")
    axes[1].plot(t, col("in_tube"), color="0.2", linestyle="--", label="N (robots in the tube)")
    axes[1].plot(t, col("n_estimate_mean"), label="mean N_i")
    axes[1].fill_between(t, col("n_estimate_min"), col("n_estimate_max"), alpha=0.3, label="min .. max N_i")
    axes[1].set_ylabel("N estimates")
    axes[1].legend(fontsize=8)
    for name, label in (("l_b_error", "|l_b,i - l_b|"), ("l_f_error", "|l_f,i - l_f|")):
        line, = axes[2].plot(t, col(name + "_mean"), label=f"mean {label}")
        axes[2].plot(t, col(name + "_max"), color=line.get_color(), alpha=0.4, label=f"max {label}")
    axes[2].set_ylabel("R_O's ends: error [m]")
    axes[2].set_xlabel("t [s]")
    axes[2].legend(fontsize=8)
    fig.suptitle(f"{run}: what the estimates do as the graph splits")
    fig.tight_layout()
    fig.savefig(f"{images}/decentralized_timeline.png", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    main(*sys.argv[1:4])
    if len(sys.argv) == 5:
        timeline(sys.argv[4], sys.argv[3])
