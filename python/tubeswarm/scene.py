"""Loading scenes: the YAML files `tubeswarm run` reads, with the same checks and the same errors."""
import os

from . import _tubeswarm


def _yaml_text(value):
    """A Python value as the YAML text of a --set override: true/false, numbers that read back exactly,
    flow lists; strings as given."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    if hasattr(value, "item"):  # a numpy scalar
        return _yaml_text(value.item())
    return str(value)


def load_scene(path, set=None):
    """Loads the scene file at `path`; `set` replaces fields, as `--set FIELD=VALUE` does:
    load_scene("scene.yaml", set={"simulation.duration": 10, "controller.type": "baseline"}), or takes a list of
    "field=value" texts (a Scene's `overrides`: load_scene(scene.source, set=scene.overrides) loads it again).

    A scene that cannot be loaded raises tubeswarm.SceneError, whose file, line, column (1-based), field and
    message say where and what, as the command line prints them. A scene whose controller.type is python
    names a Python file that is imported when a simulation of it starts: such a scene is code."""
    assignments = []
    if set is not None and not isinstance(set, (dict, list, tuple)):
        raise TypeError(f"set: expected a dict of field: value (or a list of 'field=value' texts), got {set!r}")
    if isinstance(set, (list, tuple)):  # "field=value" texts, such as a Scene's overrides
        for text in set:
            assignments.append((str(text), ""))
        set = None
    for field, value in (set or {}).items():
        text = _yaml_text(value)
        assignments.append((f"{field}={text}", f"set={{{field!r}: {value!r}}}"))
    return _tubeswarm._load_scene(os.fspath(path), assignments)


def builtin_controller(scene, name="flow_adaptive"):
    """One of tubeswarm's own controllers (flow_adaptive, baseline, decentralized) with `scene`'s gains, as a
    callable c(state) -> N x 2 commands of a ControllerState: a Python controller can call it and change
    its answer, and Simulation.controller_input() gives it the state between steps."""
    return _tubeswarm._builtin_controller(scene, name)
