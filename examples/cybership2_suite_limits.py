"""What the benchmark suite's paths ask of CyberShip II, and how its sensors limit the gains.

The analysis behind CyberShip II's half of the suite (docs/benchmark.md, "What a ranking on
CyberShip II needs"), run as ``python examples/cybership2_suite_limits.py`` (under a minute
on two cores). Two tables:

1. **Thrust the paths ask, by time scale.** Each path scenario of the suite on CyberShip II
   at the suite's length scale (L = 0.3) and on time axes stretched by T = 1, 1.5, 2 and
   2.5, flown with the thrust limits lifted (1000 N, 1000 N, 1000 N m), the ideal loop and
   PID's defaults: the largest |tau| after 20 T s (the start's transient left out), against
   the vehicle's limits (2 N, 1.5 N, 1.5 N m). Suite 2026.2 flew CyberShip II at T = 1;
   2026.3 at T = 2.
2. **Sensors against gains.** The suite's sine on CyberShip II as suite 2026.3 writes it
   (T = 2), PID at its defaults and at 0.3 and 0.1 times its gains (k_p, k_d, k_i), and the
   other model-based controllers at their defaults, under the realistic profile's sensors
   (USBL/DVL class: 5 Hz, 0.15 s, 0.1 m) and under the basin profile's (motion capture:
   50 Hz, 20 ms, 2 mm / 0.1 deg; velocity 5 mm/s, 0.5 deg/s), both with the profiles' 0.1 s
   thrust lag: the fraction of the run saturated per channel, the command's variation per
   second after t0 relative to tau_max (the tuner's bound is 5), the peak command over tau_max
   (bound 20) and the failure verdict. The tuner needs at most 20 % saturation per channel.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from auvtrack import simulate
from auvtrack.bench.suite import SCENARIOS, VEHICLES, scenario_config
from auvtrack.config import build_scenario, parse_config
from auvtrack.metrics import summary

CS2 = VEHICLES["cybership2"]
LIMITS = (2.0, 1.5, 1.5)  # vehicles/presets.py: CyberShip II's tau_max [N, N, N m]
PATHS = ("sine", "circle", "figure8", "lawnmower", "waypoints", "corner")
TIME_SCALES = (1.0, 1.5, 2.0, 2.5)


def _run(data: dict):
    data = {k: v for k, v in data.items() if k != "uncertainty"}
    return simulate(build_scenario(parse_config(data)))


def thrust_asked() -> None:
    by_name = {s.name: s for s in SCENARIOS}
    print(
        f"1. Largest |tau| after 20 T s, limits lifted (ideal loop, PID defaults, L = {CS2.scale})"
    )
    print(f"   {'T':>5s} {'scenario':10s} {'X [N]':>7s} {'Y [N]':>7s} {'N [N m]':>8s}")
    for time_scale in TIME_SCALES:
        vehicle = dataclasses.replace(CS2, time_scale=time_scale)
        for name in PATHS:
            data = scenario_config(by_name[name], vehicle, realistic=False)
            big = [1000.0, 1000.0, 1000.0]
            data["vehicle"]["tau_max"] = big
            data["controller"] = {"kind": "pid", "tau_max": big}
            r = _run(data)
            peak = np.abs(r.tau[r.t >= 20.0 * time_scale]).max(axis=0)
            print(f"   {time_scale:5.2f} {name:10s} {peak[0]:7.2f} {peak[1]:7.2f} {peak[2]:8.3f}")
    print(f"   limits           {LIMITS[0]:7.2f} {LIMITS[1]:7.2f} {LIMITS[2]:8.3f}")


def sensors_against_gains() -> None:
    sine = next(s for s in SCENARIOS if s.name == "sine")
    pid = {"proportional_gain": 7.2, "derivative_gain": 6.0, "integral_gain": 2.0}
    controllers = {
        "pid x1": {"kind": "pid"},
        "pid x0.3": {"kind": "pid", **{k: [0.3 * v] * 3 for k, v in pid.items()}},
        "pid x0.1": {"kind": "pid", **{k: [0.1 * v] * 3 for k, v in pid.items()}},
        "backstepping": {"kind": "backstepping"},
        "smc": {"kind": "smc"},
        "proposed": {"kind": "proposed"},
    }
    print(f"\n2. The sine on CyberShip II (T = {CS2.time_scale:g}): sensors against gains")
    print(
        f"   {'profile':15s} {'controller':13s} {'saturated X/Y/N':>17s} "
        f"{'variation/tau_max':>20s} {'peak/tau_max':>12s}  verdict"
    )
    for profile in ("realistic", "basin"):
        base = scenario_config(sine, dataclasses.replace(CS2, profile=profile))
        for label, ctrl in controllers.items():
            data = copy.deepcopy(base)
            data["controller"] = dict(ctrl)
            m = summary(_run(data))
            sat = "/".join(f"{m[f'saturated_{c}']:.2f}" for c in ("x", "y", "psi"))
            var = "/".join(
                f"{m[f'command_variation_t0_{c}'] / lim:.2g}"
                for c, lim in zip(("x", "y", "psi"), LIMITS, strict=True)
            )
            print(
                f"   {profile:15s} {label:13s} {sat:>17s} {var:>20s} "
                f"{m['command_peak_ratio']:12.3g}  {m['verdict']}"
            )


if __name__ == "__main__":
    thrust_asked()
    sensors_against_gains()
