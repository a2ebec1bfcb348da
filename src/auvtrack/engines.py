"""Where the cases of a sweep run: the face of :mod:`auvtrack.runs` kept for old callers.

The engines themselves live in :mod:`auvtrack.runs.engine` (threads of this process,
processes for cases that step in Python, any Executor, a Dask cluster) and
:mod:`auvtrack.runs.cluster`; these functions run sweep cases (objects with a
``.config`` dict) or bare config dicts on them, with the same rows number for number:

- :func:`run_configs`: config dicts in one batch in this thread;
- :func:`run_local`: one compiled call on ``threads`` threads of this process;
- :func:`run_executor`: batches of cases on a ``concurrent.futures.Executor``;
- :func:`run_dask`: batches of cases on a Dask ``distributed`` scheduler (an address such
  as ``tcp://host:8786``, ``local:N`` or a ``distributed.Client``).

An outcome is a dict with ``status`` ("ok", "diverged" or "error"), ``t_stop``,
``message`` and every metric of :data:`auvtrack.sim.accumulate.METRICS`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from .runs import Engine, connect, dask_map, plan_batches, run_batch

OnResult = Callable[[Any, dict], None]

__all__ = [
    "connect",
    "dask_map",
    "plan_batches",
    "run_configs",
    "run_dask",
    "run_executor",
    "run_local",
]


def run_configs(
    configs: Sequence[dict],
    *,
    threads: int | None = 1,
    on_outcome: Callable[[int, dict], None] | None = None,
) -> list[dict]:
    """Simulate config dicts (as read from TOML) in one batch; one outcome dict each.

    Parameters
    ----------
    configs : sequence of dict
        Config tables, as for ``auvtrack run``.
    threads : int, optional
        Threads of the batch; 1 (the default) is safe to call from several threads at once.
    on_outcome : callable, optional
        ``on_outcome(i, outcome)`` as each case finishes, in the calling thread.

    Returns
    -------
    list of dict
        In the order of ``configs``; see :func:`auvtrack.runs.run_batch`.
    """
    return run_batch([{"config": c} for c in configs], threads=threads, on_outcome=on_outcome)


def _report(cases: Sequence, engine: Engine, on_result: OnResult) -> None:
    cases = list(cases)
    with engine:
        for i, outcome in engine.run([{"config": c.config} for c in cases]):
            on_result(cases[i], outcome)


def run_local(cases: Sequence, *, threads: int | None, on_result: OnResult) -> None:
    """Run sweep cases (with ``.config``) on threads of this process, reporting each."""
    _report(cases, Engine(threads), on_result)


def run_executor(cases: Sequence, executor, *, on_result: OnResult, slots: int = 1) -> None:
    """Run sweep cases in batches on a ``concurrent.futures.Executor``."""
    _report(cases, Engine(slots, executor), on_result)


def run_dask(cases: Sequence, scheduler, *, on_result: OnResult, retries: int = 2) -> None:
    """Run sweep cases in batches on a Dask cluster, reporting each batch as it finishes.

    ``scheduler``: ``tcp://host:8786``, ``local:N`` (a LocalCluster of N single-threaded
    worker processes, closed at the end) or a ``distributed.Client``. ``retries``: reruns
    of a batch that raised on a worker.
    """
    _report(cases, Engine(scheduler=scheduler, retries=retries), on_result)
