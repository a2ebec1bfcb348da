"""PPO, SAC and TD3 on the tracking task for the same wall-clock budget, side by side.

Run by hand (not in CI; needs the rl extra: stable-baselines3 and torch on the CPU):
``python benchmarks/bench_rl_algos.py [--minutes 3] [--algos ppo,sac,td3]``.

Issue 18 asks whether SAC or TD3 learns this task better per wall-clock minute than PPO.
Each algorithm trains on :class:`auvtrack.envs.sb3.TrackingVecEnvSB3` with the domain
randomisation of ``examples/train_ppo.py`` (examples/campaign.toml's ``[uncertainty]`` on
its training stream, random start offsets) until ``--minutes`` of wall time have passed
(one process, one after the other, so each has the machine as the others had it), then
runs as a controller on the paper's 90 s scenario (``train_ppo.evaluate``: IAE per channel
from t0 = 10 s, eq. 48). Printed per algorithm: environment steps done, steps per second,
and the IAE sum; the reference is PPO, each line gives its ratio to PPO's IAE sum.

Settings: SB3's defaults but for what the task needs. PPO as ``train_ppo.py`` (16 vehicles,
a rollout of about 4096 steps, batch 256). SAC and TD3 on 4 vehicles (one gradient step per
vehicle step: off-policy methods learn from every transition, so more vehicles add data
faster than they are learnt from), TD3 with Gaussian exploration noise 0.1 of the action
range. torch on one thread: a 64 x 64 MLP pays more for threads than it gains.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))


def make_model(algo: str, seed: int):
    """(model, number of vehicles) of ``algo`` on the randomised vector environment."""
    import numpy as np
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import VecMonitor

    from auvtrack.campaign.domain import training_domain
    from auvtrack.envs.sb3 import TrackingVecEnvSB3

    n = 16 if algo == "ppo" else 4
    domain = training_domain(ROOT / "examples" / "campaign.toml")
    venv = VecMonitor(TrackingVecEnvSB3(n, randomize_start=True, domain=domain))
    venv.seed(seed)
    common = {"seed": seed, "device": "cpu", "verbose": 0, "gamma": 0.99}
    if algo == "ppo":
        model = PPO("MlpPolicy", venv, n_steps=4096 // n, batch_size=256, **common)
    elif algo == "sac":
        model = SAC("MlpPolicy", venv, **common)
    elif algo == "td3":
        dim = venv.action_space.shape[0]
        noise = NormalActionNoise(np.zeros(dim), 0.1 * np.ones(dim))
        model = TD3("MlpPolicy", venv, action_noise=noise, **common)
    else:
        raise SystemExit(f"--algos: expected ppo, sac or td3, got {algo!r}")
    return model, n


def train_for(model, seconds: float) -> tuple[int, float]:
    """Train ``model`` until ``seconds`` of wall time have passed; (steps, wall seconds)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class WallClock(BaseCallback):
        def _on_step(self) -> bool:
            return time.perf_counter() - start < seconds

    start = time.perf_counter()
    model.learn(total_timesteps=10**9, callback=WallClock())
    return model.num_timesteps, time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=3.0, help="wall-clock budget each")
    ap.add_argument("--algos", default="ppo,sac,td3", help="comma-separated; ppo first")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    try:
        import torch
    except ImportError:
        print("bench_rl_algos.py: needs the rl extra (torch, stable-baselines3)", file=sys.stderr)
        return 2
    from train_ppo import evaluate

    torch.set_num_threads(1)
    rows = []
    for algo in [a.strip() for a in args.algos.split(",") if a.strip()]:
        model, n = make_model(algo, args.seed)
        steps, wall = train_for(model, 60.0 * args.minutes)
        res = evaluate(lambda obs, m=model: m.predict(obs, deterministic=True)[0])
        rows.append((algo, n, steps, wall, res))
        print(
            f"{algo}: {steps} steps on {n} vehicles in {wall:.0f} s ({steps / wall:.0f}/s); "
            f"paper run {res['status']}, IAE sum {res['iae_sum']:.3f}",
            flush=True,
        )
    load = " ".join(f"{v:.2f}" for v in os.getloadavg())
    ref = next((r[4]["iae_sum"] for r in rows if r[0] == "ppo"), None)
    print(f"\n{args.minutes:g} min of wall time each, seed {args.seed}, load {load}")
    print("  algo  vehicles     steps  steps/s  status    IAE sum  / PPO's")
    for algo, n, steps, wall, res in rows:
        ratio = f"{res['iae_sum'] / ref:7.2f}" if ref else "      -"
        print(
            f"  {algo:4}  {n:8d}  {steps:8d}  {steps / wall:7.0f}  {res['status']:8}"
            f"  {res['iae_sum']:9.3f}  {ratio}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
