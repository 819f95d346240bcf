"""Stepping a simulation from Python and plotting it with matplotlib: the swarm every 5 s over the tube's
walls, coloured by the density rho_hat, and the mean l over time.

    tools/python.sh docs/examples/python_stepping.py [OUT.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tubeswarm  # noqa: E402

scene = tubeswarm.load_scene("scenes/paper_narrow.yaml", set={"simulation.duration": 30})
sim = tubeswarm.Simulation(scene)
upper, lower = scene.walls()
fig, (tube, progress) = plt.subplots(2, 1, figsize=(10, 6), height_ratios=(2, 1))
tube.plot(*upper.T, "k-", lw=0.8)
tube.plot(*lower.T, "k-", lw=0.8)
times, mean_l, snapshots = [], [], []
while not sim.done:
    sim.step(10)  # 0.1 s
    inside = sim.in_tube  # a read-only view of the simulation's memory: no copy
    times.append(sim.t)
    mean_l.append(sim.l[inside].mean() if inside.any() else np.nan)
    if round(sim.t, 6) % 5 == 0:
        snapshots.append((sim.positions[inside], sim.rho_hat[inside]))  # fancy indexing copies
p = np.concatenate([s[0] for s in snapshots])
dots = tube.scatter(p[:, 0], p[:, 1], c=np.concatenate([s[1] for s in snapshots]), s=8, cmap="viridis")
fig.colorbar(dots, ax=tube, label="rho_hat [1/m^2]")
tube.set_aspect("equal")
tube.set_title(f"{scene.name}: the swarm every 5 s, coloured by rho_hat")
progress.plot(times, mean_l)
progress.set_xlabel("t [s]")
progress.set_ylabel("mean l [m]")
out = sys.argv[1] if len(sys.argv) > 1 else "out/stepping.png"
fig.savefig(out, dpi=100)
print(f"{sim.exited_count} exited by t = {sim.t:.1f} s; min robot distance {sim.min_robot_distance:.3f} m; wrote {out}")
