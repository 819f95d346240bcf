"""tubeswarm.robotarium: the Robotarium simulator's API on tubeswarm's Box2D physics, and a Robotarium script
(docs/examples/robotarium_go_to_goal.py) that runs on it with no change but its import line."""
import json
import math
import os
import re
import subprocess
import time

import numpy as np
import pytest

import tubeswarm
from conftest import ROOT, python_command, python_env
from tubeswarm.robotarium import Robotarium, generate_initial_conditions, tube_velocities

SCRIPT = ROOT / "docs/examples/robotarium_go_to_goal.py"
IMPORT_HERE = "from tubeswarm.robotarium import Robotarium"
IMPORT_THERE = "from rps.robotarium import Robotarium"
ANNULAR = ROOT / "scenes/robotarium_annular.yaml"


def quiet(n, poses, **kw):
    return Robotarium(number_of_robots=n, show_figure=False, sim_in_real_time=False,
                      initial_conditions=np.array(poses, dtype=float), **kw)


def run_script(path, tmp_path, *args, pythonpath=()):
    out = tmp_path / "out"
    env = python_env(dict(TUBESWARM_ROBOTARIUM_OUT=str(out), TUBESWARM_ROBOTARIUM_REAL_TIME="0",
                          TUBESWARM_ROBOTARIUM_FIGURE="0"))
    env["PYTHONPATH"] = os.pathsep.join([*map(str, pythonpath), *filter(None, [env.get("PYTHONPATH")])])
    done = subprocess.run(python_command(path) + list(args), capture_output=True, text=True, env=env, cwd=ROOT,
                          timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(out / "robotarium.json", encoding="utf-8") as f:
        report = json.load(f)
    distance = float(re.search(r"largest distance to a goal: ([0-9.]+) m", done.stdout).group(1))
    return done.stdout, report, distance


def code_lines(text):
    """The script's lines of code: no comments, no docstrings."""
    body = re.sub(r'"""(?:.|\n)*?"""', "", text)
    return [line.split("#")[0].rstrip() for line in body.splitlines() if line.split("#")[0].strip()]


def test_the_go_to_goal_script_as_written_for_the_robotarium_runs_here_with_barriers_and_no_errors(tmp_path):
    text = SCRIPT.read_text(encoding="utf-8")
    backend = [line for line in code_lines(text) if "tubeswarm" in line or "rps" in line]
    assert backend == [IMPORT_HERE]  # the one line that names a backend
    # The script as the Robotarium takes it (its import swapped), run here through an `rps` that is tubeswarm's.
    rps = tmp_path / "shim" / "rps"
    rps.mkdir(parents=True)
    (rps / "__init__.py").write_text("")
    (rps / "robotarium.py").write_text(IMPORT_HERE + "\n")
    there = tmp_path / "go_to_goal_rps.py"
    there.write_text(text.replace(IMPORT_HERE, IMPORT_THERE, 1), encoding="utf-8")
    stdout, report, distance = run_script(there, tmp_path, pythonpath=[tmp_path / "shim"])
    assert "No errors or warnings" in stdout or "No hard errors detected" in stdout, stdout
    assert not report["hard_errors"]
    assert report["robotarium"]["collisions"] == 0 and report["robotarium"]["boundary"] == 0
    assert report["box2d"]["robot_robot_contacts"] == 0
    assert report["box2d"]["closest_centres"] > 0.11  # the bodies never touched
    assert distance < 0.05  # every robot at its goal
    assert report["iterations"] < 3000  # ... before the script's cap


def test_without_barriers_the_head_on_swap_collides_and_the_report_says_so(tmp_path):
    stdout, report, distance = run_script(SCRIPT, tmp_path, "--no-barriers")
    assert "Errors detected, your script will NOT run on the Robotarium" in stdout, stdout
    assert report["hard_errors"] and report["robotarium"]["collisions"] > 0
    assert report["robotarium"]["closest_check_points"] <= 0.135
    assert report["box2d"]["robot_robot_contacts"] > 0  # Box2D's bodies touched, and pushed each other
    assert report["box2d"]["closest_centres"] < 0.115
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["contacts"]["robot_robot"] == report["box2d"]["robot_robot_contacts"]


def test_get_poses_comes_once_before_each_step():
    r = quiet(2, [[0, 0.5], [0, 0], [0, 0]])
    with pytest.raises(AssertionError, match="get_poses"):
        r.step()  # no get_poses() yet
    r.get_poses()
    with pytest.raises(AssertionError, match="once per call of step"):
        r.get_poses()
    r.step()
    with pytest.raises(AssertionError, match="get_poses"):
        r.step()  # again without get_poses()
    r.get_poses()
    r.step()
    assert r._iterations == 2 and r._sim.steps == 2


def test_a_command_over_the_wheel_limits_is_clipped_wheel_by_wheel_and_counted(capsys):
    r = quiet(2, [[0, 0.5], [0, 0.3], [0, 1.0]])
    x = r.get_poses()
    r.set_velocities(np.arange(2), np.array([[1.0, 0.05], [0.0, 0.0]]))  # 1 m/s: both wheels 62.5 rad/s
    r.step()
    y = r.get_poses()
    moved = np.hypot(*(y[:2] - x[:2]))
    assert moved[0] <= 0.2 * 0.033 + 1e-6 and moved[0] == pytest.approx(0.2 * 0.033, abs=1e-6)
    assert moved[1] == pytest.approx(0.05 * 0.033, abs=1e-6)
    assert r.velocities[:, 0] == pytest.approx([0.2, 0.0])
    r.set_velocities(np.arange(2), np.array([[0.1, 0.1], [0.0, 0.0]]))
    r.step()
    report = r.debug()
    assert report["robotarium"]["actuator"] == 1 and report["robotarium"]["actuator_share"] == 0.5
    assert not report["hard_errors"]
    printed = capsys.readouterr().out
    assert "No hard errors detected" in printed and "WARNING: 1 out of 2" in printed


def test_clipping_each_wheel_changes_the_turn_ratio_as_on_the_robotarium():
    r = quiet(1, [[0], [0], [0]])
    r.get_poses()
    r.set_velocities([0], np.array([[0.2], [2.0]]))  # wheels 12.5 -+ 6.5625: the right one clipped
    r.step()
    wl, wr = (2 * 0.2 - 0.105 * 2.0) / 0.032, 12.5
    assert r.velocities[:, 0] == pytest.approx([0.016 * (wl + wr) / 2, 0.016 * (wr - wl) / 0.105])
    assert r.get_poses()[2, 0] == pytest.approx(0.033 * 0.016 * (wr - wl) / 0.105, abs=1e-6)


def test_one_step_moves_the_pose_as_the_unicycle_does():
    r = quiet(2, [[-0.3, 0.4], [0.1, -0.2], [0.0, 0.0]])
    x = r.get_poses()
    assert x.shape == (3, 2) and x[0] == pytest.approx([-0.3, 0.4]) and x[1] == pytest.approx([0.1, -0.2])
    r.set_velocities([0, 1], np.array([[0.1, 0.0], [0.0, 1.5]]))
    r.step()
    y = r.get_poses()
    assert y[0, 0] - x[0, 0] == pytest.approx(0.1 * 0.033, abs=1e-6)
    assert y[1, 0] == pytest.approx(x[1, 0], abs=1e-6) and y[2, 0] == pytest.approx(0, abs=1e-6)
    assert y[:2, 1] == pytest.approx(x[:2, 1], abs=1e-6)  # turning on the spot
    assert y[2, 1] == pytest.approx(1.5 * 0.033, abs=1e-5)


def test_a_robot_driven_at_the_arena_edge_is_stopped_by_its_wall_and_stays_in():
    r = quiet(3, [[1.3, -1.3, 0.0], [0.0, 0.2, 0.7], [0.0, math.pi, math.pi / 2]])
    for _ in range(250):  # 8 s at 0.2 m/s: far past the edges
        r.get_poses()
        r.set_velocities(np.arange(3), np.full((2, 3), [[0.2], [0.0]]))
        r.step()
    x = r.get_poses()
    assert 1.6 - 0.055 - 0.01 < x[0, 0] <= 1.6 - 0.055 + 0.01  # against the wall x = 1.6
    assert -1.6 + 0.055 - 0.01 <= x[0, 1] < -1.6 + 0.055 + 0.01
    assert 1.0 - 0.055 - 0.01 < x[1, 2] <= 1.0 - 0.055 + 0.01
    report = r.report()
    assert report["box2d"]["robot_wall_contacts"] >= 3
    assert report["robotarium"]["boundary"] == 0  # the centres never left the arena
    assert report["box2d"]["in_tube"] == 3 and report["box2d"]["exited"] == 0  # none left through x = 1.6


def test_out_writes_the_run_files_the_report_and_the_figure(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    out = tmp_path / "run"
    r = Robotarium(number_of_robots=3, show_figure=True, sim_in_real_time=False, out=out, seed=4)
    assert r.figure is not None and r.axes is not None
    for _ in range(40):
        r.get_poses()
        r.set_velocities(np.arange(3), np.full((2, 3), [[0.1], [0.5]]))
        r.step()
    report = r.call_at_scripts_end()
    for name in ("summary.json", "metrics.csv", "contacts.csv", "violations.csv", "stalls.csv", "robotarium.json",
                 "figure.png", "robotarium_scene.yaml"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["robotarium"]["collisions"] == 0 and summary["model"]["wheel_saturation"] == "clip"
    # The scene ran from the backend's private copy (no one else could change it between writing and loading);
    # its text is written beside the results, and loads as the scene that ran.
    assert summary["source"].endswith("/robotarium_scene.yaml") and not summary["source"].startswith(str(out))
    copy = tubeswarm.load_scene(out / "robotarium_scene.yaml")
    assert copy.robot_count == 3 and copy.text == r._scene.text
    assert json.loads((out / "robotarium.json").read_text())["iterations"] == report["iterations"] == 40
    run = tubeswarm.read_run(out, frame=False)
    assert run.metrics["t"][0] == 0 and run.metrics["t"][-1] == pytest.approx(30 * 0.033)  # a row a second
    assert not run.completed  # the script ended long before the backend's duration
    r.close()


def test_without_a_figure_there_is_none():
    r = quiet(1, [[0], [0], [0]])
    assert r.figure is None and r.axes is None


def test_random_initial_poses_are_seeded_apart_and_inside():
    a = Robotarium(number_of_robots=50, show_figure=False, sim_in_real_time=False, seed=7).get_poses()
    b = Robotarium(number_of_robots=50, show_figure=False, sim_in_real_time=False, seed=7).get_poses()
    c = generate_initial_conditions(50, seed=8)
    assert a.shape == (3, 50) and np.allclose(a, b, atol=1e-6) and not np.allclose(a, c)
    ahead = a[:2] + 0.025 * np.vstack((np.cos(a[2]), np.sin(a[2])))
    i, j = np.triu_indices(50, 1)
    assert np.hypot(*(ahead[:, i] - ahead[:, j])).min() > 0.135  # no collision at t = 0
    assert np.all(np.abs(a[0]) < 1.6 - 0.055) and np.all(np.abs(a[1]) < 1.0 - 0.055)


def test_the_robotariums_argument_checks():
    with pytest.raises(AssertionError, match="between 0 and 50"):
        Robotarium(number_of_robots=51, show_figure=False)
    with pytest.raises(AssertionError, match="between 0 and 50"):
        Robotarium(show_figure=False)  # the default -1: say how many
    with pytest.raises(AssertionError, match="integer"):
        Robotarium(number_of_robots=2.0, show_figure=False)
    with pytest.raises(AssertionError, match="3xN"):
        Robotarium(number_of_robots=2, show_figure=False, initial_conditions=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="inside the arena"):
        quiet(1, [[1.58], [0], [0]])
    with pytest.raises(ValueError, match="Assumption 3"):
        quiet(2, [[0, 0.1], [0, 0], [0, 0]])  # the bodies overlap
    with pytest.warns(UserWarning, match="draws the obstacles but does not simulate them"):
        r = quiet(1, [[0], [0], [0]], use_distance_sensors=True, skip_initialization=True,
                  obstacles=np.full((1, 2, 2), np.nan))
    assert r.get_distances().shape == (7, 1)
    with pytest.warns(UserWarning, match="show_robot_ids"):
        quiet(1, [[0], [0], [0]], show_robot_ids=True)  # a display switch: accepted, ignored


def test_in_real_time_a_step_takes_the_robotariums_time_step():
    r = Robotarium(number_of_robots=1, show_figure=False, sim_in_real_time=True, initial_conditions=np.zeros((3, 1)))
    start = time.perf_counter()
    for _ in range(10):
        r.get_poses()
        r.step()
    assert time.perf_counter() - start >= 9 * 0.033


def test_step_past_the_duration_raises():
    r = quiet(1, [[0], [0], [0]], duration=0.1)
    for _ in range(r._scene.total_steps):
        r.get_poses()
        r.step()
    r.get_poses()
    with pytest.raises(RuntimeError, match="duration"):
        r.step()


def annular_poses():
    """The paper's ten robots on the ellipse, along its tangent (counter-clockwise)."""
    s = np.arange(10) * 2 * np.pi / 10 + 0.24
    x, y = 1.15 * np.cos(s), 0.6 * np.sin(s)
    return np.vstack((x, y, np.arctan2(0.6 * np.cos(s), -1.15 * np.sin(s))))


def test_tube_velocities_are_the_flow_adaptive_laws_and_the_robots_execute_them():
    r = quiet(10, annular_poses(), tube=ANNULAR)
    state = r._sim.controller_input()
    u = tube_velocities(r)
    assert u.shape == (2, 10)
    along = np.einsum("ij,ji->i", state.tangent, u[:, state.id])
    assert np.all(along > 0)  # each robot asked to move on along the tube
    assert np.all(np.hypot(*u) <= 0.1 + 1e-9)  # the tube scene's v_max
    d = r.lookahead
    for _ in range(30):
        x = r.get_poses()
        u = tube_velocities(r)
        c, s = np.cos(x[2]), np.sin(x[2])
        points = r._sim.positions.copy()
        r.set_velocities(np.arange(10), np.vstack((c * u[0] + s * u[1], (-s * u[0] + c * u[1]) / d)))
        r.step()
        assert np.allclose(r._sim.positions - points, u.T * 0.033, atol=2e-4)  # the points moved at u
    report = r.report()
    assert not report["hard_errors"] and report["box2d"]["robot_robot_contacts"] == 0
    assert report["box2d"]["robot_wall_contacts"] == 0


def test_a_tube_scene_refuses_robots_outside_its_tube_and_draws_its_walls():
    poses = annular_poses()
    poses[:2, 0] = [0.0, 0.0]  # the ellipse's middle: not in the ring
    with pytest.raises(ValueError, match="robotarium_annular"):
        quiet(10, poses, tube=ANNULAR)
    walls = tubeswarm.load_scene(ANNULAR).walls()  # what the figure draws: the walls Box2D has
    assert len(walls) == 2  # closed: no entrance or exit
    outer, inner = sorted(walls, key=lambda w: -np.abs(w[:, 0]).max())
    assert np.abs(outer[:, 0]).max() == pytest.approx(1.15 + 0.15, abs=2e-3)  # 2 r_s at the long axis' ends
    assert np.abs(inner[:, 1]).max() == pytest.approx(0.6 - 0.25, abs=2e-3)  # 0.25 m at the short axis' ends


@pytest.mark.parametrize("tube", [None, ANNULAR])
def test_the_video_and_trajectories_are_the_scripts_run_replayed(tmp_path, tube):
    h5py = pytest.importorskip("h5py")
    poses = annular_poses() if tube else generate_initial_conditions(6, seed=3)
    r = quiet(poses.shape[1], poses, tube=tube, out=tmp_path, video=True, trajectories=True)
    n = poses.shape[1]
    for k in range(120):
        x = r.get_poses()
        r.set_velocities(np.arange(n), np.vstack((np.full(n, 0.08), np.full(n, 0.6 * math.sin(k / 20)))))
        r.step()
    last = r.get_poses()
    report = r.debug()
    assert report["iterations"] == 120
    assert (tmp_path / "video.mp4").stat().st_size > 1000
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["steps"] == 120 and summary["render"]["frames"] > 0
    with h5py.File(tmp_path / "trajectories.h5") as f:
        centres, headings, t = f["centres"][()], f["headings"][()], f["t"][()]
    assert t[-1] == pytest.approx(120 * 0.033)
    assert np.array_equal(centres[-1].T, last[:2])  # the same run, bit for bit
    assert np.array_equal(np.arctan2(np.sin(headings[-1]), np.cos(headings[-1])), last[2])  # get_poses wraps theta
    assert (tmp_path / "robotarium.json").exists()


def test_the_backends_files_never_go_through_a_link_placed_in_out(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    for name in ("robotarium.json", "robotarium_scene.yaml", "figure.png"):
        (out / name).symlink_to(victim)
    r = quiet(2, generate_initial_conditions(2, seed=5), out=out)
    r.get_poses()
    r.set_velocities(np.arange(2), np.zeros((2, 2)))
    r.step()
    with pytest.raises(RuntimeError, match="robotarium.json is a symbolic link"):
        r.debug()  # refused, as every file tubeswarm writes (base/file_system)
    assert victim.read_text() == "precious"  # never written through
