"""Where a sweep case's time goes: process start, JIT cache load, and each step of one case.

Run by hand: ``python benchmarks/where_time_goes.py [--repeats N]``.

Prints, for the paper scenario with sensor noise (90 s at 1 ms, proposed controller):

- a fresh interpreter, ``import auvtrack`` and ``import auvtrack.sweep`` in fresh processes
  (what every spawned worker pays), best of N;
- a worker's first case (JIT cache load) against its later ones, in one fresh process;
- the parts of one warm case in this process, best of N each: config validation, scenario
  building, reference and noise sampling, the compiled loop alone, the whole
  ``simulate()`` with and without recording every step, ``metrics.summary``, pickling the
  row, one case through ``simulate_batch`` (metrics summed in the loop) and
  ``sweep.run_case`` end to end.

Every number is CPU time (best of N), so that a machine shared with other work gives
numbers close to those of an idle one; on an idle machine the wall time is about the same.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pickle
import subprocess
import sys

from timing import best_cpu, child_cpu

CFG = {"sensor_noise": {"enabled": True}, "simulation": {"seed": 3}}


def fresh(code: str, repeats: int) -> float:
    """Least CPU time of a fresh interpreter running ``code`` [s]."""
    return min(child_cpu(code) for _ in range(repeats))


FIRST_VS_LATER = """
import time
t = time.process_time()
from auvtrack.sweep import run_case
t_import = time.process_time() - t
cfg = {cfg!r}
times = []
for _ in range(4):
    t = time.process_time(); run_case(cfg); times.append(time.process_time() - t)
print(t_import, *times)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    n = args.repeats
    rows = []

    def line(what, seconds, note=""):
        rows.append((what, seconds, note))
        print(f"{what:58s} {seconds * 1e3:9.1f} ms  {note}", flush=True)

    line("fresh interpreter (python -c pass)", fresh("pass", n))
    line("fresh interpreter + import numpy", fresh("import numpy", n))
    line("fresh interpreter + import auvtrack", fresh("import auvtrack", n))
    line(
        "fresh interpreter + import auvtrack.sweep, config",
        fresh("import auvtrack.sweep, auvtrack.config", n),
    )
    out = subprocess.run(
        [sys.executable, "-c", FIRST_VS_LATER.format(cfg=CFG)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    t_imp, first, *later = map(float, out)
    line("worker: import (in the worker)", t_imp)
    line("worker: first case (JIT cache load + case)", first)
    line(
        "worker: later case (best of 3)",
        min(later),
        f"cache load ~ {(first - min(later)) * 1e3:.0f} ms",
    )

    import numpy as np

    import auvtrack
    from auvtrack import metrics
    from auvtrack.config import build_scenario, parse_config
    from auvtrack.sim.loop import compiled_loop
    from auvtrack.sweep import run_case

    run_case(CFG)
    cfg = parse_config(CFG)
    sc = build_scenario(cfg)
    line("parse_config (validation)", best_cpu(lambda: parse_config(CFG), n))
    line("build_scenario", best_cpu(lambda: build_scenario(cfg), n))
    steps = int(round(sc.duration / sc.time_step))
    t_grid = np.arange(steps + 1) * sc.time_step
    line(
        "reference on the grid (evaluate + stacked)",
        best_cpu(lambda: sc.reference.evaluate(t_grid).stacked(), n),
    )
    line(
        "sensor noise on the grid (sample, every row)",
        best_cpu(lambda: sc.sensor_noise.sample(t_grid, np.random.default_rng(3)), n),
    )
    line(
        "sensor noise, window only (sample_window)",
        best_cpu(lambda: sc.sensor_noise.sample_window(t_grid, np.random.default_rng(3)), n),
    )
    # the compiled loop alone, with the inputs simulate() would build
    from auvtrack.sim.bundles import loop_args, new_records, new_work
    from auvtrack.sim.prepare import prepare

    pre = prepare(sc)
    loop = compiled_loop(type(sc.controller).kernel, pre.model.kernel)

    def loop_only(rows):
        p = prepare(sc, grid=(pre.t_grid, pre.ref))
        nrec = steps + 1 if rows else 2
        run = p.run._replace(record_every=1 if rows else steps + 1)
        rec = new_records(nrec, sc.controller.n_diagnostics, p.plant.xp.shape[0] - 6)
        loop(*loop_args(p.plant, p.controller, run, new_work(), rec, np.zeros(0), 0, steps + 1))

    t_rec = best_cpu(lambda: loop_only(True), n)
    t_norec = best_cpu(lambda: loop_only(False), n)
    line("compiled loop, recording every step", t_rec, f"{(steps + 1) / t_rec:,.0f} steps/s")
    line(
        "compiled loop, recording nothing but the last step",
        t_norec,
        f"recording costs {(t_rec / t_norec - 1) * 100:.0f} %",
    )
    line("simulate() (record_every = 1)", best_cpu(lambda: auvtrack.simulate(sc), n))
    sc_sparse = dataclasses.replace(sc, record_every=steps)
    line("simulate() (record_every = all steps)", best_cpu(lambda: auvtrack.simulate(sc_sparse), n))
    res = auvtrack.simulate(sc)
    line("metrics.summary(result) on 90,001 rows", best_cpu(lambda: metrics.summary(res, 10.0), n))
    row = run_case(CFG)
    line(
        "pickle + unpickle one row",
        best_cpu(lambda: pickle.loads(pickle.dumps(row)), n),
        f"{len(pickle.dumps(row))} bytes",
    )
    line("pickle + unpickle one case config", best_cpu(lambda: pickle.loads(pickle.dumps(CFG)), n))
    line(
        "simulate_batch([case]) (metrics summed in the loop)",
        best_cpu(lambda: auvtrack.simulate_batch([sc], threads=1), n),
    )
    line(
        "sweep.run_case (one whole case: validation, build, batch)",
        best_cpu(lambda: run_case(CFG), n),
    )
    print(f"nproc {os.cpu_count()}, load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
