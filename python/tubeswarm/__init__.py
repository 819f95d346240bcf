"""tubeswarm from Python (docs/python.md): scenes, runs, simulations stepped from a script, controllers in
Python, sweeps, a learning interface and a Robotarium-compatible backend, over the same C++ simulation and
Box2D physics as the `tubeswarm` command.

    import tubeswarm
    scene = tubeswarm.load_scene("scenes/paper_narrow.yaml", set={"simulation.duration": 10})
    sim = tubeswarm.Simulation(scene)
    sim.step(100)
    print(sim.t, sim.positions[:3], sim.contacts)
"""
from ._tubeswarm import __version__, ControllerError, ControllerState, RunFault, Scene, SceneError
from .scene import builtin_controller, load_scene
from .simulation import Simulation
from .runs import RunResult, read_run, read_table, render, run
from .sweeps import SweepResult, sweep

__all__ = [
    "__version__", "ControllerError", "ControllerState", "RunFault", "RunResult", "Scene", "SceneError",
    "Simulation", "SweepResult", "builtin_controller", "load_scene", "read_run", "read_table", "render", "run", "sweep",
]
