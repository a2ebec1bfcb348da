"""Worker processes that die with their parent, and signals that end a sweep cleanly.

A sweep's workers are spawned processes of ~175 MB each. If the main process
is killed (SIGKILL, the OOM killer, a closed terminal) nothing tells them, and
they would run on for minutes holding memory and the caller's stdout pipe.
Each worker therefore, in its initializer:

* asks Linux to SIGKILL it when its parent dies (``prctl(PR_SET_PDEATHSIG)``,
  via ctypes), which reaches it even inside compiled code that holds the GIL;
* checks at once that its parent is still the process that started it (it may
  have died before the ``prctl``);
* starts a daemon thread that polls ``os.getppid()`` every half second and
  exits when the parent is gone: the fallback on systems without prctl.

A caveat of ``PR_SET_PDEATHSIG``: it fires when the *thread* that spawned the
worker ends, so a pool must be fed from a thread that outlives it (the main
thread, as in :func:`auvtrack.sweep.run_sweep`; ProcessPoolExecutor spawns
workers in the submitting thread for the spawn start method).

Workers ignore SIGINT: Ctrl-C in a terminal reaches the whole process group,
and only the parent should react (it records what finished, stops the
workers, and says how to resume). :func:`terminate_on_signals` turns SIGTERM
into the same interruption as SIGINT in the parent.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
import time
from concurrent.futures import Executor, ProcessPoolExecutor
from multiprocessing import get_context

__all__ = ["worker_init", "process_pool", "stop_pool", "Interrupted", "terminate_on_signals"]

_PR_SET_PDEATHSIG = 1
WATCH_PERIOD = 0.5
"""Seconds between the fallback watchdog's checks of the parent."""


def _set_parent_death_signal() -> bool:
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):  # pragma: no cover - no libc prctl
        return False


def _watch_parent(parent_pid: int) -> None:
    while True:
        time.sleep(WATCH_PERIOD)
        if os.getppid() != parent_pid:
            os._exit(1)


def worker_init(parent_pid: int) -> None:
    """Initializer of every sweep worker: die with ``parent_pid``; leave SIGINT to it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _set_parent_death_signal()
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    threading.Thread(
        target=_watch_parent, args=(parent_pid,), daemon=True, name="auvtrack-parent-watch"
    ).start()


def process_pool(workers: int) -> ProcessPoolExecutor:
    """A spawn-context pool of ``workers`` processes that die with this one."""
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=get_context("spawn"),
        initializer=worker_init,
        initargs=(os.getpid(),),
    )


def stop_pool(pool: Executor) -> None:
    """Cancel what has not started and kill the workers now (an interrupted sweep)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.kill()
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(timeout=5)


class Interrupted(KeyboardInterrupt):
    """The run was stopped by SIGINT or SIGTERM; ``signal_name`` says which."""

    def __init__(self, signal_name: str = "SIGINT"):
        super().__init__(signal_name)
        self.signal_name = signal_name


@contextlib.contextmanager
def terminate_on_signals():
    """Inside the block, SIGTERM raises :class:`Interrupted` in the main thread, as SIGINT
    raises KeyboardInterrupt. Outside the main thread this changes nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_term(signum, frame):
        raise Interrupted("SIGTERM")

    previous = signal.signal(signal.SIGTERM, on_term)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
