"""Controllers written in Python (src/python/python_controller.cpp): what they are given, what they return."""
import json

import numpy as np
import pytest

import tubeswarm
from conftest import HERE, ROOT


def baseline_in_python(state):
    """w_i = sat(u123, v_max) (model.md section 5), in the same operations as controller.cpp's saturate:
    the norm as sqrt(x x + y y), then v_max u / |u| where |u| > v_max."""
    u = state.u_safe
    norm = np.sqrt(u[:, 0] * u[:, 0] + u[:, 1] * u[:, 1])[:, None]
    v_max = state.config["v_max"]
    return np.where(norm <= v_max, u, v_max * u / norm)


baseline_in_python.needs_density = False


def test_a_python_copy_of_the_baseline_reproduces_the_built_in_one_bit_for_bit():
    scene = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"controller.type": "baseline"})
    built_in = tubeswarm.Simulation(scene)
    python = tubeswarm.Simulation(scene, controller=baseline_in_python)
    assert python.controller == "python" and built_in.controller == "baseline"
    for _ in range(10):
        built_in.step(100)
        python.step(100)
        for view in ("positions", "velocities", "centres", "l", "lambda_", "u123"):
            assert np.array_equal(getattr(built_in, view), getattr(python, view)), view
    assert built_in.steps == python.steps == 1000
    assert np.array_equal(built_in.exited, python.exited) and built_in.exited_count == python.exited_count and built_in.contacts_robot_wall == python.contacts_robot_wall
    assert np.array_equal(built_in.metrics(frame=False)[["amd", "min_robot_distance"]],
                          python.metrics(frame=False)[["amd", "min_robot_distance"]])


def test_a_python_controller_calling_the_built_in_flow_adaptive_law_reproduces_it():
    scene = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml")
    law = tubeswarm.builtin_controller(scene, "flow_adaptive")
    built_in, python = tubeswarm.Simulation(scene), tubeswarm.Simulation(scene, controller=law)
    built_in.step(300)
    python.step(300)
    assert np.array_equal(built_in.positions, python.positions)


def test_the_controller_is_given_the_robots_in_the_tube_and_the_scene_config():
    seen = []

    def record(state):
        seen.append((state.step, state.time, state.id.copy(), state.p.copy(), state.l.copy(), state.config))
        return np.zeros((state.count, 2))

    sim = tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=record, density=False)
    before = sim.positions.copy()
    sim.step(3)
    assert [s[0] for s in seen] == [0, 1, 2] and seen[1][1] == pytest.approx(sim.scene.dt)
    step, _, ids, p, l, config = seen[0]
    assert np.array_equal(ids, np.arange(25)) and np.array_equal(p, before)
    assert config["v_max"] == sim.scene.v_max and config["robot_count"] == 25 and config["params"] == {}
    assert np.all(np.diff(l[np.argsort(ids)]) != 0)
    assert np.allclose(sim.positions, before, rtol=0, atol=1e-6)  # zero commands: nobody moved (Box2D's floats)


def test_density_is_given_when_asked_for_and_not_otherwise():
    rho = {}

    def record(key):
        def f(state):
            rho[key] = state.rho_hat.copy()
            return np.zeros((state.count, 2))
        return f

    tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=record("on"), density=True).step()
    tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=record("off"), density=False).step()
    assert np.all(rho["on"] > 0) and np.all(rho["off"] == 0)


@pytest.mark.parametrize("answer,expected", [
    (lambda s: 1 / 0, "ZeroDivisionError"),
    (lambda s: np.full((s.count, 2), np.nan), "not finite"),
    (lambda s: np.zeros((s.count, 3)), "of shape (25, 3), expected an array of shape (25, 2)"),
    (lambda s: "fast", "returned str"),
    (lambda s: s.u_safe.astype(complex), "returned complex numbers"),
])
def test_a_controller_that_fails_stops_the_run_at_its_step_with_outputs_marked_incomplete(tmp_path, answer, expected):
    calls = []

    def controller(state):
        calls.append(state.step)
        return np.zeros((state.count, 2)) if state.step < 7 else answer(state)

    with pytest.raises(tubeswarm.ControllerError) as raised:
        tubeswarm.run(ROOT / "scenes/paper_narrow.yaml", tmp_path, controller=controller)
    assert raised.value.step == 7 and "step 7" in str(raised.value) and expected in str(raised.value)
    assert calls[-1] == 7
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["completed"] is False and summary["controller"] == "python"
    # A simulation stepped from Python says the same, and stays at the step.
    sim = tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=controller)
    with pytest.raises(tubeswarm.RunFault) as again:
        sim.step(20)
    assert again.value.step == 7 and again.value.stage == "control" or again.value.stage == "physics"
    if expected == "ZeroDivisionError":
        assert isinstance(raised.value.__cause__, ZeroDivisionError)


def test_a_scene_names_its_python_controller_and_the_command_line_refuses_it(tmp_path, tubeswarm_cli):
    scene_path = HERE / "scenes/python_controller.yaml"
    result = tubeswarm.run(scene_path, tmp_path / "py")
    assert result.summary["controller"] == "python" and result.completed
    # controller.params.speed scales u123: at 0.5 the swarm is behind where it is at 1.0.
    faster = tubeswarm.Simulation(tubeswarm.load_scene(scene_path, set={"controller.params.speed": 1.0}))
    slower = tubeswarm.Simulation(scene_path)
    faster.run()
    slower.run()
    assert slower.l.mean() < faster.l.mean() - 0.3
    assert slower.l.mean() > tubeswarm.Simulation(scene_path).l.mean() + 0.5  # and it did move
    refused = tubeswarm_cli("run", scene_path, "--out", tmp_path / "cli", check=False)
    assert refused.returncode == 2
    assert "python_controller.yaml:12:9: controller.type: a python controller runs from Python" in refused.stderr
    assert not (tmp_path / "cli" / "summary.json").exists()


def test_ctrl_c_inside_the_controller_stops_the_run_as_an_interrupt(tmp_path):
    def interrupted(state):
        if state.step == 5:
            raise KeyboardInterrupt  # what Python raises in f when Ctrl-C lands while it runs
        return np.zeros((state.count, 2))

    with pytest.raises(KeyboardInterrupt):
        tubeswarm.run(ROOT / "scenes/paper_narrow.yaml", tmp_path, controller=interrupted)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["completed"] is False and summary["stopped_by"] == "SIGINT"
    sim = tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=interrupted)
    with pytest.raises(KeyboardInterrupt):
        sim.step(10)
    with pytest.raises(tubeswarm.RunFault, match="step 5"):  # that step cannot be finished
        sim.step()


def test_a_built_in_controller_refuses_a_state_not_of_its_scene():
    small = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"robots.limit": 9})
    big = tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml")
    law = tubeswarm.builtin_controller(small, "decentralized")
    with pytest.raises(ValueError, match="robots, the scene 9"):
        law(big.controller_input())
    state = tubeswarm.Simulation(small).controller_input()
    state.robots["id"][0] = 7  # ids out of order
    with pytest.raises(ValueError, match="increasing"):
        law(state)
    with pytest.raises(ValueError, match="expected flow_adaptive, baseline or decentralized"):
        tubeswarm.builtin_controller(small, "python")
