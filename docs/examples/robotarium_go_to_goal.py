"""Go-to-goal with barrier certificates, a Robotarium script: eight GRITSbots on a circle swap places with the
robot opposite, head-on through the centre, while a single-integrator barrier certificate keeps them apart.

It runs unchanged on the Robotarium's simulator and testbed and on tubeswarm but for its import line:

    from rps.robotarium import Robotarium          # the Robotarium (rps)
    from tubeswarm.robotarium import Robotarium    # tubeswarm: Box2D bodies, contacts and walls

Everything else is plain numpy and cvxopt: the barrier certificate and the single-integrator to unicycle
mapping are written out here (as rps.utilities provides them), so the script needs nothing of either backend
but the Robotarium object.

    tools/python.sh docs/examples/robotarium_go_to_goal.py                 # with barrier certificates
    tools/python.sh docs/examples/robotarium_go_to_goal.py --no-barriers   # without: the robots collide

On tubeswarm, TUBESWARM_ROBOTARIUM_OUT=DIR writes the run's files (summary.json, contacts.csv, ...) into DIR,
and TUBESWARM_ROBOTARIUM_REAL_TIME=0 / TUBESWARM_ROBOTARIUM_FIGURE=0 run it as fast as it goes, without a
figure.
"""
import sys

import numpy as np
from cvxopt import matrix, solvers

from tubeswarm.robotarium import Robotarium  # on the Robotarium: from rps.robotarium import Robotarium

solvers.options["show_progress"] = False

N = 8
RING = 0.7            # [m] radius of the circle the robots start on
PROJECTION = 0.05     # [m] the single-integrator point ahead of each robot's centre
SAFETY = 0.22         # [m] distance the barrier keeps between those points
BARRIER_GAIN = 100.0  # gamma of the barrier condition
SPEED = 0.15          # [m/s] the largest single-integrator speed asked
GOAL_ERROR = 0.02     # [m] a robot is at its goal within this
MAX_ITERATIONS = 3000  # about 100 s


def uni_to_si_states(poses):
    """The points PROJECTION ahead of the centres, 2 x N."""
    return poses[:2] + PROJECTION * np.vstack((np.cos(poses[2]), np.sin(poses[2])))


def si_to_uni_dyn(dxi, poses, angular_limit=np.pi):
    """Unicycle commands (v, omega) that move the points PROJECTION ahead at the velocities dxi (2 x N):
    v = cos(theta) u_x + sin(theta) u_y, omega = (-sin(theta) u_x + cos(theta) u_y) / PROJECTION."""
    c, s = np.cos(poses[2]), np.sin(poses[2])
    v = c * dxi[0] + s * dxi[1]
    omega = (-s * dxi[0] + c * dxi[1]) / PROJECTION
    return np.vstack((v, np.clip(omega, -angular_limit, angular_limit)))


def si_position_controller(points, goals, gain=1.0, limit=SPEED):
    """A proportional velocity towards the goals, its magnitude capped at `limit`."""
    dxi = gain * (goals - points)
    norms = np.linalg.norm(dxi, axis=0)
    too_fast = norms > limit
    dxi[:, too_fast] *= limit / norms[too_fast]
    return dxi


def si_barrier_certificate(dxi, points, boundaries, safety=SAFETY, gain=BARRIER_GAIN, limit=SPEED):
    """The velocities nearest dxi (least squares) for which every pair's h_ij = |x_i - x_j|^2 - safety^2 and
    every robot's distances to the arena's sides keep dh/dt >= -gain h^3: the quadratic programme
    min |u - dxi|^2 subject to -2 (x_i - x_j).(u_i - u_j) <= gain h_ij^3 and the walls' rows."""
    n = dxi.shape[1]
    norms = np.linalg.norm(dxi, axis=0)
    too_fast = norms > limit
    dxi = dxi.copy()
    dxi[:, too_fast] *= limit / norms[too_fast]
    rows, bounds = [], []
    for i in range(n - 1):
        for j in range(i + 1, n):
            e = points[:, i] - points[:, j]
            h = e @ e - safety ** 2
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2] = -2 * e
            row[2 * j:2 * j + 2] = 2 * e
            rows.append(row)
            bounds.append(gain * h ** 3)
    x_min, y_min = boundaries[0], boundaries[1]
    x_max, y_max = boundaries[0] + boundaries[2], boundaries[1] + boundaries[3]
    margin = safety / 2
    for i in range(n):
        for axis, sign, edge in ((0, 1, x_max), (0, -1, x_min), (1, 1, y_max), (1, -1, y_min)):
            h = sign * (edge - points[axis, i]) - margin  # the distance to that side, less the margin
            row = np.zeros(2 * n)
            row[2 * i + axis] = sign  # sign * u <= gain h^3
            rows.append(row)
            bounds.append(gain * h ** 3)
    G = matrix(np.array(rows))
    b = matrix(np.array(bounds))
    P = matrix(2.0 * np.eye(2 * n))
    q = matrix(-2.0 * dxi.T.reshape(-1))
    solution = solvers.qp(P, q, G, b)
    return np.reshape(np.array(solution["x"]), (n, 2)).T


def main(barriers=True):
    angles = np.arange(N) * 2 * np.pi / N
    # Each robot starts on the circle, turned a little off the centre, and its goal is the opposite point.
    initial_conditions = np.vstack((RING * np.cos(angles), RING * np.sin(angles), angles + np.pi + 0.3))
    goals = -initial_conditions[:2]

    r = Robotarium(number_of_robots=N, show_figure=True, initial_conditions=initial_conditions,
                   sim_in_real_time=True)
    x = r.get_poses()
    r.step()
    for _ in range(MAX_ITERATIONS):
        x = r.get_poses()
        points = uni_to_si_states(x)
        if np.all(np.linalg.norm(points - goals, axis=0) < GOAL_ERROR):
            break
        dxi = si_position_controller(points, goals)
        if barriers:
            dxi = si_barrier_certificate(dxi, points, r.boundaries)
        r.set_velocities(np.arange(N), si_to_uni_dyn(dxi, x))
        r.step()
    error = np.linalg.norm(uni_to_si_states(x) - goals, axis=0)
    print("largest distance to a goal: %.4f m" % error.max())
    r.call_at_scripts_end()


if __name__ == "__main__":
    main(barriers="--no-barriers" not in sys.argv[1:])
