"""Train a PPO policy on the compiled vector environment, then run it as a controller.

Needs the optional extras: pip install "auvtrack[gym,rl]" (Gymnasium, stable-baselines3,
PyTorch; on the CPU). Usage:

    python examples/train_ppo.py --steps 100000 --num-envs 16 --seed 0 --out results/ppo

Training runs on :class:`auvtrack.envs.sb3.TrackingVecEnvSB3` (N vehicles stepped in one
compiled call) under SB3's ``VecMonitor``; ``--normalize`` adds ``VecNormalize``
(observations and rewards normalised). It is off by default because it measured worse
here: 100k steps on 16 nominal vehicles reached an IAE sum of 5.30 on the paper's run without it,
and one vehicle with it 64.1 (docs/rl.md). Each episode's plant and start are drawn from
``--campaign``'s ``[uncertainty]`` (default examples/campaign.toml: +-20 % mass and
damping, initial heading -45..0 deg) with the campaign's seeding on its TRAINING stream
(:func:`auvtrack.campaign.domain.training_domain`), so the policy never trains on the
samples ``auvtrack campaign`` evaluates it on; ``--campaign ""`` trains on the nominal
plant. Random start offsets on top (``randomize_start``). ``--loop-profile realistic`` trains
and evaluates on the realistic loop (the policy sees the measured pose and velocity, its
thrust lags: docs/rl.md); default ``ideal``.

Writes ``OUT/model.zip`` (the SB3 model) and, with ``--normalize``, ``OUT/vecnormalize.pkl``
(the observation statistics ``auvtrack export-policy`` reads: ``obs_rms.mean``,
``obs_rms.var``, ``clip_obs``, ``epsilon``). Then runs the policy as a controller
(:class:`auvtrack.controllers.PolicyController`, observation normalised as in training) on
the paper's 90 s scenario beside the untuned PD policy, IAE per channel from t0 = 10 s
(eq. 48), and prints the PPO steps per second end to end.

What one run did is in docs/rl.md (measured, with the machine's load).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path


def evaluate(policy, duration: float = 90.0, loop_profile: str = "ideal") -> dict:
    """The policy as a controller on the paper's scenario, under the loop profile it trained
    on: IAE per channel from t0 = 10 s."""
    import auvtrack
    from auvtrack.controllers import PolicyController
    from auvtrack.environment import Environment
    from auvtrack.measurement import loop_profile as profile_of

    p = profile_of(loop_profile, auvtrack.vehicles.preset("paper"))
    loop = {}
    if p.measurement is not None:  # the sensors and thrusters the policy trained with
        loop = {
            "measurement": p.measurement,
            "environment": Environment(actuators=p.actuators),
        }
    res = auvtrack.simulate(
        auvtrack.scenarios.paper(PolicyController(policy=policy), duration=duration, **loop)
    )
    t0 = 10.0 if duration > 11.0 else 0.0
    iae = auvtrack.metrics.iae(res, t0)
    return {
        "status": res.status,
        "t_stop": res.t_stop,
        "iae": iae.tolist(),
        "iae_sum": float(iae.sum()),
    }


def normalised_policy(model, vec_normalize):
    """``obs -> action`` of ``model`` on observations normalised as in training."""

    def policy(obs):
        action, _ = model.predict(vec_normalize.normalize_obs(obs), deterministic=True)
        return action

    return policy


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000, help="environment steps in all")
    ap.add_argument("--num-envs", type=int, default=16, help="vehicles stepped at once")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("results/ppo"), help="output folder")
    ap.add_argument(
        "--campaign",
        default=str(Path(__file__).resolve().parent / "campaign.toml"),
        help='campaign config whose [uncertainty] draws each episode\'s plant ("" for none); '
        "default examples/campaign.toml",
    )
    ap.add_argument("--duration", type=float, default=90.0, help="evaluation run [s]")
    ap.add_argument("--threads", action="store_true", help="step the vehicles on threads")
    ap.add_argument(
        "--loop-profile",
        choices=("ideal", "realistic"),
        default="ideal",
        help="the loop trained and evaluated on: ideal (the true state, no thruster lag) or "
        "realistic (measured pose and velocity, thruster lag: docs/rl.md)",
    )
    ap.add_argument(
        "--normalize", action="store_true", help="VecNormalize observations and rewards"
    )
    args = ap.parse_args(argv)
    if args.steps < 1 or args.num_envs < 1 or args.duration <= 0:
        print("train_ppo.py: --steps, --num-envs and --duration must be positive", file=sys.stderr)
        return 2
    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
    except ImportError:
        print(
            "train_ppo.py: needs stable-baselines3 and torch: pip install 'auvtrack[gym,rl]'",
            file=sys.stderr,
        )
        return 2

    from auvtrack.controllers.policy import pd_policy
    from auvtrack.envs.sb3 import TrackingVecEnvSB3

    torch.set_num_threads(1)  # a 64x64 MLP: threads cost more than they give
    domain = None
    if args.campaign:
        from auvtrack.campaign.domain import training_domain

        domain = training_domain(args.campaign)
    venv = VecMonitor(
        TrackingVecEnvSB3(
            args.num_envs,
            randomize_start=True,
            domain=domain,
            threads=args.threads,
            loop_profile=args.loop_profile,
        )
    )
    if args.normalize:
        venv = VecNormalize(venv, gamma=0.99)
    venv.seed(args.seed)
    model = PPO(
        "MlpPolicy",
        venv,
        seed=args.seed,
        n_steps=max(4096 // args.num_envs, 16),  # a rollout of about 4096 steps
        batch_size=256,
        gamma=0.99,
        learning_rate=3e-4,
        device="cpu",
        verbose=0,
    )
    start = time.perf_counter()
    model.learn(total_timesteps=args.steps)
    wall = time.perf_counter() - start
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "model.zip")
    saved = [args.out / "model.zip"]
    if isinstance(venv, VecNormalize):
        venv.save(args.out / "vecnormalize.pkl")
        saved.append(args.out / "vecnormalize.pkl")
    load = os.getloadavg()
    print(
        f"trained {model.num_timesteps} steps on {args.num_envs} vehicles in {wall:.1f} s: "
        f"{model.num_timesteps / wall:.0f} PPO steps/s end to end (load average "
        f"{load[0]:.1f} {load[1]:.1f} {load[2]:.1f}, {os.cpu_count()} cores); "
        f"{', '.join(map(str, saved))}"
    )
    if isinstance(venv, VecNormalize):
        venv.training = False
        learned = evaluate(normalised_policy(model, venv), args.duration, args.loop_profile)
    else:
        act = lambda obs: model.predict(obs, deterministic=True)[0]  # noqa: E731
        learned = evaluate(act, args.duration, args.loop_profile)
    pd = evaluate(pd_policy, args.duration, args.loop_profile)
    for name, r in (("PPO policy", learned), ("PD policy", pd)):
        x, y, psi = r["iae"]
        print(
            f"{name}: {r['status']} (t = {r['t_stop']:.1f} s), IAE x {x:.3f} m s, "
            f"y {y:.3f} m s, psi {psi:.3f} rad s, sum {r['iae_sum']:.3f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
