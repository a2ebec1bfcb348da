"""Timers shared by the benchmark scripts (``python benchmarks/bench_X.py`` puts this folder
on ``sys.path``, so ``from timing import ...`` finds this module)."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time


def _best(fn, repeats: int, clock) -> float:
    best = float("inf")
    for _ in range(repeats):
        t = clock()
        fn()
        best = min(best, clock() - t)
    return best


def best_wall(fn, repeats: int) -> float:
    """Least wall time of ``fn()`` over ``repeats`` calls [s]."""
    return _best(fn, repeats, time.perf_counter)


def best_cpu(fn, repeats: int) -> float:
    """Least CPU time of ``fn()`` over ``repeats`` calls [s] (this process, all threads)."""
    return _best(fn, repeats, time.process_time)


def children_cpu() -> float:
    """CPU seconds (user + system) of this process's finished children so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def child_cpu(code: str, env_extra: dict | None = None) -> float:
    """CPU seconds (user + system) of a fresh process running ``code``."""
    before = children_cpu()
    subprocess.run(
        [sys.executable, "-c", code], check=True, env=dict(os.environ, **(env_extra or {}))
    )
    return children_cpu() - before
