#!/usr/bin/env python3
"""The per-step cost of a Python controller beyond its own time (docs/python.md), side by side in one run.

For each swarm size, two simulations of one scene step in turns, a block of steps each, repeatedly:
  built-in  the baseline law in C++ (controller.type: baseline);
  python    the same law in numpy (a Python controller), its own time inside f measured with perf_counter.
Both give the same trajectory bit for bit, so their physics costs the same. The overhead is python's step
minus f's own time minus built-in's step: what crossing into Python costs (the copy of the inputs, the call,
the check and copy of the answer).
Run with tools/python.sh (Debian's /usr/bin/python3 with build/python on the path):
    tools/python.sh tools/benchmarks/python_controller_overhead.py [--blocks 5] [--steps 200]
"""
import argparse
import time

import numpy as np

import tubeswarm


def baseline(state):
    u = state.u_safe
    norm = np.sqrt(u[:, 0] * u[:, 0] + u[:, 1] * u[:, 1])[:, None]
    v_max = state.config["v_max"]
    return np.where(norm <= v_max, u, v_max * u / norm)


class Timed:
    """f with its own time summed."""

    def __init__(self, f):
        self.f, self.seconds, self.needs_density = f, 0.0, False

    def __call__(self, state):
        start = time.perf_counter()
        out = self.f(state)
        self.seconds += time.perf_counter() - start
        return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", type=int, default=5)
    parser.add_argument("--steps", type=int, default=200, help="steps per block (a tenth of it at 10,000 robots)")
    args = parser.parse_args()
    cases = [(25, "scenes/paper_narrow.yaml", {}),
             (1000, "scenes/wide_10k.yaml", {"robots.limit": 1000}),
             (10000, "scenes/wide_10k.yaml", {})]
    print(f"{'robots':>7} {'built-in us':>12} {'python us':>10} {'f us':>8} {'overhead us':>12}")
    for robots, path, overrides in cases:
        scene = tubeswarm.load_scene(path, set=dict(overrides, **{"controller.type": "baseline",
                                                                   "simulation.duration": 1e4, "simulation.threads": 1}))
        steps = args.steps if robots < 10000 else max(1, args.steps // 10)
        python_f = Timed(baseline)
        sims = {"built-in": tubeswarm.Simulation(scene), "python": tubeswarm.Simulation(scene, controller=python_f)}
        for sim in sims.values():
            sim.step(2)  # warm: first allocations
        python_f.seconds = 0.0
        spent = dict.fromkeys(sims, 0.0)
        for _ in range(args.blocks):
            for name, sim in sims.items():
                start = time.perf_counter()
                sim.step(steps)
                spent[name] += time.perf_counter() - start
        n = args.blocks * steps
        us = {k: 1e6 * v / n for k, v in spent.items()}
        f_us = 1e6 * python_f.seconds / n
        print(f"{robots:>7} {us['built-in']:>12.1f} {us['python']:>10.1f} {f_us:>8.1f} "
              f"{us['python'] - f_us - us['built-in']:>12.1f}", flush=True)


if __name__ == "__main__":
    main()
