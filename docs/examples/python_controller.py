"""A controller in Python: the paper's baseline w_i = sat(u123, v_max), slowed where the tube narrows.

    tools/python.sh docs/examples/python_controller.py [OUT_DIR]
"""
import sys

import numpy as np

import tubeswarm

scene = tubeswarm.load_scene("scenes/paper_narrow.yaml", set={"simulation.duration": 40})


def cautious(state):
    """u123 at full speed where the tube is 4 m wide or more, at half speed at its necks."""
    r_u, r_d = scene.widths(state.l)
    u = state.u_safe * np.clip((r_u + r_d) / 4.0, 0.5, 1.0)[:, None]
    speed = np.linalg.norm(u, axis=1, keepdims=True)
    v_max = state.config["v_max"]
    return np.where(speed > v_max, u * (v_max / np.maximum(speed, 1e-12)), u)


cautious.needs_density = False  # it reads no rho_hat: the KDE is skipped

result = tubeswarm.run(scene, sys.argv[1] if len(sys.argv) > 1 else "out/cautious", controller=cautious)
print(f"{result.summary['exited']} of {result.summary['robots']} exited in {scene.duration:g} s; "
      f"contacts robot-robot {result.summary['contacts']['robot_robot']}, "
      f"robot-wall {result.summary['contacts']['robot_wall']}")
