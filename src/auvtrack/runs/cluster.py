"""Batches of cases on a Dask cluster: the connection and the map.

A scheduler is an address such as ``tcp://host:8786`` (a running ``dask scheduler``),
``local:N`` for a ``LocalCluster`` of N single-threaded worker processes (for trying
it), or a ``distributed.Client`` given as is. A worker that dies mid-batch has its batch
rerun on another worker by the scheduler; outcomes come back as each batch finishes.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Callable, Iterator, Sequence
from urllib.parse import urlsplit
from uuid import uuid4

from .._validation import ConfigError
from .outcome import error_outcome

__all__ = ["CONNECT_TIMEOUT_S", "MAX_LOCAL_WORKERS_PER_CPU", "connect", "dask_map"]

CONNECT_TIMEOUT_S = 10.0
"""Seconds to reach a scheduler, its handshake included."""

MAX_LOCAL_WORKERS_PER_CPU = 4
"""``local:N`` starts N worker processes on this machine: more than a few per CPU only
queue on the cores (and each process holds its own interpreter and JIT cache), while a
count like 100000 forks until the machine stalls."""


def _probe(text: str) -> None:
    """Refuse an address where no Dask scheduler answers, within :data:`CONNECT_TIMEOUT_S`.

    distributed's own timeout does not cover its handshake (a port that speaks HTTP held
    the Client over 90 s) and retries a refused connection until it runs out (15 s). A
    scheduler writes its handshake as soon as a connection opens, so a plain socket that
    connects and reads a first byte tells a scheduler from a closed port or another
    server; only ``tcp://`` addresses (and bare ``host:port``) are probed this way.
    """
    url = urlsplit(text if "://" in text else f"tcp://{text}")
    if url.scheme != "tcp":
        return
    try:
        host, port = url.hostname, url.port
    except ValueError:
        host, port = None, None
    if not host or port is None:
        raise ConfigError(f"--scheduler: expected tcp://HOST:PORT, got {text!r}")
    try:
        with socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S) as sock:
            sock.settimeout(CONNECT_TIMEOUT_S)
            first = sock.recv(1)
    except TimeoutError:
        raise ConfigError(
            f"--scheduler: {text!r} is not a Dask scheduler (it sent no handshake within "
            f"{CONNECT_TIMEOUT_S:g} s)"
        ) from None
    except OSError as exc:
        raise ConfigError(
            f"--scheduler: cannot reach a Dask scheduler at {text!r} "
            f"({exc.strerror or type(exc).__name__})"
        ) from None
    if not first:
        raise ConfigError(
            f"--scheduler: {text!r} is not a Dask scheduler (it closed the connection)"
        )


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
        limit = (os.cpu_count() or 1) * MAX_LOCAL_WORKERS_PER_CPU
        if n > limit:
            raise ConfigError(
                f"--scheduler: local:N at most {limit} workers on this machine "
                f"({MAX_LOCAL_WORKERS_PER_CPU} per CPU), got {text!r}"
            )
        cluster = distributed.LocalCluster(
            n_workers=n, threads_per_worker=1, dashboard_address=None
        )
        client = distributed.Client(cluster)
        return client, [client, cluster]
    _probe(text)
    try:
        client = distributed.Client(text, timeout=CONNECT_TIMEOUT_S)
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
