"""Speed of the closed loop: steps per second, warm and cold, against references.

Run by hand (not in CI): ``python benchmarks/bench_loop.py [--quick]``.

Prints, for the paper scenario (90 s at 1 ms, proposed controller):
- warm: best of several runs in this process (JIT already compiled);
- the hand-written numba loop of the same arithmetic (benchmarks/handwritten.py)
  and the ratio library / hand-written (target: within 2x);
- the same run in a 0.2 m/s cross current, constant and Gauss-Markov (the plant kernel of
  auvtrack.environment with the current's speed as a state), and its cost against calm water;
- a plain Python loop of the same step (the same kernels with NUMBA_DISABLE_JIT=1,
  on a shorter run) and the speed-up over it;
- cold starts in fresh processes: `import + simulate` with the JIT cache present
  and absent, and a cold `auvtrack run` (figures included) with the cache present.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from timing import best_wall

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def fresh_process(code: str, env_extra: dict) -> float:
    env = dict(os.environ, **env_extra)
    t = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats, skip cold starts")
    ap.add_argument("--controller", default="proposed")
    args = ap.parse_args()
    repeats = 3 if args.quick else 7

    from handwritten import simulate_handwritten

    import auvtrack

    sc = auvtrack.scenarios.paper(controller=args.controller)
    n = int(round(sc.duration / sc.time_step)) + 1
    auvtrack.simulate(auvtrack.scenarios.paper(controller=args.controller, duration=0.01))
    warm = best_wall(lambda: auvtrack.simulate(sc), repeats)
    simulate_handwritten(0.01)
    hand = best_wall(lambda: simulate_handwritten(90.0), repeats)
    print(f"scenario: paper, {args.controller}, {n} steps of {sc.time_step * 1e3:g} ms")
    print(f"warm library loop : {warm:8.4f} s  {n / warm:12,.0f} steps/s")
    print(f"hand-written numba: {hand:8.4f} s  {n / hand:12,.0f} steps/s")
    print(f"ratio library / hand-written: {warm / hand:.2f}x (target <= 2)")

    import math

    from auvtrack.environment import OceanCurrent

    currents = {
        "constant current": OceanCurrent(speed=0.2, direction=math.pi / 2),
        "Gauss-Markov current": OceanCurrent(
            speed=0.2, direction=math.pi / 2, speed_std=0.05, time_constant=60.0
        ),
    }
    for label, cur in currents.items():
        sc_c = auvtrack.scenarios.paper(controller=args.controller, current=cur)
        auvtrack.simulate(
            auvtrack.scenarios.paper(controller=args.controller, current=cur, duration=0.01)
        )
        # calm and current runs alternate, best of each, so load changes hit both alike
        calm, cur_t = [], []
        for _ in range(repeats):
            calm.append(best_wall(lambda: auvtrack.simulate(sc), 1))
            cur_t.append(best_wall(lambda sc_c=sc_c: auvtrack.simulate(sc_c), 1))
        print(
            f"{label:20s}: {min(cur_t):8.4f} s  {n / min(cur_t):12,.0f} steps/s  "
            f"({min(cur_t) / min(calm):.2f}x calm water)"
        )

    py_seconds = 2.0
    code = (
        f"import time, auvtrack; sc = auvtrack.scenarios.paper(controller={args.controller!r}, "
        f"duration={py_seconds}); t = time.perf_counter(); auvtrack.simulate(sc); "
        f"print(time.perf_counter() - t)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        check=True,
        capture_output=True,
        text=True,
        env=dict(os.environ, NUMBA_DISABLE_JIT="1"),
    ).stdout
    py_t = float(out.strip().splitlines()[-1])
    py_rate = (py_seconds / sc.time_step + 1) / py_t
    print(
        f"plain Python loop : {py_rate:12,.0f} steps/s  "
        f"(library is {n / warm / py_rate:,.0f}x faster)"
    )

    if args.quick:
        return
    sim = (
        "import auvtrack; auvtrack.simulate(auvtrack.scenarios.paper(controller="
        f"{args.controller!r}))"
    )
    present = min(fresh_process(sim, {}) for _ in range(3))
    with tempfile.TemporaryDirectory() as cache:
        absent = fresh_process(sim, {"NUMBA_CACHE_DIR": cache})
    print(f"cold process, JIT cache present: {present:6.2f} s  (import + 90 s run)")
    print(f"cold process, JIT cache absent : {absent:6.2f} s  (includes compilation)")
    exe = shutil.which("auvtrack") or str(Path(sys.executable).with_name("auvtrack"))
    with tempfile.TemporaryDirectory() as out_dir:
        t = time.perf_counter()
        subprocess.run([exe, "run", "--out", out_dir], check=True, stdout=subprocess.DEVNULL)
        print(f"cold `auvtrack run` with figures, cache present: {time.perf_counter() - t:6.2f} s")


if __name__ == "__main__":
    main()
