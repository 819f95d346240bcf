"""One frame of a run redrawn from its trajectories.h5 alone (docs/outputs.md): the tube's walls and curve,
the robots in the tube at time T coloured by rho_hat, their velocities as arrows, and the narrow sections.

    build/tubeswarm run scenes/paper_narrow.yaml --out out/fa --set output.trajectories=true
    tools/python.sh docs/examples/redraw_frame.py out/fa/trajectories.h5 20 out/frame_20s.png
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402

path, when, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
with h5py.File(path, "r") as f:
    row = int(np.argmin(np.abs(f["t"][()] - when)))  # the output step nearest T
    t = f["t"][row]
    inside = f["in_tube"][row].astype(bool)
    p, v, rho = f["positions"][row][inside], f["velocities"][row][inside], f["rho_hat"][row][inside]
    curve, upper, lower = f["tube/curve"][()], f["tube/upper_wall"][()], f["tube/lower_wall"][()]
    sections, l = f["tube/narrow_sections"][()], f["tube/l"][()]
    r_s, name = f.attrs["safety_radius"], f.attrs["source"]

fig, ax = plt.subplots(figsize=(12, 4))
ax.plot(*upper.T, "k-", lw=1)
ax.plot(*lower.T, "k-", lw=1)
ax.plot(*curve.T, ":", color="0.6", lw=0.8)
for start, end, _at, _r in sections:  # the narrow sections shaded along the curve
    span = (l >= start) & (l <= end)
    ax.plot(*curve[span].T, "-", color="tab:orange", lw=6, alpha=0.3)
# Each robot its safety disc of radius r_s, in data units.
dots = EllipseCollection(2 * r_s, 2 * r_s, 0, units="xy", offsets=p, offset_transform=ax.transData, cmap="viridis",
                         zorder=3)
dots.set_array(rho)
ax.add_collection(dots)
ax.quiver(p[:, 0], p[:, 1], v[:, 0], v[:, 1], color="tab:red", angles="xy", scale_units="xy", scale=1, width=0.002,
          zorder=4)  # each arrow 1 s of travel
fig.colorbar(dots, ax=ax, label="rho_hat [1/m^2]")
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"{name}: t = {t:.2f} s, {inside.sum()} robots in the tube")
fig.savefig(out, dpi=100, bbox_inches="tight")
print(f"t = {t:.2f} s: {inside.sum()} robots drawn; wrote {out}")
