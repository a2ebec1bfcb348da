"""Where a warm run's time goes: the compiled loop alone and the plant alone, against
the hand-written numba loop (benchmarks/handwritten.py).

Run by hand (not in CI): ``python benchmarks/bench_kernels.py [controller ...]``.

Prints, for the paper scenario (90 s at 1 ms):
- the RK4 plant alone (auvtrack.sim.integrators.advance_for of the calm-water kernel,
  tau held) against the same RK4 of eq. (1) written by hand (handwritten._f);
- per controller: warm ``auvtrack.simulate``, the compiled loop alone (the same call
  simulate makes, without its setup: reference, arrays, Result) and the ratios of both
  to the hand-written loop of the proposed controller.

Best of N, the runs interleaved so that load changes hit every candidate alike.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parent))

from handwritten import rk4, simulate_handwritten  # noqa: E402

import auvtrack  # noqa: E402
from auvtrack.sim.integrators import advance_for  # noqa: E402
from auvtrack.vehicles.dynamics import CALM_WATER_KERNEL  # noqa: E402


@njit(cache=True)
def hand_plant(n, h, xs, tau):
    """n RK4 steps of eq. (1) of the paper AUV, hand-expanded, tau held."""
    x, y, p, u, v, r = xs[0], xs[1], xs[2], xs[3], xs[4], xs[5]
    t0, t1, t2 = tau[0], tau[1], tau[2]
    for _ in range(n):
        x, y, p, u, v, r = rk4(x, y, p, u, v, r, t0, t1, t2, h)
    xs[0], xs[1], xs[2], xs[3], xs[4], xs[5] = x, y, p, u, v, r


def timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def copies(args):
    return [a.copy() if isinstance(a, np.ndarray) else a for a in args]


def captured_loop(scenario):
    """The compiled loop simulate(scenario) calls, and a copy of the arguments it passes."""
    sim = importlib.import_module("auvtrack.sim.simulate")
    got = {}
    original = sim.compiled_loop

    def spy(*a, **kw):
        loop = original(*a, **kw)

        def call(*args):
            got["loop"], got["args"] = loop, copies(args)
            return loop(*args)

        return call

    sim.compiled_loop = spy
    try:
        auvtrack.simulate(scenario)
    finally:
        sim.compiled_loop = original
    return got["loop"], got["args"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("controllers", nargs="*", default=["proposed"])
    ap.add_argument("--repeats", type=int, default=9)
    args = ap.parse_args()

    model = auvtrack.scenarios.paper().plant_model()
    advance = advance_for(CALM_WATER_KERNEL)
    w = np.asarray(model.inputs(0).take(1))
    x0 = model.initial_state(np.array([-2.0, 5.0, -0.39]), np.array([1.0, 0.1, 0.05]))
    tau = np.array([10.0, 5.0, 1.0])
    n = 90_000
    advance(model.params, w, 0, 1e-3, x0.copy(), tau, 10)
    hand_plant(10, 1e-3, x0.copy(), tau)
    simulate_handwritten(0.01)
    cases = {}
    for name in args.controllers:
        sc = auvtrack.scenarios.paper(controller=name)
        cases[name] = (sc, *captured_loop(sc))

    best: dict[str, float] = {}

    def keep(key, seconds):
        best[key] = min(best.get(key, float("inf")), seconds)

    for _ in range(args.repeats):
        keep("plant", timed(lambda: advance(model.params, w, 0, 1e-3, x0.copy(), tau, n)))
        keep("hand plant", timed(lambda: hand_plant(n, 1e-3, x0.copy(), tau)))
        keep("hand", timed(lambda: simulate_handwritten(90.0)))
        for name, (sc, loop, loop_args) in cases.items():
            keep(name + " sim", timed(lambda sc=sc: auvtrack.simulate(sc)))
            a = copies(loop_args)
            keep(name + " loop", timed(lambda loop=loop, a=a: loop(*a)))

    plant, hand_plant_t = best["plant"], best["hand plant"]
    print(
        f"RK4 plant alone, {n:,} steps: library {plant * 1e3:.1f} ms, hand-written "
        f"{hand_plant_t * 1e3:.1f} ms, ratio {plant / hand_plant_t:.2f}x"
    )
    hand = best["hand"]
    print(f"hand-written loop (proposed): {hand * 1e3:6.1f} ms")
    print(f"{'controller':14s} {'simulate ms':>12s} {'ratio':>6s} {'loop ms':>8s} {'ratio':>6s}")
    for name in cases:
        s, lp = best[name + " sim"], best[name + " loop"]
        print(f"{name:14s} {s * 1e3:12.1f} {s / hand:6.2f} {lp * 1e3:8.1f} {lp / hand:6.2f}")


if __name__ == "__main__":
    main()
