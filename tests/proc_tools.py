"""Helpers of the subprocess tests: descendants of a process, read from /proc (or psutil),
and what a subprocess needs to be stopped by a signal as a user's command is."""

from __future__ import annotations

import os
import signal
import time

try:
    import psutil
except ImportError:  # psutil is optional: /proc is enough on Linux
    psutil = None

HANG_GUARD = 1800.0
"""Seconds after which a test gives up waiting on a subprocess: a guard against a hang only.

Every wait returns on an event it observes (a line in a log, a file, the process's exit), so a
loaded machine makes a test slower, never red; a cold compile under load stays far below it."""


def default_sigint() -> None:
    """``preexec_fn`` of a subprocess that a test sends SIGINT: SIGINT's default action, so
    that Python installs its KeyboardInterrupt handler at start-up.

    A test run started in the background of a shell without job control (``cmd &`` in a
    script) inherits SIGINT ignored, and Python keeps a SIGINT ignored at its start ignored:
    the command under test would never see the Ctrl-C the test sends, and finish instead."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def children(pid: int) -> list[int]:
    """Direct children of ``pid``."""
    if psutil is not None:
        try:
            return [c.pid for c in psutil.Process(pid).children()]
        except psutil.NoSuchProcess:
            return []
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as fh:
                fields = fh.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(entry))
    return out


def cmdline(pid: int) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def alive(pid: int) -> bool:
    """Running (a zombie waiting for its reaper counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            state = fh.read().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def wait_for(predicate, timeout: float, period: float = 0.05):
    """Poll ``predicate`` until it returns something true or ``timeout`` seconds pass."""
    end = time.monotonic() + timeout
    while True:
        value = predicate()
        if value or time.monotonic() > end:
            return value
        time.sleep(period)


def study_trials(db) -> list[tuple[str, int]] | None:
    """The trials of the Optuna study file ``db`` as (state, number of parameters), read
    with sqlite read-only, or None while the file or its tables do not exist yet.

    A test watching a study another process writes reads it this way: opening it with
    optuna's storage would create the schema of a new file, a second writer the test does
    not mean."""
    import sqlite3

    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
            return list(
                con.execute(
                    "SELECT t.state, (SELECT COUNT(*) FROM trial_params p "
                    "WHERE p.trial_id = t.trial_id) FROM trials t ORDER BY t.number"
                )
            )
    except sqlite3.Error:
        return None
