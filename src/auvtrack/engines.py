"""Where the cases of a sweep run: threads of this process, any Executor, or a Dask cluster.

Every engine runs its cases through :func:`run_configs` (parse each config, build its
scenario, :func:`~auvtrack.sim.simulate_batch` them), so a case's row is the same number
for number whichever engine ran it:

- :func:`run_local`: one compiled call per controller kind, the cases spread over
  ``threads`` numba threads of this process; rows reported as each case finishes.
- :func:`run_executor`: batches of cases submitted to a ``concurrent.futures.Executor``.
- :func:`run_dask`: batches of cases submitted to a Dask ``distributed`` scheduler (an
  address such as ``tcp://host:8786``, ``local:N`` for a ``LocalCluster`` of N worker
  processes, or a ``distributed.Client``). A worker that dies mid-batch has its batch
  rerun on another worker by the scheduler; rows are reported as each batch finishes.

An outcome is a dict with ``status`` ("ok", "diverged" or "error"), ``t_stop``,
``message`` and every metric of :data:`auvtrack.sim.accumulate.METRICS`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any
from uuid import uuid4

from ._validation import ConfigError

OnResult = Callable[[Any, dict], None]


def _error(exc: BaseException) -> dict:
    return {"status": "error", "message": f"{type(exc).__name__}: {exc}"}


def _scenarios(configs: Sequence[dict]):
    """(scenarios, t0s, positions) of the configs that build; outcomes of those that don't."""
    from .config import build_scenario, parse_config

    scenarios, t0s, where, failed = [], [], [], {}
    for i, config in enumerate(configs):
        try:
            cfg = parse_config(config)
            scenarios.append(build_scenario(cfg))
            t0s.append(cfg.metrics.t0)
            where.append(i)
        except Exception as exc:  # noqa: BLE001 - a sweep records and goes on
            failed[i] = _error(exc)
    return scenarios, t0s, where, failed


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
        In the order of ``configs``. A config that fails to build, or a batch that fails
        unexpectedly, gives ``status = "error"`` and the error in ``message``.
    """
    from .sim import simulate_batch

    configs = list(configs)
    out: list = [None] * len(configs)
    scenarios, t0s, where, failed = _scenarios(configs)
    for i, outcome in failed.items():
        out[i] = outcome
        if on_outcome is not None:
            on_outcome(i, outcome)
    if scenarios:

        def done(j, row):
            out[where[j]] = row
            if on_outcome is not None:
                on_outcome(where[j], row)

        try:
            simulate_batch(scenarios, threads=threads, t0=t0s, on_case=done)
        except Exception as exc:  # noqa: BLE001 - the cases not yet reported are errors
            for j, i in enumerate(where):
                if out[i] is None:
                    done(j, _error(exc))
    return out


def run_local(cases: Sequence, *, threads: int | None, on_result: OnResult) -> None:
    """Run sweep cases (with ``.config``) on threads of this process, reporting each."""
    cases = list(cases)
    if cases:
        run_configs(
            [c.config for c in cases],
            threads=threads,
            on_outcome=lambda i, outcome: on_result(cases[i], outcome),
        )


def plan_batches(cases: list, slots: int, max_size: int = 16) -> list[list]:
    """Consecutive batches of at most ``max_size``, about four per slot (so a slow or lost
    one costs little)."""
    if not cases:
        return []
    size = max(1, min(max_size, math.ceil(len(cases) / (4 * max(slots, 1)))))
    return [cases[i : i + size] for i in range(0, len(cases), size)]


def run_executor(cases: Sequence, executor, *, on_result: OnResult, slots: int = 1) -> None:
    """Run sweep cases in batches on a ``concurrent.futures.Executor``."""
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    futures = {
        executor.submit(run_configs, [c.config for c in batch]): batch
        for batch in plan_batches(list(cases), slots)
    }
    for fut in as_completed(futures):
        batch = futures[fut]
        try:
            outcomes = fut.result()
        except BrokenProcessPool:
            raise  # the pool is gone: the caller stops (nothing more will come back)
        except Exception as exc:  # noqa: BLE001 - this batch failed; the sweep goes on
            outcomes = [_error(exc)] * len(batch)
        for case, outcome in zip(batch, outcomes, strict=True):
            on_result(case, outcome)


def connect(scheduler):
    """(client, things to close) for an address, ``local:N`` or a Client given as is.

    Raises :class:`ConfigError` naming ``--scheduler`` when distributed is missing, the
    text is not an address or ``local:N``, or no scheduler answers at the address.
    """
    try:
        import distributed
    except ImportError:
        raise ConfigError(
            "--scheduler: needs dask's distributed package; install it with "
            'pip install "auvtrack[dask]"'
        ) from None
    if isinstance(scheduler, distributed.Client):
        return scheduler, []
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise ConfigError(f"--scheduler: expected an address or local:N, got {scheduler!r}")
    text = scheduler.strip()
    if text == "local" or text.startswith("local:"):
        n_text = text.partition(":")[2] or "1"
        try:
            n = int(n_text)
        except ValueError:
            n = 0
        if n < 1:
            raise ConfigError(f"--scheduler: local:N needs a positive worker count, got {text!r}")
        cluster = distributed.LocalCluster(
            n_workers=n, threads_per_worker=1, dashboard_address=None
        )
        client = distributed.Client(cluster)
        return client, [client, cluster]
    try:
        client = distributed.Client(text, timeout=10)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(
            f"--scheduler: cannot reach a Dask scheduler at {text!r} ({type(exc).__name__}: {exc})"
        ) from None
    return client, [client]


def dask_map(fn, batches: Sequence[list], scheduler, *, retries: int = 2):
    """``fn(batch)`` for every batch on a Dask cluster; ``(batch index, outcomes)`` as each
    finishes, in finishing order.

    ``fn`` takes a list and returns a list of outcome dicts of the same length (it runs on
    a worker, so it must be importable there). A batch that raised on every retry, or
    whose workers died too often (``KilledWorker``), gives ``status = "error"`` outcomes;
    a batch whose worker died is rerun by the scheduler on another worker first.
    """
    from distributed import as_completed

    client, to_close = connect(scheduler)
    try:
        futures = {}
        for b, batch in enumerate(batches):
            fut = client.submit(
                fn, list(batch), pure=False, retries=retries, key=f"auvtrack-{b}-{uuid4().hex}"
            )
            futures[fut] = b
        for fut in as_completed(list(futures)):
            b = futures.pop(fut)
            try:
                outcomes = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after every retry
                outcomes = [_error(exc)] * len(batches[b])
            yield b, outcomes
    finally:
        for thing in to_close:
            thing.close()


def run_dask(cases: Sequence, scheduler, *, on_result: OnResult, retries: int = 2) -> None:
    """Run sweep cases in batches on a Dask cluster, reporting each batch as it finishes.

    Parameters
    ----------
    cases : sequence of sweep cases (with ``.config``)
    scheduler : str or distributed.Client
        ``tcp://host:8786`` (a running ``dask scheduler``), ``local:N`` (a LocalCluster of
        N single-threaded worker processes, closed at the end), or a Client.
    on_result : callable
        ``on_result(case, outcome)`` in this thread, as each batch arrives.
    retries : int
        Reruns of a batch that raised on a worker. A batch whose worker died is rerun by
        the scheduler anyway (up to its ``allowed-failures``).
    """
    client, to_close = connect(scheduler)
    try:
        batches = plan_batches(list(cases), max(1, sum(client.nthreads().values())))
        configs = [[c.config for c in batch] for batch in batches]
        for b, outcomes in dask_map(run_configs, configs, client, retries=retries):
            for case, outcome in zip(batches[b], outcomes, strict=True):
                on_result(case, outcome)
    finally:
        for thing in to_close:
            thing.close()


__all__ = ["connect", "dask_map", "run_configs", "run_dask", "run_executor", "run_local"]
