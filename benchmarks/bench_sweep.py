"""Throughput of many cases: batches on threads and the sweep command, against warm runs.

Run by hand (not in CI): ``python benchmarks/bench_sweep.py [--cases 40,400] [--quick]
[--baseline-src DIR]``.

Prints, for the paper scenario with sensor noise (90 s at 1 ms, proposed controller,
90,001 plant steps a case):

- one warm ``simulate()`` (best of 5);
- for each case count N: N warm ``simulate()`` back to back in this process (the
  reference), ``simulate_batch`` in this process with 1 thread and with all cores, and
  the ``auvtrack sweep --seeds 0-(N-1) --set sensor_noise.enabled=true`` command in a fresh
  process (process start, import and JIT cache load included; cache warm), each with
  cases/s, plant steps/s, the speed-up over the back-to-back runs and the CPU time per
  case (all threads and child processes);
- with ``--baseline-src DIR``, the same sweep command run from another source tree
  (e.g. the previous process-pool sweep) on the same machine, in the same run.

The machine may be shared: the measurements of one case count are interleaved over
``--rounds`` rounds (best of each), so each line sees the same load; the load average is
printed before and after.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time


def timed(fn) -> tuple[float, float]:
    """(wall, CPU) seconds of ``fn()``; CPU counts this process's threads and its children."""
    r0 = resource.getrusage(resource.RUSAGE_SELF)
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    fn()
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = sum(b.ru_utime - a.ru_utime + b.ru_stime - a.ru_stime for a, b in ((r0, r1), (c0, c1)))
    return wall, cpu


def sweep_command(n: int, threads: int, src: str | None = None) -> None:
    """The sweep command of ``n`` noisy paper cases in a fresh process."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    with tempfile.TemporaryDirectory() as out:
        cmd = [
            sys.executable,
            "-m",
            "auvtrack.cli",
            "sweep",
            "--seeds",
            f"0-{n - 1}",
            "--set",
            "sensor_noise.enabled=true",
            "-j",
            str(threads),
            "--out",
            out,
        ]
        subprocess.run(
            cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default="40,400", help="comma list of case counts")
    ap.add_argument("--quick", action="store_true", help="40 cases only, one round")
    ap.add_argument(
        "--rounds",
        type=int,
        default=None,
        help="rounds of every measurement, interleaved; best of (default 3 for "
        "up to 40 cases, 1 above)",
    )
    ap.add_argument(
        "--baseline-src",
        default=None,
        help="also time the sweep command of the package under this src folder",
    )
    args = ap.parse_args()
    counts = [40] if args.quick else [int(c) for c in args.cases.split(",")]

    import auvtrack
    from auvtrack.sim.batch import max_threads

    cores = max_threads()
    print(
        f"nproc {os.cpu_count()}, numba threads {cores}, load average "
        f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}",
        flush=True,
    )
    sc = auvtrack.scenarios.paper(sensor_noise=True, seed=0)
    steps = int(round(sc.duration / sc.time_step)) + 1
    # compile / load every copy the runs below use, and warm the command's JIT cache
    auvtrack.simulate(sc)
    auvtrack.simulate_batch([sc], threads=1)
    auvtrack.simulate_batch([sc, sc], threads=cores)
    for threads in sorted({1, cores}):
        sweep_command(2, threads)
        if args.baseline_src:
            sweep_command(2, threads, args.baseline_src)
    warm = min(timed(lambda: auvtrack.simulate(sc)) for _ in range(5))
    print(
        f"one warm simulate(): {warm[0]:.4f} s ({warm[1]:.4f} s CPU), "
        f"{steps / warm[0]:,.0f} steps/s (paper + noise, {steps:,} steps)",
        flush=True,
    )
    rows = []
    for n in counts:
        scs = [auvtrack.scenarios.paper(sensor_noise=True, seed=s) for s in range(n)]

        def back_to_back(scs=scs):
            for c in scs:  # each Result dropped before the next run, as a loop of runs would
                auvtrack.simulate(c)

        jobs = {"back-to-back warm simulate()": back_to_back}
        for threads in sorted({1, cores}):
            jobs[f"simulate_batch, {threads} thread(s)"] = lambda th=threads, scs=scs: (
                auvtrack.simulate_batch(scs, threads=th)
            )
        for threads in sorted({1, cores}):
            jobs[f"`auvtrack sweep -j {threads}` (fresh process)"] = lambda th=threads, n=n: (
                sweep_command(n, th)
            )
            if args.baseline_src:
                jobs[f"baseline `sweep -j {threads}` (fresh process)"] = lambda th=threads, n=n: (
                    sweep_command(n, th, args.baseline_src)
                )
        rounds = args.rounds or (1 if args.quick or n > 40 else 3)
        best = {k: (float("inf"), float("inf")) for k in jobs}
        for _ in range(rounds):  # interleaved, so every line sees the same load
            for what, fn in jobs.items():
                best[what] = min(best[what], timed(fn))
        base = best["back-to-back warm simulate()"][0]
        for what, (wall, cpu) in best.items():
            rows.append((what, n, wall, cpu, base / wall))
            print(
                f"{what:48s} {n:4d} cases {wall:8.2f} s {n / wall:7.2f} cases/s "
                f"{n * steps / wall / 1e6:6.2f} M steps/s {base / wall:5.2f}x  "
                f"CPU {cpu / n * 1e3:6.1f} ms/case",
                flush=True,
            )
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print()
    print(
        "| what | cases | wall [s] | cases/s | M plant steps/s | speed-up over back-to-back "
        "| CPU per case [ms] |"
    )
    print("|---|---|---|---|---|---|---|")
    print(
        f"| one warm `simulate()` | 1 | {warm[0]:.3f} | {1 / warm[0]:.2f} | "
        f"{steps / warm[0] / 1e6:.2f} | | {warm[1] * 1e3:.0f} |"
    )
    for what, n, wall, cpu, speedup in rows:
        print(
            f"| {what} | {n} | {wall:.2f} | {n / wall:.2f} | {n * steps / wall / 1e6:.2f} | "
            f"{speedup:.2f}x | {cpu / n * 1e3:.0f} |"
        )


if __name__ == "__main__":
    main()
