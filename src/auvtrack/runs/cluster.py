"""Batches of cases on a Dask cluster: the connection and the map.

A scheduler is an address such as ``tcp://host:8786`` (a running ``dask scheduler``),
``local:N`` for a ``LocalCluster`` of N single-threaded worker processes (for trying
it), or a ``distributed.Client`` given as is. A worker that dies mid-batch has its batch
rerun on another worker by the scheduler; outcomes come back as each batch finishes.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from uuid import uuid4

from .._validation import ConfigError
from .outcome import error_outcome

__all__ = ["connect", "dask_map"]


def connect(scheduler):
    """(client, things to close) for an address, ``local:N`` or a Client given as is.

    Raises :class:`ConfigError` naming ``--scheduler`` when distributed is missing, the
    text is not an address or ``local:N``, or no scheduler answers at the address.
    """
    try:
        import distributed  # deferred: optional (auvtrack[dask]) and slow to import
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


def dask_map(
    fn: Callable[..., list],
    batches: Sequence[list],
    scheduler,
    *,
    args: tuple = (),
    retries: int = 2,
) -> Iterator[tuple[int, list[dict]]]:
    """``fn(batch, *args)`` for every batch on a Dask cluster; ``(batch index, outcomes)``
    as each finishes, in finishing order.

    ``fn`` takes a list (and ``args``) and returns a list of outcome dicts of the same
    length; it and ``args`` run on a worker, so they must be importable there. A batch
    that raised on every retry, or whose workers died too often (``KilledWorker``), gives
    ``status = "error"`` outcomes; a batch whose worker died is rerun by the scheduler on
    another worker first.
    """
    from distributed import as_completed  # deferred: optional (auvtrack[dask])

    client, to_close = connect(scheduler)
    try:
        futures = {}
        for b, batch in enumerate(batches):
            fut = client.submit(
                fn,
                list(batch),
                *args,
                pure=False,
                retries=retries,
                key=f"auvtrack-{b}-{uuid4().hex}",
            )
            futures[fut] = b
        for fut in as_completed(list(futures)):
            b = futures.pop(fut)
            try:
                outcomes = fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker after every retry
                outcomes = [error_outcome(exc)] * len(batches[b])
            yield b, outcomes
    finally:
        for thing in to_close:
            thing.close()
