"""The runs of a reproduction on worker processes, each handed over as it finishes.

The runs of :data:`~.runs.RUNS` are independent: :class:`RunPool` runs :func:`~.runs.run_one`
on a pool of worker processes (:func:`auvtrack._workers.process_pool`, the sweeps' pool:
spawned, they die with this process and leave SIGINT to it), or in this process with one
worker. A worker imports :mod:`.runs` only (the simulator, not the figures), and sends a
Result back only when the reproduction keeps it (the paper's figures, the closer reading):
the others' time series stay in the worker.

Each finished run is handed to ``on_done(index, record)`` as soon as it finishes, in the
pool's result thread, so that its record is written (and the progress bar advances) while
this process draws figures; :meth:`RunPool.finished` then yields ``(index, record,
Result or None)`` in finishing order, every record already handed over.
"""

from __future__ import annotations

import functools
import os
import queue
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor

from .._workers import process_pool
from .runs import RunSpec, run_one

__all__ = ["RunPool", "run_kept"]

OnDone = Callable[[int, dict], None]


def run_kept(spec: RunSpec, duration: float, seed: int, t0: float, keep: bool):
    """:func:`~.runs.run_one` of ``spec``; its Result only when ``keep`` (a worker's answer:
    a Result of 90,001 samples pickled back costs about 30 MB)."""
    rec, res = run_one(spec, duration=duration, seed=seed, t0=t0)
    return rec, (res if keep else None)


class RunPool:
    """Runs specs of one reproduction (its ``duration``, ``seed`` and IAE window ``t0``).

    Parameters
    ----------
    workers : int, optional
        Worker processes; default the number of CPUs. 1 runs everything in this process,
        one run after another, each when :meth:`finished` asks for it.
    duration, seed, t0 : float, int, float
        As for :func:`~.runs.run_one`.
    """

    def __init__(self, workers: int | None, *, duration: float, seed: int, t0: float):
        n = workers if workers is not None else (os.cpu_count() or 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"workers: expected a positive integer, got {workers!r}")
        self.workers = n
        self._args = (duration, seed, t0)
        self._pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> RunPool:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Stop the worker processes: the runs not started are cancelled, those running
        finish (a fraction of a second each) and their records are written.

        Not killed as a sweep's workers are (:func:`auvtrack._workers.stop_pool`): a worker
        killed while it sends a Result back (30 MB) leaves the pool's result thread waiting
        for the rest of the message, and the interpreter waits for that thread at exit."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = process_pool(self.workers)
        return self._pool

    def finished(
        self, specs: Sequence[RunSpec], keep: Sequence[bool], on_done: OnDone
    ) -> Iterator[tuple[int, dict, object]]:
        """``(index, record, Result or None)`` of every spec, as each finishes.

        ``keep[i]``: whether spec ``i``'s Result comes back (else None). ``on_done(index,
        record)`` has been called for a run before it is yielded; with worker processes
        it is called in the pool's result thread as each run finishes, whatever this
        thread is doing. An error of ``on_done`` or of a worker is raised here.
        """
        if self.workers == 1:
            for i, spec in enumerate(specs):
                rec, res = run_kept(spec, *self._args, keep[i])
                on_done(i, rec)
                yield i, rec, res
            return
        done: queue.Queue = queue.Queue()

        def hand_over(i: int, fut: Future) -> None:
            try:
                rec, res = fut.result()
                on_done(i, rec)
            except BaseException as exc:  # noqa: BLE001 - raised in the reading thread
                done.put((i, exc, None))
                return
            done.put((i, rec, res))

        pool = self._executor()
        for i, spec in enumerate(specs):
            fut = pool.submit(run_kept, spec, *self._args, keep[i])
            fut.add_done_callback(functools.partial(hand_over, i))
        for _ in specs:
            i, rec, res = done.get()
            if isinstance(rec, BaseException):
                raise rec
            yield i, rec, res

    def one(self, spec: RunSpec) -> tuple[dict, object]:
        """``(record, Result)`` of one more run (the closer reading's), waited for."""
        if self.workers == 1:
            return run_kept(spec, *self._args, True)
        return self._executor().submit(run_kept, spec, *self._args, True).result()
