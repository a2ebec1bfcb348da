"""Cold compile of one new (controller, plant) pair, and warm speed of simulate and batch.

Run by hand (not in CI): ``python benchmarks/bench_compile.py [--skip-cold] [--repeats N]``.

Prints:

- cold: the CPU time [s] of a fresh process with an empty numba cache directory that
  imports auvtrack and runs one short case of a (controller, plant) pair through
  ``simulate()``, through ``simulate_batch(threads=1)`` (the serial copy) and through
  ``simulate_batch(threads=2)`` (the parallel copy), and through ``simulate()`` with the
  pair's plant in waves with actuator dynamics, less the CPU time of the import
  alone: the compilation of the pair's kernels, its loop and, for a batch, its case and
  batch functions;
- warm: best of ``--repeats`` of ``simulate()`` of the paper's run (90 s at 1 ms,
  proposed controller) and of ``simulate_batch`` of 8 noisy paper cases on one thread,
  as plant steps per second.

CPU time rather than wall time, because the machine may be shared.
"""

from __future__ import annotations

import argparse
import tempfile

from timing import best_cpu, child_cpu

PAIR = (
    "import math, auvtrack\n"
    "from auvtrack.environment import OceanCurrent\n"
    "sc = auvtrack.scenarios.paper(controller={controller!r}, duration=0.05,\n"
    "    current=OceanCurrent(speed=0.2, direction=math.pi / 2))\n"
)
ENV_PAIR = PAIR.replace(
    "current=OceanCurrent(speed=0.2, direction=math.pi / 2))\n",
    "current=OceanCurrent(speed=0.2, direction=math.pi / 2),\n"
    "    environment=auvtrack.environment.Environment(\n"
    "        waves=auvtrack.environment.Waves(significant_height=0.5, peak_period=4.0),\n"
    "        actuators=auvtrack.actuators.ActuatorDynamics(time_constant=(0.1, 0.1, 0.05))))\n",
)
RUNS = {
    "import alone": "import auvtrack\n",
    "simulate()": PAIR + "auvtrack.simulate(sc)\n",
    "simulate_batch serial": PAIR + "auvtrack.simulate_batch([sc], threads=1)\n",
    "simulate_batch parallel": PAIR + "auvtrack.simulate_batch([sc, sc], threads=2)\n",
    "simulate() waves+actuators": ENV_PAIR + "auvtrack.simulate(sc)\n",
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controller", default="pid", help="controller of the cold pair")
    ap.add_argument("--skip-cold", action="store_true")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--only", default="", help="comma-separated cold runs (default all)")
    args = ap.parse_args()

    if not args.skip_cold:
        base = None
        wanted = {w.strip() for w in args.only.split(",") if w.strip()}
        for label, code in RUNS.items():
            if wanted and label != "import alone" and label not in wanted:
                continue
            with tempfile.TemporaryDirectory() as cache:
                cpu = child_cpu(code.format(controller=args.controller), {"NUMBA_CACHE_DIR": cache})
            if base is None:
                base = cpu
                print(f"cold {label:24s}: {cpu:7.2f} s CPU")
            else:
                print(f"cold {label:24s}: {cpu - base:7.2f} s CPU (compile, import excluded)")

    import auvtrack

    sc = auvtrack.scenarios.paper()
    n = int(round(sc.duration / sc.time_step)) + 1
    auvtrack.simulate(auvtrack.scenarios.paper(duration=0.01))
    warm = best_cpu(lambda: auvtrack.simulate(sc), args.repeats)
    print(f"warm simulate()            : {warm:8.4f} s  {n / warm:12,.0f} steps/s")
    cases = [auvtrack.scenarios.paper(sensor_noise=True, seed=s) for s in range(8)]
    auvtrack.simulate_batch(cases[:1], threads=1)
    batch = best_cpu(lambda: auvtrack.simulate_batch(cases, threads=1), max(args.repeats // 2, 1))
    print(
        f"warm simulate_batch 8 x 1t : {batch:8.4f} s  {8 * n / batch:12,.0f} steps/s "
        f"({batch / 8 / warm:.2f}x a warm simulate per case)"
    )


if __name__ == "__main__":
    main()
