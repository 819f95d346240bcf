"""tubeswarm.learning: SwarmEnv (Gymnasium style), ParallelSwarmEnv (PettingZoo parallel style), spaces,
seeds, locality of the observations, rewards, the step rates."""
import importlib
import io
import sys
import types

import numpy as np
import pytest

import tubeswarm
from tubeswarm import learning
from conftest import ROOT

PAPER = str(ROOT / "scenes/paper_narrow.yaml")
SHORT = {"simulation.duration": 3}


def straight_scene(tmp_path, positions, name="scene", length=12, radius=2, duration=5, safety_filter=None):
    """A straight tube along x (r_s 0.2 m, r_a 0.4 m: radius r_s + r_a = 0.6 m) with robots at `positions`."""
    points = ", ".join(f"[{x}, {y}]" for x, y in positions)
    text = f"""name: {name}
tube:
  curve:
    - line: {{from: [0, 0], length: {length}, heading: 0}}
  radius: {radius}
robots:
  safety_radius: 0.2
  avoidance_radius: 0.4
  placement:
    - positions: [{points}]
simulation:
  dt: 0.02
  duration: {duration}
"""
    if safety_filter:
        text += f"safety:\n  filter: {safety_filter}\n"
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return str(path)


def rollout(env, seed, steps, actions):
    obs, _ = env.reset(seed=seed)
    first, trajectory = obs.copy(), []
    for k in range(steps):
        env.step(actions[k])
        trajectory.append(env.sim.positions.copy())
    return first, np.array(trajectory)


# --- spaces ----------------------------------------------------------------------------------------------

def test_shapes_and_dtypes_match_the_spaces_and_contains_holds():
    env = learning.SwarmEnv(PAPER, set=SHORT)
    obs, info = env.reset()
    assert env.observation_space.shape == obs.shape == (25, 5 * 6 + 11) == (env.n, len(env.observation_columns))
    assert obs.dtype == env.observation_space.dtype == np.float32
    assert env.observation_space.contains(obs)
    assert env.action_space.shape == (25, 2) and np.all(env.action_space.high == env.scene.v_max)
    for _ in range(5):
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs, reward, terminated, truncated, info = env.step(a)
        assert env.observation_space.contains(obs) and isinstance(reward, float)
        assert terminated is False and truncated is False
    assert info["in_tube"].shape == (25,) and info["u_safe"].shape == (25, 2)
    env.close()

    penv = learning.ParallelSwarmEnv(PAPER, set=SHORT, neighbours=3)
    observations, infos = penv.reset()
    assert penv.possible_agents == [f"robot_{i}" for i in range(25)] == penv.agents
    assert set(observations) == set(infos) == set(penv.agents)
    for agent, o in observations.items():
        assert o.shape == penv.observation_space(agent).shape == (5 * 3 + 11,)
        assert penv.observation_space(agent).contains(o)
        assert penv.action_space(agent).contains(penv.action_space(agent).sample())
    assert penv.render() is None
    penv.close()


def test_the_fallback_box_refuses_wrong_shapes_dtypes_and_bounds():
    box = learning.Box(-1.0, 1.0, (3, 2), np.float32, seed=1)
    x = box.sample()
    assert x.shape == (3, 2) and x.dtype == np.float32 and box.contains(x)
    assert not box.contains(np.zeros((2, 3), np.float32))
    assert not box.contains(np.zeros((3, 2), np.float64))  # float64 does not cast safely to float32
    assert not box.contains(np.full((3, 2), 1.5, np.float32))
    assert not box.contains(np.full((3, 2), np.nan, np.float32))
    unbounded = learning.Box(-np.inf, np.inf, (4,), np.float32)
    assert np.all(np.isfinite(unbounded.sample())) and unbounded.contains(np.full(4, 1e30, np.float32))


@pytest.fixture
def fake_gym_modules():
    """Fake gymnasium and pettingzoo importable, tubeswarm.learning reloaded over them; restored after."""
    gym, spaces = types.ModuleType("gymnasium"), types.ModuleType("gymnasium.spaces")
    pz = types.ModuleType("pettingzoo")

    class Env:
        def reset(self, *, seed=None, options=None):
            self.reset_seed = seed

    class FakeBox:
        def __init__(self, low, high, shape, dtype):
            self.low, self.high, self.shape, self.dtype = low, high, shape, np.dtype(dtype)

    class ParallelEnv:
        pass

    gym.Env, gym.spaces, spaces.Box, pz.ParallelEnv = Env, spaces, FakeBox, ParallelEnv
    saved = {name: sys.modules.get(name) for name in ("gymnasium", "gymnasium.spaces", "pettingzoo")}
    sys.modules.update({"gymnasium": gym, "gymnasium.spaces": spaces, "pettingzoo": pz})
    try:
        importlib.reload(learning)
        yield Env, FakeBox, ParallelEnv
    finally:
        for name, module in saved.items():
            if module is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = module
        importlib.reload(learning)


def test_with_gymnasium_importable_the_envs_are_its_classes_and_spaces(fake_gym_modules):
    Env, FakeBox, ParallelEnv = fake_gym_modules
    env = learning.SwarmEnv(PAPER, set=SHORT)
    assert isinstance(env, Env)
    assert isinstance(env.observation_space, FakeBox) and isinstance(env.action_space, FakeBox)
    assert env.observation_space.shape == (25, 41) and env.observation_space.dtype == np.float32
    env.reset(seed=5)
    assert env.reset_seed == 5  # gymnasium.Env.reset was called (it seeds np_random)
    penv = learning.ParallelSwarmEnv(PAPER, set=SHORT)
    assert isinstance(penv, ParallelEnv) and isinstance(penv.observation_space("robot_0"), FakeBox)
    env.close()
    penv.close()


def test_without_gymnasium_the_spaces_are_the_fallback_box():
    if learning._gymnasium is not None:
        pytest.skip("gymnasium is installed")
    env = learning.SwarmEnv(PAPER, set=SHORT)
    assert type(env.observation_space) is learning.Box and type(env).__mro__[1] is object
    env.close()


# --- seeds -----------------------------------------------------------------------------------------------

def test_the_same_seed_gives_the_same_episode_and_another_seed_another_when_jittered():
    # The paper's placement is a grid: the seed alone does not move it; jitter=0.05 gives each block a
    # seeded jitter (robots.placement.0.jitter), as sweeps do.
    rng = np.random.default_rng(0)
    actions = rng.uniform(-3, 3, (60, 25, 2))
    env = learning.SwarmEnv(PAPER, set=SHORT, jitter=0.05)
    obs_a, traj_a = rollout(env, 3, 60, actions)
    obs_b, traj_b = rollout(env, 3, 60, actions)
    assert env.seed_used == 3
    assert np.array_equal(obs_a, obs_b) and np.array_equal(traj_a, traj_b)
    obs_c, traj_c = rollout(env, 4, 60, actions)
    assert not np.array_equal(obs_a, obs_c) and not np.array_equal(traj_a[0], traj_c[0])
    jitter = np.linalg.norm(obs_a[:, 30:32] - obs_c[:, 30:32], axis=1)  # l / L and lambda differ a little
    assert np.all(jitter < 0.1)
    env.reset()  # no seed: the last + 1
    assert env.seed_used == 5
    env.close()

    plain = learning.SwarmEnv(PAPER, set=SHORT)
    first, _ = plain.reset()
    assert plain.seed_used == 1  # the scene's own
    assert np.array_equal(plain.reset(seed=7)[0], first)  # an unjittered grid: seeds give the same start
    plain.close()


def test_a_scene_object_is_loaded_again_with_its_overrides_for_another_seed():
    scene = tubeswarm.load_scene(PAPER, set=dict(SHORT, **{"robots.placement.0.jitter": 0.05}))
    env = learning.SwarmEnv(scene)
    first, _ = env.reset()
    assert env.scene is scene and env.seed_used == 1  # its own seed: the Scene as it is
    other, _ = env.reset(seed=2)
    assert env.scene.overrides == scene.overrides + ["simulation.seed=2"]  # its overrides kept
    assert env.scene.duration == scene.duration and not np.array_equal(other, first)  # jittered by seed 2
    assert np.array_equal(env.reset(seed=1)[0], first)
    with pytest.raises(ValueError, match="path"):
        learning.SwarmEnv(scene, jitter=0.05)
    env.close()


# --- actions ---------------------------------------------------------------------------------------------

def test_a_zero_residual_is_the_baseline_controller_and_u_safe_moves_the_swarm_forward():
    env = learning.SwarmEnv(PAPER, action="residual")
    env.reset()
    for _ in range(200):
        env.step(np.zeros((25, 2)))
    sim = tubeswarm.Simulation(tubeswarm.load_scene(PAPER, set={"controller.type": "baseline"}))
    sim.step(200)
    assert np.allclose(env.sim.positions, sim.positions, rtol=0, atol=1e-9)
    sim.close()

    env = learning.SwarmEnv(PAPER, action="velocity")
    obs, info = env.reset()
    l0 = env.sim.l.copy()
    for _ in range(200):
        obs, reward, terminated, truncated, info = env.step(info["u_safe"])
    advance = env.sim.l - l0
    assert np.all(advance > 2.0) and np.mean(advance) > 3.0  # 2 s at up to k1 = 2 m/s
    # zero commands hold the swarm still
    env.reset()
    l0 = env.sim.l.copy()
    for _ in range(20):
        env.step(np.zeros((25, 2)))
    assert np.allclose(env.sim.l, l0)
    env.close()


def test_the_tube_frame_puts_u1_along_x_and_commands_along_the_tangent(tmp_path):
    path = straight_scene(tmp_path, [(2, 0)])
    env = learning.SwarmEnv(path, frame="tube", action="velocity")
    obs, info = env.reset()
    col = {c: i for i, c in enumerate(env.observation_columns)}
    assert obs[0, col["u_safe_x"]] > 0.5 and abs(obs[0, col["u_safe_y"]]) < 1e-6  # u1 = k1 t_c, alone
    y0 = env.sim.positions[0, 1]
    for _ in range(10):
        env.step(np.array([[0.0, 1.0]]))  # towards the upper wall (+n_c = +y here)
    assert env.sim.positions[0, 1] == pytest.approx(y0 + 0.2, abs=1e-6)
    env.close()


def test_tube_frame_actions_and_vectors_turn_with_each_robots_tangent():
    env = learning.SwarmEnv(PAPER, set=SHORT, frame="tube")
    obs, _ = env.reset()
    col = {c: i for i, c in enumerate(env.observation_columns)}
    tangent = obs[:, [col["tangent_x"], col["tangent_y"]]].astype(np.float64)
    assert np.ptp(tangent[:, 1]) > 0.01  # the curve at x = 2 slopes: the frames differ from the world's
    obs, *_ = env.step(np.tile([1.0, 0.0], (25, 1)))  # 1 m/s along each robot's own t_c
    assert not env.sim.filtered.any()
    assert np.allclose(env.sim.velocities, tangent, atol=1e-9)
    assert np.allclose(obs[:, [col["vx"], col["vy"]]], [1, 0], atol=1e-3)  # the velocity back in the tube frame
    world = learning.SwarmEnv(PAPER, set=SHORT)
    obs_w, _ = world.reset()
    obs_w, *_ = world.step(env.sim.velocities.copy())
    assert np.allclose(world.sim.positions, env.sim.positions, atol=1e-12)
    assert np.allclose(obs_w[:, [col["vx"], col["vy"]]], tangent, atol=1e-6)
    env.close()
    world.close()


def test_bad_actions_and_steps_past_the_end_are_refused():
    env = learning.SwarmEnv(PAPER, set=SHORT, max_steps=3)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros((25, 2)))
    env.reset()
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((24, 2)))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full((25, 2), np.nan))
    results = [env.step(np.zeros((25, 2)))[3] for _ in range(3)]
    assert results == [False, False, True]  # truncated at max_steps
    with pytest.raises(RuntimeError, match="over"):
        env.step(np.zeros((25, 2)))
    with pytest.raises(ValueError):
        learning.SwarmEnv(PAPER, action="torque")
    env.close()


# --- locality --------------------------------------------------------------------------------------------

def test_observations_are_local_and_the_neighbour_count_respects_the_radius(tmp_path):
    near = straight_scene(tmp_path, [(1, 0), (1.5, 0), (4, 0)], name="near")
    far = straight_scene(tmp_path, [(1, 0), (1.5, 0), (8, 0)], name="far")  # robot 2 moved away
    a, b = learning.SwarmEnv(near, action="residual"), learning.SwarmEnv(far, action="residual")
    assert a.radius == pytest.approx(0.6)  # r_s + r_a
    col = {c: i for i, c in enumerate(a.observation_columns)}
    masks = [col[f"n{k}_mask"] for k in range(6)]
    obs_a, _ = a.reset()
    obs_b, _ = b.reset()
    assert list(obs_a[:, masks].sum(1)) == [1, 1, 0]
    for step in range(15):
        assert np.array_equal(obs_a[:2], obs_b[:2]), step  # robots 0 and 1 see the same, wherever 2 is
        assert not np.array_equal(obs_a[2], obs_b[2])
        p = a.sim.positions
        d = np.linalg.norm(p[:, None] - p[None], axis=-1) + np.diag([np.inf] * 3)
        assert list(obs_a[:, masks].sum(1)) == list((d < a.radius).sum(1)), step
        slots = obs_a[:, :30].reshape(3, 6, 5)
        assert np.all(slots[slots[..., 4] == 0] == 0)  # a missing neighbour is five zeros
        if d[0, 1] < a.radius:
            assert obs_a[0, col["n0_dx"]] == pytest.approx(p[1, 0] - p[0, 0], abs=1e-6)
        obs_a, *_ = a.step(np.zeros((3, 2)))
        obs_b, *_ = b.step(np.zeros((3, 2)))
    wide_a = learning.SwarmEnv(near, radius=5)
    wide_b = learning.SwarmEnv(far, radius=5)
    assert list(wide_a.reset()[0][:, masks].sum(1)) == [2, 2, 2]
    assert list(wide_b.reset()[0][:, masks].sum(1)) == [1, 1, 0]
    one = learning.SwarmEnv(near, radius=5, neighbours=1)
    o = one.reset()[0]
    assert o[0, 0] == pytest.approx(0.5) and o[2, 0] == pytest.approx(-2.5)  # the nearest only
    for env in (a, b, wide_a, wide_b, one):
        env.close()


@pytest.mark.parametrize("method", ["kdtree", "numpy"])
@pytest.mark.parametrize("cloud", ["square", "strip along y", "three"])
def test_neighbour_search_matches_a_plain_loop(method, cloud):
    rng = np.random.default_rng(2)
    points = {"square": rng.uniform(0, 10, (300, 2)),
              "strip along y": rng.uniform(0, 1, (400, 2)) * [2, 40],
              "three": np.array([[0, 0], [0.3, 0], [5, 5]])}[cloud]
    k, radius = 5, 0.5
    got = learning.neighbour_indices(points, k, radius, method)
    assert got.shape == (len(points), k)
    counts = []
    for i in range(len(points)):  # the reference, a loop (test only)
        d = np.linalg.norm(points - points[i], axis=1)
        d[i] = np.inf
        order = [j for j in np.argsort(d, kind="stable") if d[j] < radius][:k]
        assert list(got[i][got[i] >= 0]) == order, i
        assert np.all(got[i][len(order):] == -1)
        counts.append(len(order))
    assert 0 in counts and max(counts) >= (1 if cloud == "three" else k)  # both ends are exercised


def test_the_numpy_search_gives_the_kdtree_observations():
    # jittered: a grid has ties, which the two searches may order differently
    envs = [learning.SwarmEnv(PAPER, set=SHORT, radius=3, jitter=0.05, neighbour_search=m) for m in ("kdtree", "numpy")]
    obs = [env.reset()[0] for env in envs]
    assert np.array_equal(obs[0], obs[1]) and obs[0][:, 4].sum() == 25
    for env in envs:
        env.close()


def test_robots_out_of_the_tube_have_zero_rows_and_are_not_neighbours(tmp_path):
    path = straight_scene(tmp_path, [(11.7, 0), (11.3, 0.1), (2, 0)], name="exiting")
    env = learning.SwarmEnv(path, action="velocity", radius=20)
    obs, info = env.reset()
    while info["in_tube"][0]:
        obs, reward, terminated, truncated, info = env.step(np.array([[3.0, 0], [0, 0], [0, 0]]))
    assert np.all(obs[0] == 0) and not info["in_tube"][0] and info["in_tube"][1:].all()
    assert list(info["exited"]) == [0] and reward == pytest.approx(1.0 - 0.01 * info["breaches"])
    mask = obs[:, 4::5][:, :6]
    assert list(mask.sum(1)) == [0, 1, 1]
    env.close()


# --- the parallel env ------------------------------------------------------------------------------------

def test_parallel_agents_shrink_as_robots_exit_and_exits_are_terminations(tmp_path):
    path = straight_scene(tmp_path, [(3.5, 0), (2.5, 0.6), (1.5, -0.6), (0.5, 0)], name="short", length=4,
                          duration=6)
    env = learning.ParallelSwarmEnv(path, action="residual")
    observations, infos = env.reset(seed=1)
    assert env.agents == ["robot_0", "robot_1", "robot_2", "robot_3"]
    gone, history, total = set(), [], {}
    while env.agents:
        live = list(env.agents)
        observations, rewards, terminations, truncations, infos = env.step({a: np.zeros(2) for a in live})
        for d in (observations, rewards, terminations, truncations, infos):
            assert list(d) == live  # keyed by the agents at the step's start
        for a in live:
            total[a] = total.get(a, 0) + rewards[a]
            assert terminations[a] == infos[a]["exited"] == (a not in env.agents)
            if terminations[a]:
                assert not truncations[a] and not np.any(observations[a])
                assert rewards[a] == pytest.approx(1.0)
                gone.add(a)
        assert not gone & set(env.agents)
        history.append(len(env.agents))
    assert history == sorted(history, reverse=True) and len(set(history)) > 2  # several exit steps
    assert gone == set(env.possible_agents) and env.info["exited_total"] == 4
    assert total == pytest.approx(dict.fromkeys(env.possible_agents, 1.0))
    with pytest.raises(RuntimeError):
        env.step({})
    env.close()


def test_parallel_truncation_ends_every_agent():
    env = learning.ParallelSwarmEnv(PAPER, set=SHORT, max_steps=4)
    env.reset()
    for k in range(4):
        _, _, terminations, truncations, _ = env.step({})
        assert not any(terminations.values())
        assert all(truncations.values()) == (k == 3)
    assert env.agents == []
    env.close()


# --- rewards ---------------------------------------------------------------------------------------------

INFO_KEYS = {"t", "step", "seed", "exits", "exited", "exited_total", "contacts", "contacts_robot_robot",
             "contacts_robot_wall", "contacts_per_robot", "contact_events", "breaches", "breaching", "in_tube",
             "u_safe"}


def test_a_reward_callable_gets_the_env_and_the_documented_info():
    calls = []

    def reward(env, info):
        calls.append((env, dict(info)))
        return 0.5 * info["step"]

    env = learning.SwarmEnv(PAPER, set=SHORT, reward=reward)
    _, info0 = env.reset()
    assert set(info0) == INFO_KEYS
    rewards = [env.step(np.zeros((25, 2)))[1] for _ in range(3)]
    assert rewards == [0.5, 1.0, 1.5] and len(calls) == 3
    assert all(e is env and set(i) == INFO_KEYS for e, i in calls)
    assert [i["t"] for _, i in calls] == pytest.approx([0.01, 0.02, 0.03])
    env.close()

    penv = learning.ParallelSwarmEnv(PAPER, set=SHORT, reward=lambda env, info: np.arange(25) + info["step"])
    penv.reset()
    _, rewards, *_ = penv.step({})
    assert rewards["robot_0"] == 1 and rewards["robot_24"] == 25 and set(penv.info) == INFO_KEYS
    penv.close()


def test_the_default_rewards_count_contacts_and_breaches():
    # No safety filter, every robot driven at the lower wall: walls and neighbours are hit.
    scene = {"simulation.duration": 3, "safety.filter": "none"}
    push = np.tile([0.0, -3.0], (25, 1))
    env = learning.SwarmEnv(PAPER, set=scene)
    penv = learning.ParallelSwarmEnv(PAPER, set=scene)
    env.reset()
    penv.reset()
    seen = {"rr": 0, "rw": 0, "breaches": 0}
    for _ in range(120):
        _, reward, _, _, info = env.step(push)
        _, rewards, _, _, _ = penv.step(dict(zip(penv.agents, push)))
        assert reward == pytest.approx(info["exits"] - info["contacts"] - 0.01 * info["breaches"])
        assert info["contacts"] == len(info["contact_events"])
        assert info["contacts"] == info["contacts_robot_robot"] + info["contacts_robot_wall"]
        assert info["contacts_per_robot"].sum() == 2 * info["contacts_robot_robot"] + info["contacts_robot_wall"]
        expected = -info["contacts_per_robot"] - 0.01 * info["breaching"]
        assert np.allclose([rewards[f"robot_{i}"] for i in range(25)], expected)
        seen["rr"] += info["contacts_robot_robot"]
        seen["rw"] += info["contacts_robot_wall"]
        seen["breaches"] += info["breaches"]
    assert seen["rr"] > 0 and seen["rw"] > 0 and seen["breaches"] > 0
    assert seen["rr"] == env.sim.contacts_robot_robot and seen["rw"] == env.sim.contacts_robot_wall
    env.close()
    penv.close()


# --- the step rate ---------------------------------------------------------------------------------------

def test_the_step_rates_are_measured_and_printed(capsys):
    out = io.StringIO()
    rates = learning.bench(PAPER, steps=300, out=out)
    text = out.getvalue()
    with capsys.disabled():
        print("\n" + text)
    assert len(rates) == 6 and all(r > 0 for r in rates.values())
    assert text.count("steps/s") == 6


def test_arrivals_and_laps_keep_an_episode_going_count_every_exit_and_join_the_agents(tmp_path):
    # 2 robots/s into a 10 m tube, recycled: nobody in the tube at first, then arrivals, then laps.
    scene = tmp_path / "fed.yaml"
    scene.write_text("tube:\n  curve:\n    - line: {from: [0, 0], to: [10, 0]}\n  radius: 3\n"
                     "robots:\n  inflow: {rate: 2}\n  recycle: true\nsimulation: {duration: 30}\n")
    env = learning.SwarmEnv(str(scene), action="residual")
    env.reset(seed=1)
    exits = 0
    for k in range(1500):
        _, _, terminated, truncated, info = env.step(np.zeros((env.n, 2)))
        assert not terminated, f"step {k}: an empty tube waiting for arrivals is not the episode's end"
        exits += info["exits"]
        if truncated:
            break
    assert exits == env.sim.exited_count > 10, "every exit counted, laps included"
    assert env.sim.laps.max() >= 2

    par = learning.ParallelSwarmEnv(str(scene), action="residual")
    observations, _ = par.reset(seed=1)
    assert par.agents == [] and observations == {}
    seen = set()
    for _ in range(1000):  # 10 s: 20 arrivals, the first back for a second lap
        observations, rewards, terminations, truncations, infos = par.step({})
        seen.update(par.agents)
        assert set(observations) <= set(par.possible_agents)
    assert len(seen) >= 15, "arrivals become agents"
