"""Environment steps per second of the vector environment against N, beside the single one.

Run by hand (not in CI): ``python benchmarks/bench_vector_env.py [--sizes 1 16 64 256]
[--seconds 2] [--substeps 10] [--threads] [--loop-profile realistic]``.

Random actions in [-1, 1], ``substeps`` RK4 plant steps per action (default 10: a 0.05 s
control period over a 5 ms step), the paper's AUV and reference, episodes of 90 s with
random starts (so resets happen as in training); ``--loop-profile realistic`` adds the
realistic loop (the measurement model: 5 Hz pose 0.15 s late, 5 Hz velocity, their noise;
the thrusters' lag). For each N the vector environment's
env steps/s (N per call) and plant steps/s, and the ratio to the single
:class:`~auvtrack.envs.TrackingEnv` stepped in the same process with the same options;
both in wall time over about ``seconds`` per case (the machine's load is printed, as
``uptime`` says it, since the cores may be shared). The compile is done before timing.
"""

from __future__ import annotations

import argparse
import os
import time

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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 16, 64, 256])
    ap.add_argument("--seconds", type=float, default=2.0, help="timing per case [s]")
    ap.add_argument("--substeps", type=int, default=10, help="RK4 steps per action")
    ap.add_argument("--threads", action="store_true", help="numba's threads over vehicles")
    ap.add_argument(
        "--loop-profile", default="ideal", choices=("ideal", "realistic"), help="the loop"
    )
    args = ap.parse_args()

    from auvtrack.envs import TrackingEnv, TrackingVectorEnv

    period = 0.05
    options = {
        "control_period": period,
        "time_step": period / args.substeps,
        "randomize_start": True,
    }
    if args.loop_profile != "ideal":  # absent for ideal: the script runs on older versions
        options["loop_profile"] = args.loop_profile
    rng = np.random.default_rng(0)

    single = TrackingEnv(**options)
    single.reset(seed=0)
    actions1 = rng.uniform(-1.0, 1.0, (1024, 3)).astype(np.float32)
    state = {"i": 0}

    def single_step():
        i = state["i"] = (state["i"] + 1) % 1024
        _, _, term, trunc, _ = single.step(actions1[i])
        if term or trunc:
            single.reset()

    single_step()
    single_rate = rate(single_step, 1, args.seconds)

    load = os.getloadavg()
    print(
        f"auvtrack/Tracking-v0, random actions, {args.substeps} RK4 substeps per action "
        f"({period:g} s period), {os.cpu_count()} cores, load average "
        f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, "
        f"{'threads (prange)' if args.threads else 'serial compiled loop'}, "
        f"{args.loop_profile} loop"
    )
    print(f"  {'env':22s} {'env steps/s':>12s} {'plant steps/s':>14s} {'x single':>9s}")
    print(
        f"  {'TrackingEnv (single)':22s} {single_rate:12.4g} "
        f"{single_rate * args.substeps:14.4g} {1.0:9.1f}"
    )
    for n in args.sizes:
        env = TrackingVectorEnv(n, threads=args.threads, **options)
        env.reset(seed=0)
        acts = rng.uniform(-1.0, 1.0, (64, n, 3)).astype(np.float32)
        state_n = {"i": 0}

        def vec_step(env=env, acts=acts, state_n=state_n):
            i = state_n["i"] = (state_n["i"] + 1) % 64
            env.step(acts[i])

        vec_step()  # compile (or load from the cache)
        r = rate(vec_step, n, args.seconds)
        print(
            f"  {f'TrackingVectorEnv N={n}':22s} {r:12.4g} {r * args.substeps:14.4g} "
            f"{r / single_rate:9.1f}"
        )


if __name__ == "__main__":
    main()
