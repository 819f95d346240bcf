"""tubeswarm.sweep (python/tubeswarm/sweeps.py): `tubeswarm sweep` run from Python, its tables read back."""
import subprocess

import numpy as np
import pytest

import tubeswarm
from conftest import ROOT


def spec(tmp_path, text):
    path = tmp_path / "spec.yaml"
    path.write_text(text)
    return path


def test_a_sweep_returns_its_tables_as_arrays(tmp_path):
    path = spec(tmp_path, f"scene: {ROOT}/scenes/paper_narrow.yaml\n"
                          "set: {simulation.duration: 2}\n"
                          "grid:\n  controller.k1: [0.5, 1.0]\nrepetitions: 3\nseed: 4\n")
    result = tubeswarm.sweep(path, tmp_path / "out", jobs=2, frame=False)
    assert len(result.runs) == 6 and len(result.points) == 2
    assert sorted(set(result.runs["controller.k1"])) == [0.5, 1.0]
    assert result.manifest["runs"] and len(result.manifest["runs"]) == 6
    one = result.run(result.runs["run"][0])
    assert result.runs["run"][0] == "p000-r00" and one.completed and one.summary["duration"] == 2
    assert one.summary["min_robot_distance"] == result.runs["min_robot_distance"][0]
    # The points table is the mean of its runs' own figures.
    for k1 in (0.5, 1.0):
        runs = result.runs[result.runs["controller.k1"] == k1]
        point = result.points[result.points["controller.k1"] == k1]
        assert point["min_robot_distance_mean"][0] == pytest.approx(np.mean(runs["min_robot_distance"]), rel=1e-12)
        assert point["runs"][0] == 3


def test_a_bad_spec_raises_with_the_commands_status(tmp_path):
    path = spec(tmp_path, "scene: no_such_scene.yaml\n")
    with pytest.raises(subprocess.CalledProcessError) as raised:
        tubeswarm.sweep(path, tmp_path / "out")
    assert raised.value.returncode == 2
