"""A simulation stepped from Python: the run loop of `tubeswarm run`, n steps at a time, its state as numpy
arrays."""
import os

import numpy as np

from . import _tubeswarm
from .runs import _table_from_text
from .scene import load_scene

# The state's per-robot fields, each a read-only numpy view of the simulation's own memory (no copy), by
# robot index; robots that left keep their last values. Pairs are N x 2.
VIEWS = {
    "positions": "[m] the controlled points p_i (what the controller steers)",
    "velocities": "[m/s] the command of p_i after the safety filter: v_i (or w_i)",
    "centres": "[m] the body centres (positions but for unicycles)",
    "body_velocities": "[m/s] what each body was last driven at",
    "headings": "[rad] body headings (0 but for unicycles)",
    "turn_rates": "[rad/s]",
    "l": "[m] the curvilinear coordinate along C(l)",
    "lambda_": "[m] the signed offset from C(l) (lambda; the name is Python's keyword)",
    "rho_hat": "[1/m^2] the KDE density at p_i (with a controller that reads density)",
    "rho_d": "[1/m^2] the desired density at p_i (0 outside R_O)",
    "grad_rho_hat": "[1/m^3]",
    "grad_rho_d": "[1/m^3]",
    "u1": "[m/s] line following", "u2": "[m/s] avoidance", "u3": "[m/s] tube keeping",
    "u123": "[m/s] u1 + u2 + u3", "u4": "[m/s] distribution regulation (scaled)",
    "wall_distances": "[m] the Euclidean distance to the nearest wall, exact up to max(min d_t, r_s + margin)",
    "exit_times": "[s] when l last reached L; NaN before",
    "in_tube": "bool: in the tube", "exited": "bool: left through C(L) for good (not recycled)",
    "breaching": "bool: inside the safety envelope this step",
    "filtered": "bool: the safety filter replaced the command this step",
    "waiting": "bool: out of the world, waiting to enter (robots.inflow, robots.recycle; docs/traffic.md)",
    "laps": "int: exits through C(L) so far",
}


def _view_property(name, doc):
    return property(lambda self: self._sim.view(name), doc=doc)


class Simulation:
    """Simulation(scene, controller=None, density=None): `scene` a Scene or a path. `controller`, if given,
    is a Python callable f(state) -> N x 2 commands (or an object with control(state)); it replaces the
    scene's controller, and the scene's robot model, perturbations, safety filter and Box2D apply to its
    commands as to any controller's. `density` says whether f reads rho_hat and the gradients (default:
    f.needs_density if set, else True).

    step(n) advances n steps with the GIL released (Ctrl-C raises KeyboardInterrupt; the simulation stays
    usable); the views (positions, velocities, l, lambda_, rho_hat, u1..u4, in_tube, ...) are read-only
    numpy arrays of its memory; contacts are the last step's contact events; metrics() the metrics rows so
    far; save(DIR) writes what `tubeswarm run` writes. A fault (a robot's state not finite, a controller
    that raised) raises RunFault or ControllerError naming the step."""

    def __init__(self, scene, controller=None, density=None):
        if isinstance(scene, (str, os.PathLike)):
            scene = load_scene(scene)
        self.scene = scene
        self._sim = _tubeswarm._Simulation(scene, controller, density)

    def step(self, n=1):
        """Advances n steps (fewer at the end of the duration); returns how many it took."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"step(n): n is a whole number of steps, got {n!r}")
        return self._sim.step(int(n))

    def run(self):
        """Steps to the end of the scene's duration."""
        return self._sim.step(max(0, self.scene.total_steps - self._sim.steps))

    t = property(lambda self: self._sim.t, doc="[s] simulated time")
    steps = property(lambda self: self._sim.steps, doc="steps taken")
    stepping = property(lambda self: self._sim.stepping,
                        doc="inside step() (another thread may ask): then nothing else may be read or done")
    done = property(lambda self: self._sim.done, doc="the duration reached (or the tube empty with until: all_exited)")
    active = property(lambda self: self._sim.active, doc="indices of the robots in the tube")
    exited_count = property(lambda self: self._sim.exited_count, doc="how many robots have left through C(L)")
    contacts = property(lambda self: self._sim.step_contacts(),
                        doc="the last step's contact events (contacts.csv's columns), a structured array")
    contacts_robot_robot = property(lambda self: self._sim.contacts_robot_robot, doc="contacts begun so far")
    contacts_robot_wall = property(lambda self: self._sim.contacts_robot_wall)
    min_robot_distance = property(lambda self: self._sim.min_robot_distance, doc="[m] running minimum")
    min_wall_distance = property(lambda self: self._sim.min_wall_distance, doc="[m] running minimum")
    controller = property(lambda self: self._sim.controller, doc="the controller's name")

    def controller_input(self, density=True):
        """The controller's inputs (a ControllerState; rho_hat and the gradients with density=True) for the
        robots where they are now: what the next step's controller will be given. Pass it to
        builtin_controller(...) to ask tubeswarm's own laws what they would command (the Robotarium backend's
        tube_velocities does); the learning interface builds its observations from it."""
        return self._sim.controller_input(density)

    def metrics(self, frame=None):
        """The metrics rows so far (metrics.csv's columns): a structured array, or a pandas DataFrame when
        pandas is importable (frame=None) or asked for (frame=True)."""
        return _table_from_text(self._sim.metrics_csv(), frame)

    def save(self, dir):
        """Writes metrics.csv, contacts.csv, violations.csv, stalls.csv and summary.json into `dir`, as
        `tubeswarm run` would have at this step (summary.json's completed: whether the duration was
        reached)."""
        self._sim.save(os.fspath(dir))

    def close(self):
        """Frees the simulation; views taken before keep its memory alive, and anything asked of it after
        raises RuntimeError."""
        self._sim.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


for _name, _doc in VIEWS.items():
    setattr(Simulation, _name, _view_property(_name, _doc))
