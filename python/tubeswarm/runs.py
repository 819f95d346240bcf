"""Runs into a folder and reading them back: the files of docs/outputs.md as Python values."""
import csv
import io
import json
import math
import os

import numpy as np

from . import _tubeswarm
from .scene import load_scene

_TABLES = ("metrics", "contacts", "violations", "stalls")


def _pandas(frame):
    """pandas if a DataFrame is wanted: frame=True asks for one, None takes it when pandas is importable."""
    if frame is False:
        return None
    try:
        import pandas
        return pandas
    except ImportError:
        if frame:
            raise
        return None


def _column(values):
    """One CSV column as a numpy array: integers, else numbers (empty or nan: NaN), else text."""
    def number(v):
        return math.nan if v in ("", "nan") else float(v)
    try:
        if all(v.lstrip("-").isdigit() for v in values):
            return np.array([int(v) for v in values], dtype=np.int64)
        return np.array([number(v) for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def _table_from_text(text, frame=None):
    pandas = _pandas(frame)
    if pandas is not None:
        # round_trip: every number reads back to the double the file was written from (the default parser
        # can be off by an ulp)
        return pandas.read_csv(io.StringIO(text), float_precision="round_trip")
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    columns = [_column([r[k] for r in body]) for k in range(len(header))]
    table = np.empty(len(body), dtype=[(name, c.dtype) for name, c in zip(header, columns)])
    for name, c in zip(header, columns):
        table[name] = c
    return table


def read_table(path, frame=None):
    """A CSV file of tubeswarm's as a numpy structured array (a field per column: integers, numbers or
    text), or a pandas DataFrame when pandas is importable (frame=None) or asked for (frame=True)."""
    with open(path, encoding="utf-8") as f:
        return _table_from_text(f.read(), frame)


def _read_group(group, h5py):
    """An HDF5 group as a dict: its datasets as numpy arrays (the tables as structured arrays), its groups
    (the tube) as dicts, its attributes under "attrs"."""
    out = {k: _read_group(v, h5py) if isinstance(v, h5py.Group) else v[()] for k, v in group.items()}
    out["attrs"] = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in group.attrs.items()}
    return out


class RunResult:
    """A run folder read back: summary (dict, summary.json), metrics, contacts, violations and stalls
    (tables: read_table), trajectories (a dict of numpy arrays and `attrs`, the tube a dict of its own,
    from trajectories.h5 when the run wrote it and h5py is importable; else None)."""

    def __init__(self, dir, frame=None):
        self.dir = os.fspath(dir)
        with open(os.path.join(self.dir, "summary.json"), encoding="utf-8") as f:
            self.summary = json.load(f)
        for name in _TABLES:
            setattr(self, name, read_table(os.path.join(self.dir, name + ".csv"), frame))
        self.trajectories = None
        path = os.path.join(self.dir, "trajectories.h5")
        if os.path.exists(path):
            try:
                import h5py
            except ImportError:
                return
            with h5py.File(path, "r") as f:
                self.trajectories = _read_group(f, h5py)

    @property
    def completed(self):
        return bool(self.summary.get("completed"))

    def __repr__(self):
        return f"<tubeswarm.RunResult {self.dir}: completed={self.completed}>"


def read_run(dir, frame=None):
    """Reads the folder `tubeswarm run` (or tubeswarm.run) wrote: RunResult."""
    return RunResult(dir, frame)


def run(scene, out, controller=None, density=None, set=None):
    """Runs `scene` (a Scene or a path; `set` as for load_scene) to its end and writes into `out` exactly
    what `tubeswarm run SCENE --out OUT` writes (summary.json's wall_seconds aside), trajectories.h5 too
    when the scene asks. `controller` and `density` as for Simulation. Returns read_run(out).

    Ctrl-C stops it with the outputs written and marked incomplete, then raises KeyboardInterrupt; a fault
    writes them marked incomplete and raises RunFault (ControllerError for a Python controller's)."""
    if isinstance(scene, (str, os.PathLike)):
        scene = load_scene(scene, set=set)
    elif set:
        raise ValueError("set= applies to a scene given as a path; load_scene(path, set=...) for a Scene")
    _tubeswarm._run(scene, os.fspath(out), controller, density)
    return read_run(out)


def render(scene, out, controller=None, density=None, set=None, frames=False):
    """Runs `scene` as `tubeswarm render SCENE --out OUT` does: video.mp4 (H.264, with ffmpeg on PATH) drawn
    offscreen over the density heat map, frames/*.png with frames=True, the run's files (summary.json's
    "render" says how it was drawn), trajectories.h5 when the scene asks; the render: block's fields through
    `set` (render.layer, render.width, ...). Plots are not drawn: tools/plots.py --out OUT/plots OUT draws
    them. `controller` and `density` as for Simulation. Returns read_run(out)."""
    if isinstance(scene, (str, os.PathLike)):
        scene = load_scene(scene, set=set)
    elif set:
        raise ValueError("set= applies to a scene given as a path; load_scene(path, set=...) for a Scene")
    _tubeswarm._render(scene, os.fspath(out), controller, density, bool(frames))
    return read_run(out)
