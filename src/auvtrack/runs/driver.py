"""Cases in, rows out: run what is left of a list of cases on an engine, logging each row.

A sweep and a campaign differ in how they expand their cases and summarise their
rows; the middle is this one loop. Each case has a key (its name in the log), a
payload (what the engine runs) and a row (what its outcome becomes). Cases whose key
already has a final row (a resumed folder) are skipped; every other case runs on the
:class:`~.engine.Engine`, and its row is appended to the log (one durable line) as soon
as it comes back.

SIGINT, and SIGTERM in the main thread (:func:`~auvtrack._workers.terminate_on_signals`),
stop the loop with :class:`RunInterrupted`, which says how many cases are recorded; a
process pool that died stops it with :class:`RunAborted`. Either way every row reported
is in the log, and resuming finishes the rest.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from .._workers import Interrupted, terminate_on_signals
from ..io import CaseLog
from .engine import Engine

__all__ = ["RunAborted", "RunInterrupted", "run_cases"]


class RunInterrupted(Interrupted):
    """Many runs stopped by SIGINT or SIGTERM: what finished is recorded; resume finishes."""

    def __init__(self, signal_name: str, finished: int, total: int, log: Path | None = None):
        super().__init__(signal_name)
        self.finished, self.total, self.log = finished, total, log

    def __str__(self) -> str:
        where = f", recorded in {self.log}" if self.log is not None else ""
        return (
            f"interrupted by {self.signal_name}: {self.finished} of {self.total} cases "
            f"finished{where}"
        )


class RunAborted(RuntimeError):
    """The worker processes died (killed, out of memory); what finished is recorded."""


def run_cases(
    cases: Sequence[Any],
    engine: Engine,
    *,
    key: Callable[[Any], Hashable],
    payload: Callable[[Any], dict],
    row: Callable[[Any, dict], dict],
    log: CaseLog | None = None,
    done: dict | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """Run the cases without a row in ``done``; returns every row by key (``done``'s too).

    Parameters
    ----------
    cases : sequence
        All cases of the run, in any form the three callables read.
    engine : Engine
        Where the cases run.
    key, payload, row : callable
        ``key(case)``: its name in the log; ``payload(case)``: the dict the engine runs;
        ``row(case, outcome)``: the row recorded.
    log : CaseLog, optional
        Each row is appended to it as it comes back.
    done : dict, optional
        Rows already recorded, by key: those cases do not run.
    progress : callable, optional
        ``progress(rows, cases)`` after each row.

    Raises
    ------
    RunInterrupted
        SIGINT or SIGTERM; the rows so far are recorded.
    RunAborted
        The engine's process pool died; the rows so far are recorded.
    """
    rows: dict = dict(done or {})
    todo = [c for c in cases if key(c) not in rows]
    total = len(cases)
    try:
        with terminate_on_signals():
            for i, outcome in engine.run([payload(c) for c in todo]):
                case = todo[i]
                line = row(case, outcome)
                rows[key(case)] = line
                if log is not None:
                    log.append([line])
                if progress is not None:
                    progress(len(rows), total)
    except BrokenProcessPool:
        raise RunAborted(
            "the worker processes died (killed, or out of memory); the finished cases are "
            "recorded, run again with --resume to finish"
        ) from None
    except KeyboardInterrupt as exc:
        raise RunInterrupted(
            getattr(exc, "signal_name", "SIGINT"),
            len(rows),
            total,
            None if log is None else log.jsonl,
        ) from None
    return rows
