"""A learning interface over the simulation, in the Gymnasium and PettingZoo styles (docs/python.md).

    from tubeswarm.learning import SwarmEnv, ParallelSwarmEnv
    env = SwarmEnv("scenes/paper_narrow.yaml", action="residual", jitter=0.05)
    obs, info = env.reset(seed=3)                  # obs: N x D float32, a row per robot
    obs, reward, terminated, truncated, info = env.step(np.zeros((env.n, 2)))

SwarmEnv is one agent that commands the whole swarm (an N x 2 action); ParallelSwarmEnv is the PettingZoo
parallel API, an agent per robot ("robot_0", ...). Both step the same C++ simulation as `tubeswarm run`:
the scene's robot model, perturbations, safety filter (on by default: it replaces unsafe commands) and Box2D
physics apply to the actions, which are velocity commands of each robot's controlled point, held to v_max.

Actions (`action=`):
  "velocity"  the command itself;
  "residual"  added to u_safe = u123 = u1 + u2 + u3 (model.md section 5), computed at the step's own
              positions: a zero residual is the paper's baseline controller w_i = sat(u123, v_max).
`frame="world"` (default): actions and the observation's vectors in world coordinates; `frame="tube"`: in
each robot's own (t_c, n_c) frame, the tangent and normal of its cross-section (x along the tube, y towards
the upper wall). Rows of robots out of the tube are ignored.

Observations: a row of D = 5 K + 11 float32 values per robot (K = `neighbours`), its local view only; the
names are `env.observation_columns`:
  for each of its K nearest neighbours within `radius` (nearest first; Euclidean, robots in the tube only):
    dx, dy (p_j - p_i), dvx, dvy (v_j - v_i), mask (1; a missing neighbour is a row of five zeros);
  l / L, lambda; d_upper = r_u(l) - lambda, d_lower = r_d(l) + lambda (the distances to the walls along the
  cross-section, scene.widths); d_wall (the Euclidean distance to the nearest wall, sim.wall_distances,
  capped at a few r_s; min(d_upper, d_lower) on a build without it); tangent_x, tangent_y (t_c in world
  coordinates, whatever the frame); vx, vy (the robot's velocity, the command after the safety filter);
  u_safe_x, u_safe_y (u123 where the robots are now: what the next step's controller is given, read with
  Simulation.controller_input). Rows of robots out of the tube are zero; info["in_tube"] says which.
  `radius` defaults to r_s + r_a, the range of the avoidance term u2.

Seeds: reset(seed=S) loads the scene with simulation.seed = S. The seed moves `random` placements without
a seed of their own, and draws the perturbations (noise, dropout); a grid or a list of positions does not
move with it (the paper's scene is one grid: every seed gives the same run) unless it has a `jitter:`.
SwarmEnv(..., jitter=J) gives every placement block without one `robots.placement.K.jitter = J` (as sweeps
do, docs/sweeps.md: each robot moved by up to J metres, drawn from the seed), so that seeds differ. reset()
without a seed takes the scene's own seed the first time and the last seed + 1 after. Reseeding loads the
scene file again (a Scene given keeps its file and overrides: scene.source, scene.overrides), with
reset(options={"set": {...}}) adding overrides for that episode.

Episodes: terminated when every robot has left through C(L) (never in a closed tube, nor while ids wait to
arrive or to be recycled: robots.inflow, docs/traffic.md); truncated when the scene's duration or `max_steps`
is reached. A new Simulation each reset (`env.sim`, with all its views).

Rewards: `reward=None` is the default reward, per step
    exit_reward * exits - contact_penalty * (new Box2D contacts) - breach_penalty * (robots breaching)
(exits: robots that left this step; new contacts: contact begins this step, robot-robot and robot-wall;
breaching: robots inside the safety envelope this step), with exit_reward = 1, contact_penalty = 1,
breach_penalty = 0.01 unless given. ParallelSwarmEnv's per robot: exit_reward on its exit, minus
contact_penalty per contact it is part of, minus breach_penalty if it breaches. `reward=callable(env,
info)` replaces it: a float for SwarmEnv; for ParallelSwarmEnv a dict by agent or N values by robot index.
`info` (both envs; ParallelSwarmEnv's is `env.info`) holds:
    t, step, seed; exits (int), exited (indices that left this step), exited_total; contacts,
    contacts_robot_robot, contacts_robot_wall (begins this step), contacts_per_robot (N ints: begins this
    step each robot is part of), contact_events (this step's begin events, sim.contacts' rows); breaches
    (int), breaching (N bools, robots in the tube only); in_tube (N bools, after the step); u_safe (N x 2,
    in the env's frame, zero out of the tube).

Spaces are gymnasium.spaces.Box and SwarmEnv a gymnasium.Env when gymnasium is importable (ParallelSwarmEnv
a pettingzoo.ParallelEnv when pettingzoo is); otherwise `Box` below (shape, low, high, dtype, sample(),
contains(), seed()). Neither is a dependency.

Everything per step is vectorised with numpy (neighbours by scipy.spatial.cKDTree when scipy imports,
else by a numpy sweep along x or y, `neighbour_search="numpy"`); ParallelSwarmEnv's dicts are made with
zip. `python -m tubeswarm.learning --bench` prints the step rates (bench()).
"""
import argparse
import atexit
import importlib
import os
import sys
import time
import weakref

import numpy as np

from .scene import load_scene
from .simulation import Simulation

__all__ = ["Box", "ParallelSwarmEnv", "SwarmEnv", "bench", "step_rate"]


def _optional(name):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


# Looked up when this module is imported (importlib.reload(tubeswarm.learning) looks again).
_gymnasium = _optional("gymnasium")
_pettingzoo = _optional("pettingzoo")
try:
    from scipy.spatial import cKDTree as _cKDTree
except ImportError:  # pragma: no cover - scipy is there on this project's machines
    _cKDTree = None

_EnvBase = _gymnasium.Env if _gymnasium is not None else object
_ParallelBase = getattr(_pettingzoo, "ParallelEnv", object) if _pettingzoo is not None else object


class Box:
    """A box of R^shape, low <= x <= high, as gymnasium.spaces.Box has it: shape, low, high, dtype,
    sample() (uniform where bounded, normal where not), contains(x), seed(seed)."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.shape = tuple(int(s) for s in shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, self.dtype), self.shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        bounded = np.isfinite(low) & np.isfinite(high)
        x = self._rng.normal(size=self.shape)
        x = np.where(bounded, self._rng.uniform(np.where(bounded, low, 0), np.where(bounded, high, 1)), x)
        x = np.where(np.isfinite(low) & ~np.isfinite(high), low + self._rng.exponential(size=self.shape), x)
        x = np.where(~np.isfinite(low) & np.isfinite(high), high - self._rng.exponential(size=self.shape), x)
        return x.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return bool(x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                    and np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))


def _box(low, high, shape, dtype):
    if _gymnasium is not None:
        return _gymnasium.spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    return Box(low, high, shape, dtype)


# --- neighbours ------------------------------------------------------------------------------------------

def neighbour_indices(points, k, radius, method="auto"):
    """The k nearest other points within `radius` of each of the m points (m x 2): an m x k int array of
    row indices, nearest first, -1 where there are fewer. method "kdtree" (scipy), "numpy" (a sweep along
    the axis of widest spread, in chunks of rows) or "auto" (the tree when scipy imports)."""
    points = np.asarray(points, dtype=np.float64)
    m = len(points)
    out = np.full((m, k), -1, dtype=np.int64)
    if k == 0 or m < 2:
        return out
    if method == "auto":
        method = "kdtree" if _cKDTree is not None else "numpy"
    rows = np.arange(m)
    if method == "kdtree":
        kk = min(k + 1, m)
        dist, idx = _cKDTree(points).query(points, k=kk, distance_upper_bound=radius)
        dist, idx = dist.reshape(m, kk), idx.reshape(m, kk)
        ok = (idx < m) & (idx != rows[:, None]) & (dist < radius)
    elif method == "numpy":
        # A sweep along the axis of widest spread: the candidates of each point are the contiguous run of
        # points within +-radius of it along that axis, taken for chunks of rows at once.
        axis = int(np.ptp(points[:, 1]) > np.ptp(points[:, 0]))
        order = np.argsort(points[:, axis], kind="stable")
        sorted_points = points[order]
        key = sorted_points[:, axis]
        lo = np.searchsorted(key, key - radius, side="left")
        hi = np.searchsorted(key, key + radius, side="right")
        width = int((hi - lo).max())
        kk = min(k, m - 1)
        idx = np.empty((m, kk), dtype=np.int64)
        dist = np.empty((m, kk))
        r2 = float(radius) ** 2
        chunk = max(1, (1 << 20) // max(width, 1))
        for s in range(0, m, chunk):  # m / chunk iterations, not one per robot
            e = min(m, s + chunk)
            cand = lo[s:e, None] + np.arange(width)
            inside = cand < hi[s:e, None]
            cand = np.minimum(cand, m - 1)
            d2 = ((sorted_points[cand] - sorted_points[s:e, None, :]) ** 2).sum(-1)
            d2[~inside | (cand == np.arange(s, e)[:, None]) | (d2 >= r2)] = np.inf
            if width < kk:  # fewer candidates than k: pad
                d2 = np.concatenate([d2, np.full((e - s, kk - width), np.inf)], axis=1)
                cand = np.concatenate([cand, np.zeros((e - s, kk - width), dtype=cand.dtype)], axis=1)
            part = np.argpartition(d2, kk - 1, axis=1)[:, :kk] if kk < d2.shape[1] else np.argsort(d2, axis=1)
            pd = np.take_along_axis(d2, part, 1)
            by_distance = np.argsort(pd, axis=1, kind="stable")
            rows_sorted = order[s:e]
            idx[rows_sorted] = order[np.take_along_axis(np.take_along_axis(cand, part, 1), by_distance, 1)]
            dist[rows_sorted] = np.take_along_axis(pd, by_distance, 1)
        ok = np.isfinite(dist)
    else:
        raise ValueError(f"neighbour search {method!r}: expected 'auto', 'kdtree' or 'numpy'")
    order = np.argsort(~ok, axis=1, kind="stable")[:, :k]  # the valid ones first, in distance order
    sel, sel_ok = idx[rows[:, None], order], ok[rows[:, None], order]
    out[:, :sel.shape[1]] = np.where(sel_ok, sel, -1)
    return out


# --- the shared core -------------------------------------------------------------------------------------

def _close_all():
    """Simulations with a Python controller must go before the interpreter finalises (their controller is
    freed with the GIL): every env's simulation is closed and dropped at exit."""
    for core in list(_CORES):
        core.close()


try:
    _CORES  # kept, and registered once, over importlib.reload
except NameError:
    _CORES = weakref.WeakSet()
    atexit.register(lambda: _close_all())


def _inputs(sim):
    """Simulation.controller_input() without density, as plain arrays."""
    state = sim.controller_input(density=False)
    return {"id": np.array(state.id, dtype=np.int64), "tangent": np.array(state.tangent),
            "normal": np.array(state.normal), "u_safe": np.array(state.u_safe), "config": dict(state.config)}


class _Controller:
    """The simulation's controller: the env's action, through a weak reference (no cycle env-sim-env)."""

    needs_density = False

    def __init__(self, core):
        self._core = weakref.ref(core)

    def __call__(self, state):
        return self._core()._control(state)


class _Core:
    """What both envs share: the scene, the simulation, the action, the observation, the step's events."""

    ACTIONS = ("velocity", "residual")
    FRAMES = ("world", "tube")

    def __init__(self, scene, set=None, jitter=None, neighbours=6, radius=None, action="velocity",
                 frame="world", max_steps=None, density=False, neighbour_search="auto"):
        if action not in self.ACTIONS:
            raise ValueError(f"action {action!r}: expected 'velocity' or 'residual'")
        if frame not in self.FRAMES:
            raise ValueError(f"frame {frame!r}: expected 'world' or 'tube'")
        if int(neighbours) != neighbours or neighbours < 0:
            raise ValueError(f"neighbours {neighbours!r}: expected a whole number >= 0")
        if max_steps is not None and (int(max_steps) != max_steps or max_steps < 1):
            raise ValueError(f"max_steps {max_steps!r}: expected a whole number >= 1 or None")
        if neighbour_search not in ("auto", "kdtree", "numpy"):
            raise ValueError(f"neighbour_search {neighbour_search!r}: expected 'auto', 'kdtree' or 'numpy'")
        self.action_mode, self.frame, self.k = action, frame, int(neighbours)
        self.max_steps = None if max_steps is None else int(max_steps)
        self.density, self.neighbour_search = bool(density), neighbour_search
        if isinstance(scene, (str, os.PathLike)):
            self.path, self.fixed = os.fspath(scene), None
            self.overrides = dict(set or {})
        else:
            if set or jitter is not None:
                raise ValueError("set= and jitter= apply to a scene given as a path: SwarmEnv(path, set={...})")
            # A Scene keeps its file and overrides: reset(seed) loads it again with that seed.
            self.path, self.fixed = scene.source, scene
            self.overrides = dict(text.split("=", 1) for text in scene.overrides)
        self.jitter = None if jitter is None else float(jitter)
        self._jitter_fields = None
        self.scene = self._load(None, None)
        probe = self._probe(self.scene)
        self.scene_seed = int(probe["config"]["seed"])
        self.avoidance_radius = float(probe["config"]["avoidance_radius"])
        self.n = self.scene.robot_count
        self.radius = float(radius) if radius is not None else self.scene.safety_radius + self.avoidance_radius
        if not self.radius > 0:
            raise ValueError(f"radius {radius!r}: expected a distance > 0")
        self.columns = [f"n{j}_{c}" for j in range(self.k) for c in ("dx", "dy", "dvx", "dvy", "mask")] + [
            "l_over_L", "lambda", "d_upper", "d_lower", "d_wall", "tangent_x", "tangent_y", "vx", "vy",
            "u_safe_x", "u_safe_y"]
        self.dim = len(self.columns)
        self.sim, self.seed, self.steps, self.over = None, None, 0, True
        self._action = np.zeros((self.n, 2))
        self._tangent = np.zeros((self.n, 2))
        self._normal = np.zeros((self.n, 2))
        self._u_safe = np.zeros((self.n, 2))
        self._controller = _Controller(self)
        _CORES.add(self)

    # scenes
    def _load(self, seed, extra):
        if self.fixed is not None and seed in (None, getattr(self, "scene_seed", None)) and not extra:
            return self.fixed  # the Scene given, as it is
        over = dict(self.overrides)
        if self.jitter is not None:
            blocks = (self.fixed or getattr(self, "scene", None) or load_scene(self.path, set=over)).placement_blocks
            for k in range(blocks):
                over.setdefault(f"robots.placement.{k}.jitter", self.jitter)
        over.update(extra or {})
        if seed is not None:
            over["simulation.seed"] = int(seed)
        return load_scene(self.path, set=over)

    def _probe(self, scene):
        """The controller's inputs at t = 0 and its config, from a simulation that takes no step."""
        probe = Simulation(scene, controller=lambda state: np.zeros((state.count, 2)), density=False)
        try:
            return _inputs(probe)
        finally:
            probe.close()

    # episodes
    def reset(self, seed=None, options=None):
        options = dict(options or {})
        extra = options.pop("set", None)
        if options:
            raise ValueError(f"reset options {sorted(options)}: only 'set' is known")
        if seed is None and self.seed is not None and self.path is not None:
            seed = self.seed + 1
        scene = self._load(seed, extra)
        if scene.robot_count != self.n:
            raise ValueError(f"the episode's scene has {scene.robot_count} robots, the env {self.n}")
        self.close()
        self.scene = scene
        for a in (self._action, self._tangent, self._normal, self._u_safe):
            a[:] = 0
        self.sim = Simulation(scene, controller=self._controller, density=self.density)
        self.seed = int(self._refresh()["config"]["seed"])
        self.steps, self.over = 0, False
        self._widths = getattr(scene, "widths", None)
        in_tube = self.sim.in_tube.copy()
        zero = np.zeros(self.n, dtype=np.int64)
        info = self._info(exited=np.zeros(0, dtype=np.int64), per_robot=zero, rr=0, rw=0,
                          events=self.sim.contacts, breaching=np.zeros(self.n, bool), in_tube=in_tube)
        return self.observe(in_tube), info

    def _refresh(self):
        """The frames and u_safe of the robots where they are now (what the next step's controller is given)."""
        inputs = _inputs(self.sim)
        ids = inputs["id"]
        self._tangent[ids], self._normal[ids], self._u_safe[ids] = inputs["tangent"], inputs["normal"], inputs["u_safe"]
        return inputs

    def _control(self, state):
        ids = np.asarray(state.id)
        tangent, normal, u_safe = np.asarray(state.tangent), np.asarray(state.normal), np.asarray(state.u_safe)
        a = self._action[ids]
        if self.frame == "tube":
            a = a[:, :1] * tangent + a[:, 1:] * normal
        if self.action_mode == "residual":
            a = a + u_safe
        return np.ascontiguousarray(a, dtype=np.float64)

    def advance(self, action):
        """One step under `action` (N x 2); returns (obs, info, terminated, truncated)."""
        if self.sim is None:
            raise RuntimeError("reset() first")
        if self.over:
            raise RuntimeError("the episode is over (terminated or truncated): reset() first")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (self.n, 2):
            raise ValueError(f"an action of shape {a.shape}: expected ({self.n}, 2), a command per robot")
        before = self.sim.in_tube.copy()
        laps = self.sim.laps.copy()  # exits counted by laps: a recycled robot may leave and re-enter in one step
        if not np.all(np.isfinite(a[before])):
            raise ValueError("the action is not finite for a robot in the tube")
        self._action[:] = a
        if self.sim.step(1) != 1:
            self.over = True
            raise RuntimeError("the simulation is at its end: reset() first")
        self.steps += 1
        self._refresh()
        in_tube = self.sim.in_tube.copy()
        exited = np.flatnonzero(self.sim.laps > laps)
        events = self.sim.contacts
        begins = events[events["event"] == b"begin"]
        rr = int(np.count_nonzero(begins["kind"] == b"robot_robot"))
        per_robot = np.bincount(begins["robot"], minlength=self.n)[:self.n]
        other = begins["other"][begins["other"] >= 0]
        per_robot = per_robot + np.bincount(other, minlength=self.n)[:self.n]
        breaching = self.sim.breaching & before
        info = self._info(exited, per_robot.astype(np.int64), rr, len(begins) - rr, begins, breaching, in_tube)
        # With arrivals (robots.inflow, recycle) ids still waiting keep the episode going: to the duration.
        terminated = (not self.scene.tube_closed) and not in_tube.any() and not self.sim.waiting.any()
        truncated = not terminated and (self.sim.done or (self.max_steps is not None and self.steps >= self.max_steps))
        self.over = terminated or truncated
        return self.observe(in_tube), info, terminated, truncated

    def _info(self, exited, per_robot, rr, rw, events, breaching, in_tube):
        return {"t": self.sim.t, "step": self.sim.steps, "seed": self.seed,
                "exits": len(exited), "exited": exited, "exited_total": self.sim.exited_count,
                "contacts": rr + rw, "contacts_robot_robot": rr, "contacts_robot_wall": rw,
                "contacts_per_robot": per_robot, "contact_events": events,
                "breaches": int(np.count_nonzero(breaching)), "breaching": breaching,
                "in_tube": in_tube, "u_safe": self._in_frame(self._u_safe) * in_tube[:, None]}

    def _in_frame(self, v):
        """N x 2 vectors in the env's frame (each robot's own (t_c, n_c) under frame="tube")."""
        if self.frame == "world":
            return v.copy()
        return np.stack([(v * self._tangent).sum(-1), (v * self._normal).sum(-1)], axis=-1)

    def observe(self, in_tube):
        """The N x D observation (docs at the top), rows out of the tube zero."""
        obs = np.zeros((self.n, self.dim), dtype=np.float32)
        act = np.flatnonzero(in_tube)
        m = len(act)
        if m == 0:
            return obs
        sim = self.sim
        p, v = sim.positions[act], sim.velocities[act]
        tangent, normal = self._tangent[act], self._normal[act]
        k, c = self.k, 5 * self.k
        out = np.zeros((m, self.dim))
        if k:
            idx = neighbour_indices(p, k, self.radius, self.neighbour_search)
            valid = idx >= 0
            j = np.where(valid, idx, 0)
            blk = out[:, :c].reshape(m, k, 5)
            dp, dv = p[j] - p[:, None, :], v[j] - v[:, None, :]  # m x k x 2
            if self.frame == "tube":
                t, n = tangent[:, None, :], normal[:, None, :]
                dp = np.stack([(dp * t).sum(-1), (dp * n).sum(-1)], axis=-1)
                dv = np.stack([(dv * t).sum(-1), (dv * n).sum(-1)], axis=-1)
            blk[..., 0:2], blk[..., 2:4], blk[..., 4] = dp, dv, valid
            blk[~valid] = 0
        l, lam = sim.l[act], sim.lambda_[act]
        out[:, c], out[:, c + 1] = l / self.scene.tube_length, lam
        if self._widths is not None:
            r_u, r_d = self._widths(l)
            out[:, c + 2], out[:, c + 3] = np.asarray(r_u) - lam, np.asarray(r_d) + lam
        # (a build without scene.widths: d_upper = d_lower = 0)
        walls = getattr(sim, "wall_distances", None)
        out[:, c + 4] = walls[act] if walls is not None else np.minimum(out[:, c + 2], out[:, c + 3])
        if self.frame == "tube":
            v = np.stack([(v * tangent).sum(-1), (v * normal).sum(-1)], axis=-1)
        out[:, c + 5:c + 7], out[:, c + 7:c + 9] = tangent, v
        out[:, c + 9:c + 11] = self._in_frame(self._u_safe)[act]
        obs[act] = out
        return obs

    def close(self):
        if self.sim is not None:
            self.sim.close()
            self.sim = None  # freed now (its controller must go while the interpreter runs)


def _core_options(kw):
    known = {"set", "jitter", "frame", "density", "neighbour_search"}
    unknown = set(kw) - known
    if unknown:
        raise TypeError(f"unexpected keyword arguments {sorted(unknown)}")
    return kw


class SwarmEnv(_EnvBase):
    """SwarmEnv(scene, reward=None, max_steps=None, neighbours=6, radius=None, action="velocity", *,
    set=None, jitter=None, frame="world", exit_reward=1, contact_penalty=1, breach_penalty=0.01,
    density=False, neighbour_search="auto"): the whole swarm as one Gymnasium-style agent. reset(seed,
    options) -> (obs, info); step(action N x 2) -> (obs, reward, terminated, truncated, info). The
    module's docstring says what each part is. `density=True` makes the simulation estimate rho_hat
    (sim.rho_hat) for a reward that reads it; the observation does not."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, scene, reward=None, max_steps=None, neighbours=6, radius=None, action="velocity", *,
                 exit_reward=1.0, contact_penalty=1.0, breach_penalty=0.01, **kw):
        self._core = _Core(scene, neighbours=neighbours, radius=radius, action=action, max_steps=max_steps,
                           **_core_options(kw))
        if reward is not None and not callable(reward):
            raise TypeError("reward: expected None or a callable reward(env, info) -> float")
        self.reward_fn = reward
        self.exit_reward, self.contact_penalty, self.breach_penalty = exit_reward, contact_penalty, breach_penalty
        c = self._core
        self.observation_space = _box(-np.inf, np.inf, (c.n, c.dim), np.float32)
        self.action_space = _box(-c.scene.v_max, c.scene.v_max, (c.n, 2), np.float32)
        self.info = None

    n = property(lambda self: self._core.n, doc="the robot count N")
    sim = property(lambda self: self._core.sim, doc="this episode's Simulation (None before reset)")
    scene = property(lambda self: self._core.scene, doc="this episode's Scene")
    radius = property(lambda self: self._core.radius, doc="[m] the neighbour radius")
    observation_columns = property(lambda self: list(self._core.columns), doc="the D names of an observation row")
    seed_used = property(lambda self: self._core.seed, doc="this episode's simulation.seed")

    def reset(self, seed=None, options=None):
        if _gymnasium is not None and hasattr(super(), "reset"):
            super().reset(seed=seed)  # seeds self.np_random as gymnasium does
        obs, self.info = self._core.reset(seed, options)
        return obs, self.info

    def default_reward(self, info):
        return float(self.exit_reward * info["exits"] - self.contact_penalty * info["contacts"]
                     - self.breach_penalty * info["breaches"])

    def step(self, action):
        obs, info, terminated, truncated = self._core.advance(action)
        self.info = info
        reward = self.default_reward(info) if self.reward_fn is None else float(self.reward_fn(self, info))
        return obs, reward, terminated, truncated, info

    def render(self):
        return None

    def close(self):
        self._core.close()


class ParallelSwarmEnv(_ParallelBase):
    """ParallelSwarmEnv(scene, reward=None, max_steps=None, neighbours=6, radius=None, action="velocity",
    *, set=None, jitter=None, frame="world", exit_reward=1, contact_penalty=1, breach_penalty=0.01, ...):
    the PettingZoo parallel API, an agent "robot_I" per robot id. `agents` are those in the tube: a robot
    that exits is terminated at that step and is gone from `agents` after it, a robot that enters (an arrival,
    or a recycled robot's next lap: robots.inflow, docs/traffic.md) joins `agents`; at the duration or
    max_steps every agent left is truncated. Observations are SwarmEnv's rows (D,), actions (2,); an agent
    missing from step()'s dict gets a zero action (u_safe under action="residual"), and names of robots
    no longer in the tube are ignored. The step's info is `env.info` (SwarmEnv's); infos[agent] has
    exited, contacts and breaching."""

    metadata = {"name": "tubeswarm_parallel_v0", "render_modes": []}
    render_mode = None

    def __init__(self, scene, reward=None, max_steps=None, neighbours=6, radius=None, action="velocity", *,
                 exit_reward=1.0, contact_penalty=1.0, breach_penalty=0.01, **kw):
        self._core = _Core(scene, neighbours=neighbours, radius=radius, action=action, max_steps=max_steps,
                           **_core_options(kw))
        if reward is not None and not callable(reward):
            raise TypeError("reward: expected None or a callable reward(env, info)")
        self.reward_fn = reward
        self.exit_reward, self.contact_penalty, self.breach_penalty = exit_reward, contact_penalty, breach_penalty
        c = self._core
        self.possible_agents = [f"robot_{i}" for i in range(c.n)]
        self.agent_index = {a: i for i, a in enumerate(self.possible_agents)}
        self.agents = []
        self._live = np.zeros(0, dtype=np.int64)
        self._observation_space = _box(-np.inf, np.inf, (c.dim,), np.float32)
        self._action_space = _box(-c.scene.v_max, c.scene.v_max, (2,), np.float32)
        self.observation_spaces = dict.fromkeys(self.possible_agents, self._observation_space)
        self.action_spaces = dict.fromkeys(self.possible_agents, self._action_space)
        self.info = None

    n = SwarmEnv.n
    sim = SwarmEnv.sim
    scene = SwarmEnv.scene
    radius = SwarmEnv.radius
    observation_columns = SwarmEnv.observation_columns
    seed_used = SwarmEnv.seed_used
    num_agents = property(lambda self: len(self.agents))
    max_num_agents = property(lambda self: len(self.possible_agents))

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def _set_live(self, live):
        self._live = live
        names = self.possible_agents
        self.agents = [names[i] for i in live.tolist()]

    def reset(self, seed=None, options=None):
        obs, self.info = self._core.reset(seed, options)
        self._set_live(np.flatnonzero(self.info["in_tube"]))
        infos = {a: {} for a in self.agents}
        return dict(zip(self.agents, obs[self._live])), infos

    def default_rewards(self, info):
        """N per-robot rewards by robot index."""
        r = -self.contact_penalty * info["contacts_per_robot"] - self.breach_penalty * info["breaching"]
        r = r.astype(np.float64)
        r[info["exited"]] += self.exit_reward
        return r

    def step(self, actions):
        c = self._core
        a = np.zeros((c.n, 2))
        if actions:
            index = self.agent_index
            rows = np.fromiter((index[name] for name in actions), dtype=np.int64, count=len(actions))
            a[rows] = np.asarray(list(actions.values()), dtype=np.float64).reshape(len(rows), 2)
        live, agents = self._live, self.agents
        obs, info, _, truncated = c.advance(a)
        self.info = info
        if self.reward_fn is None:
            r = self.default_rewards(info)
            rewards = dict(zip(agents, r[live].tolist()))
        else:
            got = self.reward_fn(self, info)
            if isinstance(got, dict):
                rewards = {name: float(got.get(name, 0.0)) for name in agents}
            else:
                rewards = dict(zip(agents, np.asarray(got, dtype=np.float64).reshape(c.n)[live].tolist()))
        exited = np.isin(live, info["exited"])  # through C(L) this step (and perhaps back in, recycled)
        terminations = dict(zip(agents, exited.tolist()))
        truncations = dict(zip(agents, (~exited & truncated).tolist()))
        contacts = info["contacts_per_robot"][live].tolist()
        breaching = info["breaching"][live].tolist()
        infos = {name: {"exited": e, "contacts": k, "breaching": b}
                 for name, e, k, b in zip(agents, exited.tolist(), contacts, breaching)}
        observations = dict(zip(agents, obs[live]))
        # Those in the tube now: arrivals join; an agent terminated this step is back only from the next.
        now = np.flatnonzero(info["in_tube"])
        self._set_live(np.zeros(0, dtype=np.int64) if truncated else now[~np.isin(now, live[exited])])
        return observations, rewards, terminations, truncations, infos

    def state(self):
        """The global state: the N x D observation of every robot (rows out of the tube zero)."""
        return self._core.observe(self._core.sim.in_tube.copy())

    def render(self):
        return None

    def close(self):
        self._core.close()


# --- step rates ------------------------------------------------------------------------------------------

def step_rate(env, steps, policy="random", seed=0):
    """Steps per second of env over `steps` steps (resets included when an episode ends): policy "random"
    (uniform actions in the action space), "zeros", or a callable policy(obs) -> action (dict for a
    ParallelSwarmEnv)."""
    parallel = isinstance(env, ParallelSwarmEnv)
    rng = np.random.default_rng(seed)
    vmax = env.scene.v_max
    obs, _ = env.reset(seed=seed)
    start = time.perf_counter()
    for _ in range(steps):
        if callable(policy):
            action = policy(obs)
        elif parallel:
            a = rng.uniform(-vmax, vmax, (len(env.agents), 2)) if policy == "random" else np.zeros((len(env.agents), 2))
            action = dict(zip(env.agents, a))
        else:
            action = rng.uniform(-vmax, vmax, (env.n, 2)) if policy == "random" else np.zeros((env.n, 2))
        if parallel:
            obs, _, _, _, _ = env.step(action)
            if not env.agents:
                obs, _ = env.reset()
        else:
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                obs, _ = env.reset()
    return steps / (time.perf_counter() - start)


def bench(scene_path="scenes/paper_narrow.yaml", steps=2000, out=sys.stdout):
    """Prints (and returns) the step rates [steps/s] of SwarmEnv and ParallelSwarmEnv on the scene, with
    random velocity actions and with zero residuals, beside the Simulation stepped alone."""
    scene = load_scene(scene_path)
    rates = {}
    sim = Simulation(scene)
    start = time.perf_counter()
    taken = sim.step(min(steps, scene.total_steps))
    rates["Simulation, the scene's controller, step(n)"] = taken / (time.perf_counter() - start)
    sim.close()
    sim = Simulation(scene, controller=lambda s: np.asarray(s.u_safe), density=False)
    start = time.perf_counter()
    taken = 0
    for _ in range(min(steps, scene.total_steps)):
        taken += sim.step(1)
    rates["Simulation, Python controller u_safe, step(1)"] = taken / (time.perf_counter() - start)
    sim.close()
    del sim
    for cls in (SwarmEnv, ParallelSwarmEnv):
        for action, policy in (("velocity", "random"), ("residual", "zeros")):
            env = cls(scene_path, action=action)
            rates[f"{cls.__name__}, action={action}, {policy}"] = step_rate(env, steps, policy)
            env.close()
    print(f"{scene_path}: {scene.robot_count} robots, {steps} steps each", file=out)
    for name, rate in rates.items():
        print(f"  {name:52s} {rate:9.0f} steps/s", file=out)
    return rates


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m tubeswarm.learning", description=__doc__.split("\n")[0])
    parser.add_argument("--bench", action="store_true", help="print the envs' step rates")
    parser.add_argument("--scene", default="scenes/paper_narrow.yaml")
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args(argv)
    if not args.bench:
        parser.print_help()
        return 0
    bench(args.scene, args.steps)
    return 0


if __name__ == "__main__":
    sys.exit(main())
