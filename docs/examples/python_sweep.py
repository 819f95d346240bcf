"""A sweep from Python, read into arrays: exits and the closest approach against the gain k1.

    tools/python.sh docs/examples/python_sweep.py [OUT_DIR]
"""
import sys

import tubeswarm

out = sys.argv[1] if len(sys.argv) > 1 else "out/k1_sweep"
result = tubeswarm.sweep("docs/examples/k1_sweep.yaml", out, jobs=2, frame=False)  # structured arrays
points = result.points
print(f"{'k1':>5} {'runs':>4} {'exits (95% CI)':>22} {'min robot distance [m]':>24}")
for p in points:
    print(f"{p['controller.k1']:>5g} {p['runs']:>4} {p['exits_mean']:>8.1f} ({p['exits_ci95_lo']:.1f}, "
          f"{p['exits_ci95_hi']:.1f}) {p['min_robot_distance_mean']:>24.3f}")
runs = result.runs
print(f"{len(runs)} runs; the closest of them: {runs['run'][runs['min_robot_distance'].argmin()]}")
