"""A campaign's log, ``samples.jsonl``: the face of :class:`auvtrack.io.CaseLog` kept for
old callers.

A campaign records its cases in the one case log of every stack of many runs
(:mod:`auvtrack.io.caselog`, opened by :func:`auvtrack.campaign.runner.case_folder`):
each finished case is one line, written with a single ``write`` of the whole line and
then fsync'ed, so after a crash the file holds every case that was reported finished,
plus at most one torn last line. :func:`read_log` repairs the log as a resume does: it
drops that torn line and unreadable lines, keeps one row per key (a final row over one
that should run again, else the later) and rewrites the file clean. A folder is held by
one writer at a time (:func:`lock_folder`).
"""

from __future__ import annotations

from pathlib import Path

from ..io import CaseLog, FolderLock, json_clean, write_bytes, write_text

__all__ = ["append_line", "read_log", "lock_folder", "json_safe", "atomic_write"]


def json_safe(row: dict) -> dict:
    """NaN and inf -> None (strict JSON), as every auvtrack file writes them."""
    return json_clean(row)


def _log(path: Path, key: tuple[str, ...] = ("sample", "controller")) -> CaseLog:
    path = Path(path)
    return CaseLog(path.parent, [], name=path.name, csv=None, key=key)


def append_line(path: Path, row: dict) -> None:
    """Append one JSON line and make it durable before returning."""
    _log(path).append([row])


def read_log(path: Path, key: tuple[str, ...]) -> tuple[list[dict], int]:
    """Rows of the log, one per ``key``, and the number of lines dropped (torn, unreadable
    or duplicate); the file is rewritten clean when anything was dropped."""
    rows, repair = _log(path, tuple(key)).load()
    return list(rows.values()), repair.dropped


def lock_folder(folder: Path) -> FolderLock:
    """The output folder's lock (:class:`auvtrack.io.FolderLock`, re-entrant in a process):
    a second writer gets a one-line :class:`ConfigError` at once instead of interleaving rows."""
    return FolderLock(folder, field="--out", what="auvtrack campaign")


def atomic_write(path: Path, data: bytes | str) -> Path:
    """Write ``path`` through a temporary file in the same folder, fsync and rename."""
    return write_text(path, data) if isinstance(data, str) else write_bytes(path, data)
