"""docs/python.md's worked examples (docs/examples/*.py), each run as a user would run it."""
import re
import subprocess

from conftest import ROOT, python_command, python_env


def run_example(name, *args):
    done = subprocess.run(python_command(f"docs/examples/{name}") + [str(a) for a in args], cwd=ROOT,
                          capture_output=True, text=True, timeout=300, env=python_env())
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_the_controller_example_runs_and_reports_its_run(tmp_path):
    out = run_example("python_controller.py", tmp_path)
    exited, robots = map(int, re.match(r"(\d+) of (\d+) exited in 40 s", out).groups())
    assert robots == 25 and 0 < exited <= 25
    assert (tmp_path / "summary.json").exists() and "contacts robot-robot 0" in out


def test_the_stepping_example_draws_its_plot(tmp_path):
    out = run_example("python_stepping.py", tmp_path / "stepping.png")
    assert (tmp_path / "stepping.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.match(r"\d+ exited by t = 30.0 s", out)


def test_the_sweep_example_prints_its_points(tmp_path):
    out = run_example("python_sweep.py", tmp_path / "sweep")
    rows = [line.split() for line in out.splitlines()[1:4]]
    assert [r[0] for r in rows] == ["0.5", "1", "2"] and all(r[1] == "3" for r in rows)
    assert "9 runs" in out


def test_the_papers_robotarium_experiment_runs_as_a_robotarium_script(tmp_path):
    out = run_example("robotarium_tube.py", tmp_path)
    assert "No errors or warnings in your simulation! Your script will run on the Robotarium!" in out
    assert "Box2D contacts begun: 0 robot-robot, 0 robot-wall" in out
    low, high = map(float, re.search(r"after 150 s: ([\d.]+) to ([\d.]+) laps", out).groups())
    assert 0.5 < low <= high < 2  # the swarm went round the ring, at v_max = 0.1 m/s
    summary = __import__("json").loads((tmp_path / "summary.json").read_text())
    assert summary["steps"] == 4545 and summary["contacts"]["robot_robot"] == 0


def test_a_frame_is_redrawn_from_trajectories_h5_alone(tmp_path, tubeswarm_cli):
    tubeswarm_cli("run", "scenes/paper_narrow.yaml", "--out", tmp_path / "run", "-q", "--duration", "20",
                  "--set", "output.trajectories=true")
    out = run_example("redraw_frame.py", tmp_path / "run/trajectories.h5", 20, tmp_path / "frame.png")
    assert out.startswith("t = 20.00 s: 25 robots drawn")
    assert (tmp_path / "frame.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
