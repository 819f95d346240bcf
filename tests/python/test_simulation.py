"""tubeswarm.Simulation (src/python/simulation.cpp): stepping, views, events, Ctrl-C, the GIL."""
import gc
import signal
import threading
import time

import numpy as np
import pytest

import tubeswarm
from conftest import ROOT, python_script
from tubeswarm.simulation import VIEWS


def test_views_are_the_simulations_memory_read_only_and_without_copies(paper_scene):
    sim = tubeswarm.Simulation(paper_scene)
    views = {name: getattr(sim, name) for name in VIEWS}
    for name, view in views.items():
        assert not view.flags.writeable, name
        assert len(view) == 25, name
        with pytest.raises(ValueError):
            view[0] = 0
    before = views["positions"].copy()
    sim.step(50)
    assert views["positions"] is sim.positions  # the same array, now showing step 50
    assert not np.array_equal(views["positions"], before)
    assert sim.t == pytest.approx(50 * paper_scene.dt) and sim.steps == 50
    assert np.array_equal(sim.u123, sim.u1 + sim.u2 + sim.u3)  # summed in that order, as the step does
    assert np.array_equal(np.flatnonzero(sim.in_tube), sim.active)
    assert np.array_equal(sim.exited, ~sim.in_tube) and sim.exited_count == np.count_nonzero(sim.exited)
    assert np.all(sim.rho_hat > 0) and np.all(sim.rho_d >= 0)


def test_a_view_outliving_its_simulation_keeps_its_memory_and_a_closed_simulation_refuses(paper_scene):
    sim = tubeswarm.Simulation(paper_scene)
    sim.step(20)
    positions, l = sim.positions, sim.l
    last = positions.copy()
    sim.close()
    with pytest.raises(RuntimeError, match="closed"):
        sim.positions
    with pytest.raises(RuntimeError, match="closed"):
        sim.step()
    with pytest.raises(RuntimeError, match="closed"):
        sim.done
    del sim
    gc.collect()
    junk = [np.ones(100_000) for _ in range(20)]  # would reuse freed memory, were it freed
    assert np.array_equal(positions, last) and np.all(np.isfinite(l))
    del junk


def test_the_steps_contacts_are_the_events_of_the_last_step_only():
    scene = tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"safety.filter": "none"})

    def sideways(state):  # every robot straight at the upper wall and back: contacts begin and end
        direction = 1.0 if (state.step // 150) % 2 == 0 else -1.0
        return np.tile([0.0, direction * state.config["v_max"]], (state.count, 1))

    sim = tubeswarm.Simulation(scene, controller=sideways, density=False)
    begins = ends = 0
    for _ in range(600):
        sim.step()
        events = sim.contacts
        assert np.all(events["step"] == sim.steps)
        begins += int(np.sum(events["event"] == b"begin"))
        ends += int(np.sum(events["event"] == b"end"))
    assert begins == sim.contacts_robot_robot + sim.contacts_robot_wall and begins > 0 and ends > 0
    assert set(sim.contacts.dtype.names) >= {"t", "robot", "other", "kind", "x", "y", "depth", "impulse"}


def test_metrics_are_the_rows_so_far(paper_scene):
    sim = tubeswarm.Simulation(paper_scene)
    assert len(sim.metrics(frame=False)) == 1  # t = 0
    sim.step(25)
    rows = sim.metrics(frame=False)
    assert list(rows["t"]) == pytest.approx([0.0, 0.1, 0.2])  # every output.every = 10 steps
    assert rows["in_tube"][-1] == len(sim.active)


def test_stepping_stops_at_the_duration(paper_scene):
    sim = tubeswarm.Simulation(paper_scene)
    assert sim.step(10_000) == paper_scene.total_steps and sim.done
    assert sim.step(5) == 0


def test_the_gil_is_released_while_it_steps():
    sim = tubeswarm.Simulation(ROOT / "scenes/robotarium_annular.yaml")
    counts = []
    stop = threading.Event()

    def count():
        n = 0
        while not stop.is_set():
            n += 1
        counts.append(n)

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.05)
    start = time.process_time()
    sim.step(4000)  # about 0.1 s of C++
    stepped = time.process_time() - start
    stop.set()
    worker.join()
    # The counting thread ran while C++ stepped: the two used more CPU than the step alone would.
    assert counts[0] > 100_000, "the counting thread was starved: the GIL was held"
    assert sim.steps == 4000 and stepped > 0


def test_ctrl_c_stops_a_step_loop_with_keyboard_interrupt_and_the_simulation_stays_usable():
    # A watcher thread says "started" once step() has begun (the only thing it may ask of a stepping simulation).
    child = python_script(
        "import threading, time, tubeswarm\n"
        "sim = tubeswarm.Simulation(tubeswarm.load_scene('scenes/robotarium_annular.yaml', "
        "set={'simulation.duration': 36000}))\n"
        "def watch():\n"
        "    while not sim.stepping:\n"
        "        time.sleep(0.001)\n"
        "    print('started', flush=True)\n"
        "threading.Thread(target=watch, daemon=True).start()\n"
        "try:\n"
        "    sim.step(10_000_000)\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt at', sim.steps, flush=True)\n"
        "    sim.step(3)\n"
        "    print('then', sim.steps, flush=True)\n")
    assert child.stdout.readline().strip() == "started", child.stderr.read()
    start = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=30)
    assert time.monotonic() - start < 2, "Ctrl-C must stop the loop within its 20 ms checks"
    lines = out.splitlines()
    assert lines[0].startswith("KeyboardInterrupt at"), err
    steps = int(lines[0].split()[-1])
    assert 0 <= steps < 10_000_000 and lines[1] == f"then {steps + 3}"


@pytest.mark.parametrize("call", ["step", "close", "save", "controller_input"])
def test_a_controller_cannot_step_close_or_save_its_own_simulation_mid_step(tmp_path, call):
    holder = {}

    def meddling(state):
        sim = holder["sim"]
        {"step": lambda: sim.step(), "close": sim.close, "save": lambda: sim.save(tmp_path),
         "controller_input": sim.controller_input}[call]()
        return np.zeros((state.count, 2))

    sim = holder["sim"] = tubeswarm.Simulation(ROOT / "scenes/paper_narrow.yaml", controller=meddling, density=False)
    with pytest.raises(tubeswarm.ControllerError, match="while this simulation is inside its own step") as raised:
        sim.step(5)
    assert raised.value.step == 0 and isinstance(raised.value.__cause__, RuntimeError)
    assert np.all(np.isfinite(sim.positions))  # the state is whole: the step stopped before it moved anything


def test_another_thread_may_not_read_a_simulation_while_it_steps():
    sim = tubeswarm.Simulation(tubeswarm.load_scene(ROOT / "scenes/robotarium_annular.yaml",
                                                    set={"simulation.duration": 36000, "output.every": 1}))
    refused = []

    def read():
        while not sim.stepping:
            time.sleep(0.0005)
        for what in (sim.metrics, lambda: sim.contacts, lambda: sim.t, lambda: sim.active):
            try:
                what()
            except RuntimeError as e:
                refused.append(str(e))

    reader = threading.Thread(target=read)
    reader.start()
    sim.step(20_000)
    reader.join()
    assert len(refused) == 4 and all("while this simulation is inside its own step" in r for r in refused)
    assert len(sim.metrics(frame=False)) == 20_001  # and afterwards, everything


def test_a_changing_population_keeps_one_column_per_id_and_never_reuses_one(tmp_path):
    # 3 robots/s into a 20 m tube for 12 s, regular arrivals: floor(36) + 1 = 37 ids, robots leaving at its end.
    scene_file = tmp_path / "fed.yaml"
    scene_file.write_text("tube:\n  curve:\n    - line: {from: [0, 0], to: [20, 0]}\n  radius: 3\n"
                          "robots:\n  inflow: {rate: 3}\nsimulation: {duration: 12}\n")
    sim = tubeswarm.Simulation(tubeswarm.load_scene(str(scene_file)))
    assert len(sim.positions) == 37 and sim.waiting.all() and not sim.in_tube.any()
    assert np.isnan(sim.positions).all() and np.isnan(sim.l).all()
    entries = np.zeros(37, dtype=int)
    was_in = sim.in_tube.copy()
    while not sim.done:
        sim.step(1)
        entries += sim.in_tube & ~was_in  # an id that enters now
        assert np.array_equal(sim.waiting, ~sim.in_tube & ~sim.exited)  # each id in exactly one of three states
        was_in = sim.in_tube.copy()
    assert entries.max() == 1, "no id entered twice"
    assert entries.sum() == 36 and not entries[36], "36 arrivals took ids 0..35 in order"
    assert np.array_equal(sim.laps, sim.exited.astype(int))
    assert sim.exited_count == int(sim.exited.sum()) >= 5  # the first arrivals crossed 20 m in time
    assert np.isnan(sim.positions[36]).all(), "the id no arrival took is nowhere"
