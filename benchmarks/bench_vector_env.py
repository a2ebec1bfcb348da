"""Environment steps per second of the vector environment against N, beside the single one.

Run by hand (not in CI): ``python benchmarks/bench_vector_env.py [--sizes 1 16 64 256]
[--seconds 2] [--substeps 10] [--threads] [--loop-profile realistic] [--single-src OLD/src]``.

Random actions in [-1, 1], ``substeps`` RK4 plant steps per action (default 10: a 0.05 s
control period over a 5 ms step), the paper's AUV and reference, episodes of 90 s with
random starts (so resets happen as in training); ``--loop-profile realistic`` adds the
realistic loop (the measurement model: 5 Hz pose 0.15 s late, 5 Hz velocity, their noise;
the thrusters' lag). For each N the vector environment's
env steps/s (N per call) and plant steps/s, and the ratio to the single
:class:`~auvtrack.envs.TrackingEnv` stepped in the same process with the same options;
both in wall time over about ``seconds`` per case (the machine's load is printed, as
``uptime`` says it, since the cores may be shared). The compile is done before timing.

``--single-src DIR`` adds the single environment of another checkout (its ``src`` folder,
e.g. the tree before the vector environment existed), timed the same way in a fresh
process before and after this tree's cases (the best of the two is kept), and every
vector rate's ratio to it beside the ratio to this tree's single environment.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np


def rate(step, n_envs: int, seconds: float) -> float:
    """Env steps per second of ``step()`` (``n_envs`` env steps per call) over ``seconds``."""
    calls, start = 0, time.perf_counter()
    batch = 1
    while True:
        for _ in range(batch):
            step()
        calls += batch
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return calls * n_envs / elapsed
        batch = min(batch * 2, 4096)


def single_rate_of(options: dict, seconds: float) -> float:
    """Env steps per second of one :class:`TrackingEnv` with random actions (the ``--single-only``
    measurement, run in a fresh process for ``--single-src``)."""
    from auvtrack.envs import TrackingEnv

    rng = np.random.default_rng(0)
    single = TrackingEnv(**options)
    single.reset(seed=0)
    actions = rng.uniform(-1.0, 1.0, (1024, 3)).astype(np.float32)
    state = {"i": 0}

    def single_step():
        i = state["i"] = (state["i"] + 1) % 1024
        _, _, term, trunc, _ = single.step(actions[i])
        if term or trunc:
            single.reset()

    single_step()  # compile (or load from the cache)
    return rate(single_step, 1, seconds)


def other_single_rate(src: str, argv: list[str]) -> float:
    """The single environment's rate of the checkout whose ``src`` folder is ``src``."""
    env = {**os.environ, "PYTHONPATH": str(Path(src).resolve())}
    out = subprocess.run(
        [sys.executable, __file__, "--single-only", *argv],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    return float(out.stdout.split()[-1])


def main() -> None:
    from auvtrack.measurement import PROFILES

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 16, 64, 256])
    ap.add_argument("--seconds", type=float, default=2.0, help="timing per case [s]")
    ap.add_argument("--substeps", type=int, default=10, help="RK4 steps per action")
    ap.add_argument("--threads", action="store_true", help="numba's threads over vehicles")
    ap.add_argument("--loop-profile", default="ideal", choices=PROFILES, help="the loop")
    ap.add_argument(
        "--single-src",
        metavar="DIR",
        help="also time the single env of another checkout's src folder (fresh process)",
    )
    ap.add_argument("--single-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()

    period = 0.05
    options = {
        "control_period": period,
        "time_step": period / args.substeps,
        "randomize_start": True,
    }
    if args.loop_profile != "ideal":  # absent for ideal: the script runs on older versions
        options["loop_profile"] = args.loop_profile
    if args.single_only:  # a fresh process of --single-src: its rate, alone
        print(single_rate_of(options, args.seconds))
        return
    passed = [f"--substeps={args.substeps}", f"--seconds={args.seconds}"]
    if args.loop_profile != "ideal":
        passed.append(f"--loop-profile={args.loop_profile}")
    other = [other_single_rate(args.single_src, passed)] if args.single_src else []
    from auvtrack.envs import TrackingVectorEnv  # not at the top: --single-only runs old trees

    rng = np.random.default_rng(0)
    single_rate = single_rate_of(options, args.seconds)

    load = os.getloadavg()
    print(
        f"auvtrack/Tracking-v0, random actions, {args.substeps} RK4 substeps per action "
        f"({period:g} s period), {os.cpu_count()} cores, load average "
        f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, "
        f"{'threads (prange)' if args.threads else 'serial compiled loop'}, "
        f"{args.loop_profile} loop"
    )
    rows = []
    for n in args.sizes:
        env = TrackingVectorEnv(n, threads=args.threads, **options)
        env.reset(seed=0)
        acts = rng.uniform(-1.0, 1.0, (64, n, 3)).astype(np.float32)
        state_n = {"i": 0}

        def vec_step(env=env, acts=acts, state_n=state_n):
            i = state_n["i"] = (state_n["i"] + 1) % 64
            env.step(acts[i])

        vec_step()  # compile (or load from the cache)
        rows.append((f"TrackingVectorEnv N={n}", rate(vec_step, n, args.seconds)))
    if args.single_src:
        other.append(other_single_rate(args.single_src, passed))
    ref = max(other) if other else None
    head = f"  {'env':30s} {'env steps/s':>12s} {'plant steps/s':>14s} {'x single':>9s}"
    print(head + (f" {'x other single':>15s}" if ref else ""))
    if ref:
        rows.insert(0, ("TrackingEnv of --single-src", ref))
    rows.insert(0, ("TrackingEnv (single)", single_rate))
    for name, r in rows:
        line = f"  {name:30s} {r:12.4g} {r * args.substeps:14.4g} {r / single_rate:9.1f}"
        print(line + (f" {r / ref:15.1f}" if ref else ""))


if __name__ == "__main__":
    main()
