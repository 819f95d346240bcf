"""tubeswarm.load_scene and the Scene (python/tubeswarm/scene.py): the command line's checks and words."""
import csv

import numpy as np
import pytest

import tubeswarm
from conftest import ROOT

BAD = ROOT / "tests/bad_scenes"


def expected_errors():
    """tests/bad_scenes/expected.tsv: name, line:col, field, a part of the message (the CLI's table)."""
    with open(BAD / "expected.tsv", encoding="utf-8") as f:
        rows = [r for r in csv.reader(f, delimiter="\t") if r and not r[0].startswith("#")]
    # python_controller_on_command_line is refused by the command line only: Python runs such a scene.
    return [r for r in rows if (BAD / f"{r[0]}.yaml").exists() and r[0] != "python_controller_on_command_line"]


@pytest.mark.parametrize("name,at,field,words", expected_errors(), ids=lambda v: v if isinstance(v, str) else "")
def test_a_bad_scene_raises_scene_error_with_its_location(name, at, field, words):
    with pytest.raises(tubeswarm.SceneError) as raised:
        tubeswarm.load_scene(f"tests/bad_scenes/{name}.yaml")
    e = raised.value
    line, column = (int(v) for v in at.split(":"))
    assert (e.line, e.column, e.field) == (line, column, field)
    assert e.file == f"tests/bad_scenes/{name}.yaml"
    assert words in e.message and str(e).startswith(f"{e.file}:{line}:{column}: {field}")


def test_a_bad_override_is_named_by_the_set_that_gave_it():
    with pytest.raises(tubeswarm.SceneError) as raised:
        tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"controller.k1": -1})
    e = raised.value
    assert e.line is None and e.field == "controller.k1" and "set={'controller.k1': -1}" in e.location


def test_overrides_take_python_values():
    scene = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={
        "simulation.duration": 2.5, "output.trajectories": True, "controller.type": "baseline", "simulation.seed": 7})
    assert scene.duration == 2.5 and scene.controller == "baseline" and scene.total_steps == 250
    assert "output.trajectories=true" in scene.overrides and "simulation.seed=7" in scene.overrides


def test_describe_is_what_validate_prints(tubeswarm_cli):
    for name in ("paper_narrow", "robotarium_annular", "cosine_neck"):
        scene = tubeswarm.load_scene(f"scenes/{name}.yaml")
        assert scene.describe() == tubeswarm_cli("validate", f"scenes/{name}.yaml").stdout


def test_the_preflight_is_what_run_prints(tmp_path, tubeswarm_cli):
    scene = tubeswarm.load_scene("scenes/paper_narrow.yaml", set={"simulation.duration": 0.1})
    printed = tubeswarm_cli("run", "scenes/paper_narrow.yaml", "--duration", "0.1", "--out", tmp_path).stdout
    preflight = scene.preflight()
    assert preflight["text"] in printed and 0 < preflight["clearance_ratio"] <= 1
    assert preflight["narrowest_radius"] == pytest.approx(0.8, abs=1e-3)


def test_the_tube_is_readable_for_plots():
    scene = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml")
    l = np.linspace(0, scene.tube_length, 500)
    upper, lower = scene.widths(l)
    assert np.array_equal(scene.widths(l[::-3])[0], upper[::-3])  # any strides
    assert upper.min() == pytest.approx(0.8, abs=1e-3) and lower.max() == pytest.approx(5.0)
    points, tangents, curvature = scene.frames([0.0, scene.tube_length])
    assert np.allclose(np.linalg.norm(tangents, axis=1), 1) and points.shape == (2, 2)
    p_u, p_d = scene.walls()
    assert p_u.shape[1] == p_d.shape[1] == 2 and len(p_u) > 100
    assert scene.arena is None and tubeswarm.load_scene(ROOT / "scenes/robotarium_annular.yaml").arena == (-1.6, -1.0, 1.6, 1.0)
