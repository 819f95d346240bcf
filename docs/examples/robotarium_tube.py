"""The paper's Robotarium experiment as a Robotarium script: ten GRITSbots round the elliptical ring of
scenes/robotarium_annular.yaml for 150 s, driven by tubeswarm's flow-adaptive controller called from Python
(tube_velocities: the law of model.md section 5 for the points 0.05 m ahead of the centres), mapped to
unicycle commands by the near-identity mapping, on the Robotarium backend with the ring as Box2D walls.

    tools/python.sh docs/examples/robotarium_tube.py [OUT_DIR]

The loop is a Robotarium script's: get_poses(), set_velocities(ids, dxu), step(), and debug() at the end. On
the testbed tube_velocities would be the script's own implementation of the law.
"""
import sys

import numpy as np

from tubeswarm.robotarium import Robotarium, tube_velocities

N = 10
PROJECTION = 0.05   # [m] the controlled point ahead of each centre (the ring scene's lookahead)
ITERATIONS = 4545   # 150 s at 0.033 s
# The paper's start: on the ring's curve, a tenth of its parameter apart, heading along it (counter-clockwise).
s = 0.24 + 2 * np.pi * np.arange(N) / N
initial = np.vstack((1.15 * np.cos(s), 0.6 * np.sin(s), np.arctan2(0.6 * np.cos(s), -1.15 * np.sin(s))))


def si_to_uni(dxi, poses):
    """(v, omega) moving the points PROJECTION ahead of the centres at dxi (2 x N)."""
    c, s = np.cos(poses[2]), np.sin(poses[2])
    return np.vstack((c * dxi[0] + s * dxi[1], (-s * dxi[0] + c * dxi[1]) / PROJECTION))


r = Robotarium(number_of_robots=N, show_figure=False, sim_in_real_time=False, initial_conditions=initial,
               tube="scenes/robotarium_annular.yaml", out=sys.argv[1] if len(sys.argv) > 1 else None)
turned = np.zeros(N)  # [rad] each robot's angle round the ring's centre, summed step by step
last = s.copy()
for _ in range(ITERATIONS):
    x = r.get_poses()
    now = np.arctan2(x[1] / 0.6, x[0] / 1.15)
    turned += np.angle(np.exp(1j * (now - last)))
    last = now
    dxi = tube_velocities(r)           # the flow-adaptive controller's velocities, 2 x N
    r.set_velocities(np.arange(N), si_to_uni(dxi, x))
    r.step()
report = r.debug()
laps = turned / (2 * np.pi)
print(f"after {ITERATIONS * 0.033:.0f} s: {laps.min():.2f} to {laps.max():.2f} laps round the ring")
