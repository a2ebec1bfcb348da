"""Timers shared by the benchmark scripts (``python benchmarks/bench_X.py`` puts this folder
on ``sys.path``, so ``from timing import ...`` finds this module)."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time


def best_wall(fn, repeats: int) -> float:
    """Least wall time of ``fn()`` over ``repeats`` calls [s]."""
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def best_cpu(fn, repeats: int) -> float:
    """Least CPU time of ``fn()`` over ``repeats`` calls [s] (this process, all threads)."""
    best = float("inf")
    for _ in range(repeats):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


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
