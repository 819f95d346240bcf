"""tubeswarm.run and read_run (python/tubeswarm/runs.py): the CLI's outputs, from Python."""
import json

import numpy as np
import pytest

import tubeswarm
from conftest import ROOT

FILES = ("metrics.csv", "contacts.csv", "violations.csv", "stalls.csv")


def summary_without_wall_time(path):
    summary = json.loads(path.read_text())
    summary.pop("wall_seconds")
    return summary


@pytest.mark.parametrize("scene,overrides", [
    ("scenes/paper_narrow.yaml", ["simulation.duration=4"]),
    ("scenes/robotarium_annular.yaml", ["simulation.duration=6"]),   # unicycles, an arena
    ("scenes/cosine_neck.yaml", ["simulation.duration=3", "controller.type=baseline"]),
])
def test_a_run_from_python_writes_what_the_command_writes(tmp_path, tubeswarm_cli, scene, overrides):
    cli, py = tmp_path / "cli", tmp_path / "py"
    args = [a for o in overrides for a in ("--set", o)]
    tubeswarm_cli("run", ROOT / scene, "--out", cli, "--quiet", *args)
    settings = dict(o.split("=", 1) for o in overrides)
    result = tubeswarm.run(ROOT / scene, py, set=settings)
    for name in FILES:
        assert (py / name).read_bytes() == (cli / name).read_bytes(), name
    assert summary_without_wall_time(py / "summary.json") == summary_without_wall_time(cli / "summary.json")
    assert (py / "summary.json").read_text().count("\n") == (cli / "summary.json").read_text().count("\n")
    assert result.completed and result.summary == json.loads((py / "summary.json").read_text())


def test_a_simulation_saved_at_its_end_writes_what_the_command_writes(tmp_path, tubeswarm_cli):
    tubeswarm_cli("run", ROOT / "scenes/paper_narrow.yaml", "--out", tmp_path / "cli", "-q", "--duration", "3")
    sim = tubeswarm.Simulation(tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"simulation.duration": 3}))
    while not sim.done:
        sim.step(37)  # in uneven pieces: the rows and events do not depend on them
    sim.save(tmp_path / "py")
    for name in FILES:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert summary_without_wall_time(tmp_path / "py/summary.json") == summary_without_wall_time(tmp_path / "cli/summary.json")


def test_trajectories_from_python_are_the_commands(tmp_path, tubeswarm_cli):
    h5py = pytest.importorskip("h5py")
    tubeswarm_cli("run", ROOT / "scenes/paper_narrow.yaml", "--out", tmp_path / "cli", "-q", "--duration", "2",
                  "--set", "output.trajectories=true")
    result = tubeswarm.run(ROOT / "scenes/paper_narrow.yaml", tmp_path / "py",
                           set={"simulation.duration": 2, "output.trajectories": True})
    with h5py.File(tmp_path / "cli/trajectories.h5") as f:
        for name in ("t", "positions", "centres", "velocities", "headings", "in_tube", "exited", "l", "lambda", "u1",
                     "u4", "rho_hat", "rho_d", "filter_change", "breaching", "contacts", "violations"):
            assert np.array_equal(result.trajectories[name], f[name][()]), name
        assert np.array_equal(result.trajectories["tube"]["upper_wall"], f["tube/upper_wall"][()])
        assert result.trajectories["tube"]["attrs"]["length"] == f["tube"].attrs["length"]
        assert result.trajectories["attrs"]["completed"] == f.attrs["completed"] == 1
    assert result.trajectories["positions"].shape == (len(result.metrics), 25, 2)


def test_read_run_gives_structured_arrays_without_pandas_and_frames_with_it(tmp_path):
    tubeswarm.run(ROOT / "scenes/paper_narrow.yaml", tmp_path, set={"simulation.duration": 2})
    arrays = tubeswarm.read_run(tmp_path, frame=False)
    assert arrays.metrics.dtype.names[:3] == ("t", "in_tube", "exited")
    assert arrays.metrics["in_tube"].dtype == np.int64 and arrays.metrics["t"][-1] == pytest.approx(2.0)
    lines = (tmp_path / "metrics.csv").read_text().splitlines()
    assert len(arrays.metrics) == len(lines) - 1
    assert float(lines[-1].split(",")[0]) == arrays.metrics["t"][-1]
    pandas = pytest.importorskip("pandas")
    frames = tubeswarm.read_run(tmp_path, frame=True)
    assert isinstance(frames.metrics, pandas.DataFrame)
    assert list(frames.metrics.columns) == list(arrays.metrics.dtype.names)
    assert np.array_equal(frames.metrics["amd"].to_numpy(), arrays.metrics["amd"], equal_nan=True)


def test_an_interrupted_run_writes_its_outputs_marked_incomplete(tmp_path):
    from conftest import python_script
    import signal
    import time
    child = python_script(
        "import sys, tubeswarm\n"
        "try:\n"
        "    tubeswarm.run('scenes/robotarium_annular.yaml', sys.argv[1], set={'simulation.duration': 36000})\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt', flush=True)\n", tmp_path / "out")
    # The event: metrics.csv's temporary holds rows beyond t = 0, so the run loop is stepping (about 30 s to go).
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and child.poll() is None:
        temporaries = list((tmp_path / "out").glob("metrics.csv.tmp.*")) if (tmp_path / "out").exists() else []
        if temporaries and temporaries[0].read_text().count("\n") >= 3:
            break
        time.sleep(0.005)
    else:
        raise AssertionError("the run never began writing its rows: " + child.stderr.read())
    start = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=30)
    assert time.monotonic() - start < 5, "Ctrl-C must stop a run at once"
    assert "KeyboardInterrupt" in out, err
    result = tubeswarm.read_run(tmp_path / "out", frame=False)
    assert result.summary["completed"] is False and result.summary["stopped_by"] == "SIGINT"
    assert 0 < result.metrics["t"][-1] < 36000
    assert not list((tmp_path / "out").glob("*.tmp.*"))  # every temporary published or removed
