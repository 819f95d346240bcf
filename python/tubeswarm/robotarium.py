"""A Robotarium-compatible backend: a script written for the Robotarium's Python simulator (rps, its 2026
release) runs on tubeswarm's Box2D physics by changing one import line,

    from rps.robotarium import Robotarium          # on the Robotarium
    from tubeswarm.robotarium import Robotarium    # here

The robots are GRITSbots (../shared/docs/robotarium.md): unicycles of 0.11 m diameter whose wheels are clipped
one by one to 12.5 rad/s, on the 3.2 m x 2.0 m arena, whose edges are Box2D walls, at the 0.033 s step. What a
script commands (v, omega) is thresholded as the Robotarium does and executed exactly by the engine's unicycle
model; the report (debug(), call_at_scripts_end()) gives the Robotarium's own checks (collisions of the points
0.025 m ahead within 0.135 m, robots outside the arena, actuator limits) and what Box2D saw: contacts between
bodies and with the walls, the closest approach.

Differences from the Robotarium simulator:
- no initialization phase: the robots start at their initial poses (skip_initialization is accepted, and
  either way nothing drives them there);
- bodies are discs that Box2D keeps apart and inside the arena, so a collision the Robotarium only flags
  here also pushes the robots (and a robot driven at the edge is stopped by it);
- obstacles are drawn, not simulated; use_distance_sensors is accepted and get_distances() reads -1 (no
  reading), as the robots do with the sensors off; IMU and encoders are not simulated.

Ours: tube= a scene file whose virtual tube (and its Box2D walls) replaces the arena's, drawn under the
robots; tube_velocities(r) the flow-adaptive controller's velocities for the controlled points; out= a folder
for the run's files (metrics.csv, contacts.csv, violations.csv, stalls.csv, summary.json, robotarium.json,
figure.png), written by debug(); seed= the random initial poses' seed; duration= the longest run [s].
Environment variables set these for a script that cannot change: TUBESWARM_ROBOTARIUM_OUT (out),
TUBESWARM_ROBOTARIUM_FIGURE and TUBESWARM_ROBOTARIUM_REAL_TIME (0 or 1: replace show_figure and
sim_in_real_time).
"""
import io
import json
import math
import os
import shutil
import sys
import tempfile
import time
import warnings
import weakref

import numpy as np

from . import _tubeswarm
from .scene import load_scene
from .simulation import Simulation

__all__ = ["Robotarium", "tube_velocities", "generate_initial_conditions"]

# The Robotarium's numbers (robotarium.md).
TIME_STEP = 0.033
ROBOT_DIAMETER = 0.11
WHEEL_RADIUS = 0.016
BASE_LENGTH = 0.105
MAX_LINEAR_VELOCITY = 0.2
MAX_WHEEL_VELOCITY = MAX_LINEAR_VELOCITY / WHEEL_RADIUS  # 12.5 rad/s
MAX_ANGULAR_VELOCITY = 2 * (WHEEL_RADIUS / ROBOT_DIAMETER) * (MAX_LINEAR_VELOCITY / WHEEL_RADIUS)  # 3.64 rad/s
BOUNDARIES = [-1.6, -1.0, 3.2, 2.0]  # lower left corner, width, height
COLLISION_OFFSET = 0.025
COLLISION_DIAMETER = 0.135
MAX_ROBOTS = 50

# tubeswarm's model of them. r_s just above the body: the loader keeps safety discs (at the centres) apart
# and inside the walls at t = 0 (Assumption 3), and asks nothing more of the poses.
BODY_RADIUS = ROBOT_DIAMETER / 2
SAFETY_RADIUS = 0.056
AVOIDANCE_RADIUS = 0.07
# The controlled point's distance ahead of the centre. Executing (v, omega) does not depend on it: the backend
# turns (v, omega) into the point's velocity and the unicycle model turns it back. On the arena's own tube it
# is 0.03 m: that tube's exit C(L) is the arena's edge x = 1.6 (the loader keeps a tube inside its arena), and
# with 0.05 m a robot pressed against that wall (Box2D lets bodies sink a few mm) puts its point past C(L) and
# leaves the tube. 0.05 m, the Robotarium's mapping distance, on a scene's tube.
ARENA_LOOKAHEAD = 0.03
TUBE_LOOKAHEAD = 0.05
DURATION = 3600.0

_ENV_OUT = "TUBESWARM_ROBOTARIUM_OUT"
_ENV_FIGURE = "TUBESWARM_ROBOTARIUM_FIGURE"
_ENV_REAL_TIME = "TUBESWARM_ROBOTARIUM_REAL_TIME"
_ENV_VIDEO = "TUBESWARM_ROBOTARIUM_VIDEO"
_DRAW_EVERY = 10  # steps between figure updates


def _env_bool(name):
    value = os.environ.get(name)
    if value is None or value == "":
        return None
    return value.strip().lower() not in ("0", "false", "no", "off")


def generate_initial_conditions(n, spacing=0.2, width=2.5, height=1.5, seed=1):
    """n random poses (3 x n: x, y, theta) on distinct nodes of a grid at least `spacing` apart in a
    width x height rectangle round the arena's centre, headings uniform in [-pi, pi): the Robotarium's
    random initial conditions, drawn from `seed` (the same seed, the same poses)."""
    columns = int(math.floor(width / spacing + 1e-9)) + 1
    rows = int(math.floor(height / spacing + 1e-9)) + 1
    if n > columns * rows:
        raise ValueError(f"{n} robots do not fit {spacing} m apart in {width} m x {height} m")
    rng = np.random.default_rng(seed)
    cells = rng.choice(columns * rows, size=n, replace=False)
    xs = np.linspace(-width / 2, width / 2, columns)
    ys = np.linspace(-height / 2, height / 2, rows)
    poses = np.empty((3, n))
    poses[0] = xs[cells % columns]
    poses[1] = ys[cells // columns]
    poses[2] = rng.uniform(-math.pi, math.pi, n)
    return poses


def _num(x):
    return repr(float(x))


def _placement_yaml(poses):
    positions = ", ".join(f"[{_num(x)}, {_num(y)}]" for x, y in zip(poses[0], poses[1]))
    headings = ", ".join(_num(math.degrees(t)) for t in poses[2])  # the scene format's angles are degrees
    return f"[{{positions: [{positions}], headings: [{headings}]}}]"


def _unicycle_fields(lookahead):
    """The GRITSbot as tubeswarm's unicycle; speed and turn limits above what the wheels allow, so that the
    wheels (clipped one by one, as the Robotarium does) are the limit."""
    return {
        "robots.model": "unicycle",
        "robots.body_radius": BODY_RADIUS,
        "robots.lookahead": lookahead,
        "robots.wheel_radius": WHEEL_RADIUS,
        "robots.axle_length": BASE_LENGTH,
        "robots.max_wheel_speed": MAX_WHEEL_VELOCITY,
        "robots.max_speed": 0.21,
        "robots.max_turn_rate": 3.9,  # the wheels allow 2 r w_max / L = 3.81 rad/s
        "robots.wheel_saturation": "clip",
    }


_ARENA_SCENE = """\
# A Robotarium script's scene (tubeswarm.robotarium): the Robotarium's arena is itself the virtual tube, a
# straight tube along x whose walls are y = -1 and y = 1 and whose ends are the arena's edges x = -1.6 and
# 1.6; GRITSbots at the script's initial poses, driven by its commands (v_max 1 and no safety filter, so
# that they are executed as given).
name: robotarium
description: a Robotarium script on tubeswarm
tube:
  curve:
    - line: {from: [-1.6, 0], to: [1.6, 0]}
  radius: 1.0
arena: {from: [-1.6, -1.0], to: [1.6, 1.0], robotarium_checks: true}
robots:
  safety_radius: %(rs)r
  avoidance_radius: %(ra)r
%(robot_fields)s
  placement: %(placement)s
controller: {type: flow_adaptive, k1: 0.05, k2: 1, k3: 1, h: 0.15, v_max: 1}
safety: {filter: none}
simulation: {dt: %(dt)r, duration: %(duration)r, seed: %(seed)d}
output: {every: 30}
"""


class Robotarium:
    """Robotarium(number_of_robots=-1, show_figure=True, sim_in_real_time=True, initial_conditions=np.array([]),
    use_distance_sensors=False, obstacles=None, skip_initialization=False, tube=None, out=None, seed=None,
    duration=3600, **display_options): the Robotarium simulator's object on tubeswarm's Box2D physics.

    number_of_robots: 0 to 50 (an int, as the Robotarium asks). initial_conditions: 3 x N poses (x, y, theta) of
    the body centres; empty draws random ones (generate_initial_conditions, from `seed`). The robots START at
    their initial poses: there is no initialization phase driving them there, whatever skip_initialization.
    show_figure: draws the arena, the tube (with tube=) and the robots with matplotlib, every 10 steps; on a
    machine without a display through matplotlib's Agg backend (never blocking; saved as figure.png in `out`).
    sim_in_real_time: sleep so that a step takes 0.033 s of wall time. Display-only keywords of the Robotarium
    are accepted and ignored (with a warning naming them).

    tube: a scene file whose tube and walls replace the arena's tube (its robots are replaced by these, with
    its r_s, r_a and gains kept; its v_max kept for tube_velocities). out: a folder for the run's files,
    written by debug() / call_at_scripts_end(). seed: the random initial poses' and the scene's seed (1 if
    None). duration: the longest run [s]; step() past it raises RuntimeError. video, trajectories: debug()
    also writes video.mp4 (the arena, the tube, the robots over the density heat map, as `tubeswarm render`
    draws) and trajectories.h5 into `out`, by running the script's commands again, step for step, through
    tubeswarm.render (or tubeswarm.run): the same run bit for bit, which debug() checks.

    The loop of a script: x = r.get_poses() (3 x N), r.set_velocities(ids, dxu) (2 x N, v [m/s] and omega
    [rad/s]), r.step(); get_poses() must come once before each step(), as on the Robotarium."""

    def __init__(self, number_of_robots=-1, show_figure=True, sim_in_real_time=True, initial_conditions=np.array([]),
                 use_distance_sensors=False, obstacles=None, skip_initialization=False, tube=None, out=None,
                 seed=None, duration=DURATION, video=False, trajectories=False, **display_options):
        # The Robotarium's own checks of its arguments (their messages' meaning).
        if not isinstance(number_of_robots, int) or isinstance(number_of_robots, bool):
            raise AssertionError("The number of robots used argument (number_of_robots) provided to create the "
                                 "Robotarium object must be an integer type. Received type %r."
                                 % type(number_of_robots).__name__)
        if not isinstance(initial_conditions, np.ndarray):
            raise AssertionError("The initial conditions array argument (initial_conditions) provided to create the "
                                 "Robotarium object must be a numpy ndarray. Received type %r."
                                 % type(initial_conditions).__name__)
        for name, value in (("show_figure", show_figure), ("sim_in_real_time", sim_in_real_time),
                            ("use_distance_sensors", use_distance_sensors),
                            ("skip_initialization", skip_initialization)):
            if not isinstance(value, bool):
                raise AssertionError("The %s argument provided to create the Robotarium object must be boolean "
                                     "type. Received type %r." % (name, type(value).__name__))
        if obstacles is not None and not isinstance(obstacles, np.ndarray):
            raise AssertionError("The obstacles array argument (obstacles) provided to create the Robotarium object "
                                 "must be a numpy ndarray. Received type %r." % type(obstacles).__name__)
        if not 0 <= number_of_robots <= MAX_ROBOTS:
            raise AssertionError("Requested %r robots to be used when creating the Robotarium object. The deployed "
                                 "number of robots must be between 0 and %d." % (number_of_robots, MAX_ROBOTS))
        if initial_conditions.size > 0 and initial_conditions.shape != (3, number_of_robots):
            raise AssertionError("Initial conditions provided when creating the Robotarium object must be of size "
                                 "3xN, where N is the number of robots used. Expected a 3 x %r array but received "
                                 "a %s array." % (number_of_robots, " x ".join(map(str, initial_conditions.shape))))
        if number_of_robots == 0:
            raise ValueError("tubeswarm.robotarium needs at least one robot (number_of_robots=0)")
        if display_options:
            warnings.warn("tubeswarm.robotarium ignores the display options " + ", ".join(sorted(display_options)),
                          stacklevel=2)

        env_figure, env_real_time = _env_bool(_ENV_FIGURE), _env_bool(_ENV_REAL_TIME)
        self.number_of_robots = number_of_robots
        self.show_figure = show_figure if env_figure is None else env_figure
        self.sim_in_real_time = sim_in_real_time if env_real_time is None else env_real_time
        self.use_distance_sensors = use_distance_sensors
        self.skip_initialization = skip_initialization
        self.obstacles = obstacles
        if obstacles is not None and obstacles.size > 0:
            warnings.warn("tubeswarm.robotarium draws the obstacles but does not simulate them: robots pass through "
                          "them (a tube= scene's walls are Box2D walls)", stacklevel=2)
        self.tube = None if tube is None else os.fspath(tube)
        if out is None:
            out = os.environ.get(_ENV_OUT) or None
        self.out = None if out is None else os.fspath(out)
        self.seed = 1 if seed is None else int(seed)
        env_video = _env_bool(_ENV_VIDEO)
        self.video = bool(video) if env_video is None else env_video
        self.trajectories = bool(trajectories)
        if (self.video or self.trajectories) and self.out is None:
            raise ValueError("video=True and trajectories=True write into out=DIR: give the folder")

        # The Robotarium's constants, which scripts read.
        self.time_step = TIME_STEP
        self.robot_diameter = ROBOT_DIAMETER
        self.robot_radius = ROBOT_DIAMETER / 2
        self.wheel_radius = WHEEL_RADIUS
        self.base_length = BASE_LENGTH
        self.max_linear_velocity = MAX_LINEAR_VELOCITY
        self.max_angular_velocity = MAX_ANGULAR_VELOCITY
        self.max_wheel_velocity = MAX_WHEEL_VELOCITY
        self.boundaries = list(BOUNDARIES)
        self.collision_offset = COLLISION_OFFSET
        self.collision_diameter = COLLISION_DIAMETER

        n = number_of_robots
        if initial_conditions.size == 0:
            initial_conditions = generate_initial_conditions(n, seed=self.seed)
        poses = np.array(initial_conditions, dtype=float)
        if not np.all(np.isfinite(poses)):
            raise ValueError("initial_conditions: every pose must be finite")
        b = self.boundaries
        for i in range(n):
            x, y = poses[0, i], poses[1, i]
            if not (b[0] + BODY_RADIUS <= x <= b[0] + b[2] - BODY_RADIUS
                    and b[1] + BODY_RADIUS <= y <= b[1] + b[3] - BODY_RADIUS):
                raise ValueError(f"initial_conditions: robot {i} at ({x:g}, {y:g}) is not inside the arena "
                                 f"x in [{b[0]}, {b[0] + b[2]}], y in [{b[1]}, {b[1] + b[3]}] with its whole body "
                                 f"(radius {BODY_RADIUS} m)")
        self.initial_conditions = poses.copy()

        self._scene, self._controller_scene, self.lookahead = self._scenes(poses, float(duration))
        self._u = np.zeros((n, 2))  # the point velocities of this step, by robot index
        self._history = []  # every step's, for the replay that draws the video
        commands = self._u

        def execute(state):  # the engine's control stage: each robot's point velocity of this step
            return commands[np.asarray(state.id, dtype=np.intp)]

        execute.needs_density = False
        self._sim = Simulation(self._scene, controller=execute, density=False)
        self._flow = None

        self.velocities = np.zeros((2, n))
        self.poses = self._read_poses()
        self.leds = np.zeros((3, n))
        self._called_step_already = True  # step() needs get_poses() first
        self._checked_poses_already = False
        self._iterations = 0
        self._collision_steps = 0
        self._collision_pairs = 0
        self._boundary_steps = 0
        self._boundary_robot_steps = 0
        self._actuator_steps = 0
        self._closest_check = math.inf
        self._closest_centres = math.inf
        self._closest_centres_after_start = math.inf
        self._previous_time = time.time()
        self._track_closest()

        self.figure = None
        self.axes = None
        self._drawn = None
        if self.show_figure:
            self._open_figure()

    # -- the scene ------------------------------------------------------------------------------------------
    def _scenes(self, poses, duration):
        """The simulated scene (the commands executed as given: v_max 1, no safety filter) and the one whose
        flow-adaptive controller tube_velocities runs (the tube's own gains and v_max: 0.1 on the arena)."""
        try:
            if self.tube is None:
                lookahead = ARENA_LOOKAHEAD
                fields = "\n".join(f"  {k.split('.', 1)[1]}: {v}" for k, v in _unicycle_fields(lookahead).items())
                text = _ARENA_SCENE % {"rs": SAFETY_RADIUS, "ra": AVOIDANCE_RADIUS, "robot_fields": fields,
                                       "placement": _placement_yaml(poses), "dt": TIME_STEP, "duration": duration,
                                       "seed": self.seed}
                # In a private folder of this process's (mode 0700, removed with the object): nobody else can
                # put a link or another scene there between writing and loading. debug() copies the text into
                # `out` beside the run's files, and the replay loads it again from here.
                self._scene_folder = tempfile.mkdtemp(prefix="tubeswarm_robotarium_")
                weakref.finalize(self, shutil.rmtree, self._scene_folder, True)
                path = os.path.join(self._scene_folder, "robotarium_scene.yaml")
                with open(path, "x", encoding="utf-8") as f:
                    f.write(text)
                self._scene_text = text
                scene = load_scene(path)
                controller_scene = load_scene(path, set={"controller.v_max": 0.1})
                return scene, controller_scene, lookahead
            lookahead = TUBE_LOOKAHEAD
            common = {
                "robots.placement": _placement_yaml(poses),
                "robots.limit": self.number_of_robots,
                "simulation.dt": TIME_STEP,
                "simulation.duration": duration,
                "simulation.until": "duration",
                "simulation.seed": self.seed,
                "arena.from": [BOUNDARIES[0], BOUNDARIES[1]],
                "arena.to": [BOUNDARIES[0] + BOUNDARIES[2], BOUNDARIES[1] + BOUNDARIES[3]],
                "arena.robotarium_checks": True,
            }
            common.update(_unicycle_fields(lookahead))
            executed = dict(common)
            executed["controller.v_max"] = 1.0  # above any |u| of a thresholded command: the hold never acts
            executed["safety.filter"] = "none"  # the script brings its own barrier certificates
            return load_scene(self.tube, set=executed), load_scene(self.tube, set=common), lookahead
        except Exception as e:
            if not hasattr(e, "message"):  # a SceneError has file, line, column, field and message
                raise
            where = "the tube scene " + self.tube if self.tube else "the arena"
            raise ValueError(f"tubeswarm.robotarium: the robots cannot start at these initial poses in {where}: "
                             f"{e.message}") from e

    # -- the Robotarium's API -------------------------------------------------------------------------------
    def _read_poses(self):
        c = self._sim.centres
        th = self._sim.headings
        poses = np.empty((3, self.number_of_robots))
        poses[0] = c[:, 0]
        poses[1] = c[:, 1]
        poses[2] = np.arctan2(np.sin(th), np.cos(th))
        return poses

    def get_poses(self):
        """The robots' poses, a 3 x N array (x [m], y [m], theta [rad]) of the body centres. Call it once
        before each step()."""
        if self._checked_poses_already:
            raise AssertionError("Can only call get_poses() once per call of step().")
        self._called_step_already = False
        self._checked_poses_already = True
        return self.poses.copy()

    def set_velocities(self, ids, velocities):
        """Commands robots `ids` (indices, or all with ids covering them) with `velocities`, 2 x len(ids):
        v [m/s] and omega [rad/s]. They are kept until the next call; step() counts a step whose command
        asks a wheel for more than max_wheel_velocity and clips each wheel to it, as the Robotarium does."""
        velocities = np.asarray(velocities, dtype=float)
        ids = np.arange(self.number_of_robots) if ids is None else np.asarray(ids, dtype=np.intp).reshape(-1)
        if velocities.ndim != 2 or velocities.shape[0] != 2 or velocities.shape[1] != ids.size:
            raise AssertionError("The velocities given to set_velocities must be a 2 x N array (v; omega), one "
                                 "column per robot in ids (%d); received a %s array."
                                 % (ids.size, " x ".join(map(str, velocities.shape))))
        if np.any((ids < 0) | (ids >= self.number_of_robots)):
            raise AssertionError("set_velocities: ids must be robot indices 0 to %d" % (self.number_of_robots - 1))
        if not np.all(np.isfinite(velocities)):
            raise ValueError("set_velocities: the velocities must be finite")
        commands = self.velocities.copy()
        commands[:, ids] = velocities
        self.velocities = commands

    def set_leds(self, ids, leds):
        """Kept (the robots here have no LEDs)."""
        self.leds[:, np.asarray(ids, dtype=np.intp)] = np.asarray(leds, dtype=float).reshape(3, -1)

    def get_distances(self):
        """7 x N distance readings: -1 (no reading), as the robots give with their sensors off; tubeswarm does
        not simulate the sensors."""
        return -np.ones((7, self.number_of_robots))

    def step(self):
        """Advances 0.033 s: checks the poses (collisions, boundary) and the commands (actuator limits) as the
        Robotarium does, thresholds the commands to the wheels and lets Box2D move the robots with them."""
        if self._called_step_already:
            raise AssertionError("Make sure to call get_poses before calling step() again.")
        if self._sim.steps >= self._scene.total_steps:
            raise RuntimeError(f"tubeswarm.robotarium: the run has reached its duration of {self._scene.duration:g} s "
                               f"({self._scene.total_steps} steps); pass Robotarium(duration=...) for a longer one")
        self._called_step_already = True
        self._checked_poses_already = False

        self._validate()
        self.velocities = self._threshold(self.velocities)
        v, w = self.velocities
        th = self._sim.headings
        c, s = np.cos(th), np.sin(th)
        d = self.lookahead
        # The controlled point's velocity that the engine's unicycle model turns back into exactly (v, omega).
        self._u[:, 0] = v * c - w * d * s
        self._u[:, 1] = v * s + w * d * c
        if self.video or self.trajectories:
            self._history.append(self._u.copy())
        if self._sim.step(1) != 1:
            raise RuntimeError("tubeswarm.robotarium: the simulation took no step (its duration reached)")
        self._iterations += 1
        self.poses = self._read_poses()
        self._track_closest(after_start=True)

        if self.figure is not None and (self._iterations % _DRAW_EVERY == 0):
            self._draw()
        if self.sim_in_real_time:
            now = time.time()
            wait = self._previous_time + self.time_step - now
            if wait > 0:
                time.sleep(wait)
            self._previous_time = max(now, self._previous_time + self.time_step)

    # -- the checks -----------------------------------------------------------------------------------------
    def _uni_to_diff(self, dxu):
        r, L = self.wheel_radius, self.base_length
        return np.vstack(((2 * dxu[0] - L * dxu[1]) / (2 * r), (2 * dxu[0] + L * dxu[1]) / (2 * r)))

    def _diff_to_uni(self, dxdd):
        r, L = self.wheel_radius, self.base_length
        return np.vstack((r / 2 * (dxdd[0] + dxdd[1]), r / L * (dxdd[1] - dxdd[0])))

    def _threshold(self, dxu):
        wheels = self._uni_to_diff(dxu)
        over = np.abs(wheels) > self.max_wheel_velocity
        wheels[over] = self.max_wheel_velocity * np.sign(wheels[over])
        return self._diff_to_uni(wheels)

    def _check_points(self, poses):
        return poses[:2] + self.collision_offset * np.vstack((np.cos(poses[2]), np.sin(poses[2])))

    @staticmethod
    def _pair_distances(points):
        n = points.shape[1]
        if n < 2:
            return np.empty(0)
        i, j = np.triu_indices(n, 1)
        return np.hypot(points[0, i] - points[0, j], points[1, i] - points[1, j])

    def _validate(self):
        """The Robotarium's checks of a step, on the poses before it moves and the commands as given."""
        p, b = self.poses, self.boundaries
        outside = (p[0] < b[0]) | (p[0] > b[0] + b[2]) | (p[1] < b[1]) | (p[1] > b[1] + b[3])
        if np.any(outside):
            self._boundary_steps += 1
            self._boundary_robot_steps += int(np.count_nonzero(outside))
        distances = self._pair_distances(self._check_points(p))
        close = int(np.count_nonzero(distances <= self.collision_diameter))
        if close:
            self._collision_steps += 1
            self._collision_pairs += close
        if np.any(np.abs(self._uni_to_diff(self.velocities)) > self.max_wheel_velocity):
            self._actuator_steps += 1

    def _track_closest(self, after_start=False):
        check = self._pair_distances(self._check_points(self.poses))
        centres = self._pair_distances(self.poses[:2])
        if check.size:
            self._closest_check = min(self._closest_check, float(check.min()))
            self._closest_centres = min(self._closest_centres, float(centres.min()))
            if after_start:
                self._closest_centres_after_start = min(self._closest_centres_after_start, float(centres.min()))

    # -- the report -----------------------------------------------------------------------------------------
    def report(self):
        """The run so far as a dict: the Robotarium's checks ('robotarium') and Box2D's ('box2d')."""
        n = self._iterations
        engine = getattr(self._sim, "robotarium", None)
        if engine is None and hasattr(self._sim, "_sim"):
            engine = self._sim._sim.robotarium
        wheels_limited = getattr(self._sim, "wheels_limited", None)
        if wheels_limited is None and hasattr(self._sim, "_sim"):
            wheels_limited = self._sim._sim.wheels_limited

        def finite(x):
            return None if not math.isfinite(x) else x

        hard = self._collision_steps + self._boundary_steps
        return {
            "iterations": n,
            "time": self._sim.t,
            "deployment_seconds": math.ceil(n * self.time_step),
            "hard_errors": hard > 0,
            "robotarium": {
                "collisions": self._collision_steps,  # time steps where robots were too close
                "collision_pairs": self._collision_pairs,  # pairs too close, summed over those steps
                "boundary": self._boundary_steps,  # time steps where robots were outside the boundaries
                "boundary_robot_steps": self._boundary_robot_steps,
                "actuator": self._actuator_steps,  # time steps with a command over the actuator limits
                "actuator_share": (self._actuator_steps / n) if n else 0.0,
                "closest_check_points": finite(self._closest_check),
                "collision_diameter": self.collision_diameter,
            },
            "box2d": {
                "robot_robot_contacts": int(self._sim.contacts_robot_robot),
                "robot_wall_contacts": int(self._sim.contacts_robot_wall),
                "closest_centres": finite(self._closest_centres),
                "closest_centres_after_start": finite(self._closest_centres_after_start),
                "robot_diameter": self.robot_diameter,
                "wheels_limited": None if wheels_limited is None else int(wheels_limited),
                "engine_checks": None if engine is None else dict(engine),
                "in_tube": int(np.count_nonzero(self._sim.in_tube)),
                "exited": int(self._sim.exited_count),
            },
            "out": self.out,
        }

    def debug(self):
        """Prints the Robotarium's report of the run (hard errors: collisions, robots outside the boundaries;
        warnings: actuator limits) and Box2D's (contacts begun, closest approach); writes the run's files to
        `out` if given. Returns report()."""
        rep = self.report()
        n = rep["iterations"]
        ro, bx = rep["robotarium"], rep["box2d"]
        lines = ["##### DEBUG OUTPUT #####",
                 "Your simulation will take approximately %d real seconds when deployed on the Robotarium.\n"
                 % rep["deployment_seconds"]]
        actuator = ro["actuator"]
        warning = ("WARNING: %d out of %d (~ %.0f%%) time steps had velocity command(s) exceed actuator limits.\n"
                   "         A large share of exceeded actuator commands will cause noticeable differences\n"
                   "         between this simulation and what is performed on the physical Robotarium."
                   % (actuator, n, 100.0 * ro["actuator_share"]))
        if not rep["hard_errors"] and actuator == 0:
            lines.append("No errors or warnings in your simulation! Your script will run on the Robotarium!")
        elif not rep["hard_errors"]:
            lines.append("No hard errors detected, your script will run on the Robotarium!\n")
            lines.append(warning)
        else:
            lines.append("Errors detected, your script will NOT run on the Robotarium!\n")
            lines.append("Error:")
            lines.append("\t Simulation had %d time steps where robots were too close (potential collision)."
                         % ro["collisions"])
            lines.append("\t Simulation had %d time steps where robots were outside boundaries." % ro["boundary"])
            if actuator:
                lines.append("")
                lines.append(warning)
            lines.append("\nPlease fix the noted errors in your simulation before submitting.")
        lines.append("")
        lines.append("##### TUBESWARM (Box2D) #####")
        lines.append("Box2D contacts begun: %d robot-robot, %d robot-wall (the arena's edges and the tube's walls)."
                     % (bx["robot_robot_contacts"], bx["robot_wall_contacts"]))
        if bx["closest_centres"] is not None:
            lines.append("Closest approach: body centres %.4f m apart (bodies touch at %.3f m); the Robotarium's "
                         "check points %.4f m apart (flagged at %.3f m)."
                         % (bx["closest_centres"], self.robot_diameter, ro["closest_check_points"],
                            self.collision_diameter))
        if bx["exited"]:
            lines.append("%d robot(s) left the tube through its exit and no longer move." % bx["exited"])
        if self.out is not None:
            self._write(rep)
            lines.append("Run files written to " + self.out)
        print("\n".join(lines), flush=True)
        return rep

    def call_at_scripts_end(self):
        """The older releases' name of debug()."""
        return self.debug()

    def _write(self, rep):
        # The run's files first: tubeswarm's output folder checks `out` (no link, not someone else's folder)
        # and locks it while it writes; then this backend's own files, each written safely.
        if self.video or self.trajectories:
            self._replay()
        else:
            self._sim.save(self.out)
        _write_new(self.out, "robotarium.json", (json.dumps(rep, indent=2) + "\n").encode())
        if getattr(self, "_scene_text", None) is not None:
            _write_new(self.out, "robotarium_scene.yaml", self._scene_text.encode())
        if self.figure is not None:
            self._draw()
            picture = io.BytesIO()
            self.figure.savefig(picture, format="png", dpi=100)
            _write_new(self.out, "figure.png", picture.getvalue())

    def _replay(self):
        """The script's run again from its recorded commands, through tubeswarm.render (video) or
        tubeswarm.run, into `out`: the same scene, the same commands at each step, hence the same run."""
        from .runs import render, run
        history = self._history

        def replay(state):
            return history[state.step][np.asarray(state.id, dtype=np.intp)]

        replay.needs_density = False
        extra = [f"simulation.duration={len(history) * TIME_STEP!r}"]
        if self.trajectories:
            extra.append("output.trajectories=true")
        scene = load_scene(self._scene.source, set=list(self._scene.overrides) + extra)
        result = (render if self.video else run)(scene, self.out, controller=replay)
        if result.summary["steps"] != self._sim.steps or \
                result.summary["min_robot_distance"] != self._sim.min_robot_distance:
            raise RuntimeError("tubeswarm.robotarium: the replay that drew the video differs from the script's run")

    # -- the figure -----------------------------------------------------------------------------------------
    def _open_figure(self):
        import matplotlib
        headless = sys.platform.startswith("linux") and not os.environ.get("DISPLAY") \
            and not os.environ.get("WAYLAND_DISPLAY")
        if headless and matplotlib.get_backend().lower() != "agg":
            matplotlib.use("Agg", force=True)
        import matplotlib.pyplot as plt
        from matplotlib import patches

        self._interactive = matplotlib.get_backend().lower() not in ("agg", "pdf", "ps", "svg", "cairo", "template")
        fig, ax = plt.subplots(figsize=(8, 5.6))
        fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=0.94)
        ax.set_aspect("equal")
        ax.set_axis_off()
        b = self.boundaries
        ax.add_patch(patches.Rectangle(b[:2], b[2], b[3], fill=False, linewidth=1.5, edgecolor="k"))
        ax.set_xlim(b[0] - 0.1, b[0] + b[2] + 0.1)
        ax.set_ylim(b[1] - 0.1, b[1] + b[3] + 0.1)
        if self.tube is not None:
            for wall in self._scene.walls():  # p_u and p_d as Box2D has them
                ax.plot(wall[:, 0], wall[:, 1], color="0.35", linewidth=1.2)
        if self.obstacles is not None:
            obstacles = np.asarray(self.obstacles, dtype=float).reshape(-1, 2, 2)
            for o in obstacles:
                if np.all(np.isfinite(o)):
                    ax.plot(o[0], o[1], color="0.5", linewidth=4)
        self._bodies = []
        for i in range(self.number_of_robots):
            disc = patches.Circle(self.poses[:2, i], BODY_RADIUS, facecolor="#FFD700", edgecolor="k", zorder=2)
            ax.add_patch(disc)
            self._bodies.append(disc)
        self._headings, = ax.plot([], [], color="k", linewidth=1.2, zorder=3)
        self._title = ax.set_title("")
        self.figure, self.axes = fig, ax
        self._draw()
        if self._interactive:
            plt.ion()
            plt.show(block=False)

    def _draw(self):
        p = self.poses
        for i, disc in enumerate(self._bodies):
            disc.center = (p[0, i], p[1, i])
        tips = p[:2] + BODY_RADIUS * np.vstack((np.cos(p[2]), np.sin(p[2])))
        xs = np.full(3 * p.shape[1], np.nan)
        ys = np.full(3 * p.shape[1], np.nan)
        xs[0::3], ys[0::3] = p[0], p[1]
        xs[1::3], ys[1::3] = tips[0], tips[1]
        self._headings.set_data(xs, ys)
        self._title.set_text("t = %.2f s" % self._sim.t)
        if self._interactive:
            self.figure.canvas.draw_idle()
            self.figure.canvas.flush_events()

    def close(self):
        """Frees the simulation (and closes the figure)."""
        if self.figure is not None:
            import matplotlib.pyplot as plt
            plt.close(self.figure)
            self.figure = None
        self._sim.close()


def _write_new(folder, name, data):
    """Writes folder/name with tubeswarm's own writer (base/file_system): a temporary created anew and renamed
    over the name; a link at the name is refused (RuntimeError), never written through."""
    _tubeswarm._write_atomically(os.path.join(folder, name), data)


def tube_velocities(r):
    """The velocities (2 x N, [m/s]) that the paper's flow-adaptive controller, with the tube scene's gains and
    v_max, asks of the robots' controlled points now (points `r.lookahead` ahead of the centres); zero for the
    robots not in the tube. Map them to (v, omega) with a near-identity mapping of that distance."""
    import tubeswarm
    sim = r._sim
    if not hasattr(sim, "controller_input") or not hasattr(tubeswarm, "builtin_controller"):
        raise RuntimeError("tube_velocities needs Simulation.controller_input() and tubeswarm.builtin_controller, "
                           "which this build of tubeswarm lacks")
    if r._flow is None:
        r._flow = tubeswarm.builtin_controller(r._controller_scene, "flow_adaptive")
    state = sim.controller_input()
    out = np.zeros((2, r.number_of_robots))
    if state.count:
        commands = np.asarray(r._flow(state), dtype=float)
        out[:, np.asarray(state.id, dtype=np.intp)] = commands.T
    return out
