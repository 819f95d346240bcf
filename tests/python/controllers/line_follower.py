"""A controller for scenes/python_controller.yaml: the safe-navigation terms scaled by controller.params.speed,
held to v_max. It reads no density."""
import numpy as np


def follow(state):
    speed = state.config["params"]["speed"]
    u = speed * state.u_safe
    norm = np.linalg.norm(u, axis=1, keepdims=True)
    v_max = state.config["v_max"]
    return np.where(norm > v_max, u * (v_max / np.maximum(norm, 1e-300)), u)


follow.needs_density = False
