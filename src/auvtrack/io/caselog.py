"""The append-only record of many runs: one JSON line per finished case, and a CSV view.

Every stack of many runs (a sweep, a campaign, a tuner's evaluation) records its
cases here. A sweep's ``cases.jsonl`` is the truth; ``cases.csv`` holds the same rows
for a spreadsheet and is rebuilt from the JSON lines whenever the log is loaded to
resume. A campaign's ``samples.jsonl`` has no CSV view while it runs (its report
writes one) and names a case by two columns, ``("sample", "controller")``. Each
append is one ``write`` of whole lines followed by ``fsync``, so after a crash the
file holds every case that was reported finished, plus at most one torn last line
(a power cut or a full disk in the middle of a write).

:meth:`CaseLog.load` (used by ``--resume`` and ``auvtrack sweep --repair``)
makes the log clean again and says what it did: it drops the torn last line
and any other line that is not a JSON record, and keeps one row per case (two
writers before the folder lock existed could record a case twice). Which row
of a case is kept: a *final* one (:func:`is_final`) over one that should be
run again, and the later of two equals. A case is named by its ``key`` columns
(``"case"`` for a sweep); a line without them is unreadable.

The folder lock (:class:`~auvtrack.io.FolderLock`) is the caller's: a
CaseLog assumes it is the only writer.
"""

from __future__ import annotations

import json
import os
from collections.abc import Hashable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .atomic import fsync_folder, write_text
from .tables import csv_text, json_clean

__all__ = ["CaseLog", "LogRepair", "is_final"]


def is_final(row: dict) -> bool:
    """True when a recorded case needs no rerun.

    A case is final when it ran (``status`` "ok" or "diverged") or failed
    because of its config (an ``error`` whose message starts with
    ``ConfigError``: running it again gives the same error). Any other error
    (a cache file vanishing while compiling, a worker killed, memory) may
    pass the next time, so ``--resume`` runs it again.
    """
    status = row.get("status")
    if status in ("ok", "diverged"):
        return True
    return status == "error" and str(row.get("message", "")).startswith("ConfigError")


@dataclass
class LogRepair:
    """What :meth:`CaseLog.load` changed in the log."""

    torn_line: bool = False  # a partial last line was dropped
    bad_lines: list[int] = field(default_factory=list)  # other unreadable lines (1-based)
    duplicates: int = 0  # rows dropped because their case was recorded twice

    @property
    def changed(self) -> bool:
        return self.torn_line or bool(self.bad_lines) or self.duplicates > 0

    @property
    def dropped(self) -> int:
        """Lines dropped in all: the torn one, the unreadable ones and the duplicates."""
        return int(self.torn_line) + len(self.bad_lines) + self.duplicates

    def messages(self, path: Path) -> list[str]:
        """One line per repair, for the user."""
        out = []
        if self.torn_line:
            out.append(
                f"{path}: dropped a torn last line (a write cut short); that case runs again"
            )
        if self.bad_lines:
            out.append(
                f"{path}: dropped {len(self.bad_lines)} unreadable line(s) "
                f"(line {', '.join(map(str, self.bad_lines[:5]))}"
                f"{', ...' if len(self.bad_lines) > 5 else ''})"
            )
        if self.duplicates:
            out.append(
                f"{path}: removed {self.duplicates} duplicate row(s) of cases recorded twice"
            )
        return out


class CaseLog:
    """``cases.jsonl`` + ``cases.csv`` in ``folder``, with ``columns`` the CSV header.

    Parameters
    ----------
    folder : path-like
        An existing folder (locked by the caller).
    columns : sequence of str
        CSV columns, in order; every row has the ``key`` columns.
    fsync : bool
        fsync after every append (default): a reported case survives a power cut.
    name : str
        File name of the JSON lines (default ``cases.jsonl``).
    csv : str or None
        File name of the CSV view (default ``cases.csv``); None keeps no CSV view.
    key : sequence of str
        The columns that name a case: ``("case",)`` (an int, the default) or several
        (e.g. ``("sample", "controller")``); rows by case are keyed by the one value or
        by the tuple of values.
    """

    JSONL = "cases.jsonl"
    CSV = "cases.csv"

    def __init__(
        self,
        folder,
        columns: Sequence[str],
        *,
        fsync: bool = True,
        name: str = JSONL,
        csv: str | None = CSV,
        key: Sequence[str] = ("case",),
    ):
        self.folder = Path(folder)
        self.columns = list(columns)
        self.fsync = fsync
        self.key = tuple(key)
        if not self.key:
            raise ValueError("key: expected at least one column")
        self.jsonl = self.folder / name
        self.csv: Path | None = None if csv is None else self.folder / csv

    def case_of(self, row: dict) -> Hashable:
        """The case a row records: its ``key`` value(s). Raises KeyError, TypeError or
        ValueError for a row that names no case."""
        if self.key == ("case",):
            return int(row["case"])
        values = tuple(row[k] for k in self.key)
        for v in values:
            if isinstance(v, (dict, list)) or v is None:
                raise TypeError(f"case key {v!r}")
        return values[0] if len(values) == 1 else values

    # --- reading -------------------------------------------------------
    def read(self) -> tuple[list[dict], LogRepair]:
        """Every readable row, one per case, in the order they were recorded; and the repairs
        that needs (nothing on disk changes)."""
        repair = LogRepair()
        try:
            data = self.jsonl.read_bytes()
        except FileNotFoundError:
            return [], repair
        lines = data.split(b"\n")
        if lines and lines[-1] == b"":
            lines.pop()  # the file ends with a newline, as every append does
        elif lines:
            repair.torn_line = True  # the last write did not finish its line
            lines.pop()
        rows: dict[Hashable, dict] = {}
        for number, line in enumerate(lines, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
                case = self.case_of(row)
            except (ValueError, KeyError, TypeError):  # JSONDecodeError is a ValueError
                repair.bad_lines.append(number)
                continue
            if case in rows:
                repair.duplicates += 1
                if is_final(rows[case]) and not is_final(row):
                    continue  # keep the final row over a retryable one
                del rows[case]  # re-insert: the kept row takes the later place
            rows[case] = row
        return list(rows.values()), repair

    def load(self) -> tuple[dict, LogRepair]:
        """Read the log, rewrite it clean when it needed repairs, and rebuild the CSV view.

        Returns the rows by case (see ``key``) and what was repaired.
        """
        rows, repair = self.read()
        if repair.changed:
            self.rewrite(rows)
        elif self.csv is not None and (rows or self.csv.exists()):
            write_text(self.csv, csv_text(rows, self.columns))  # the CSV may lag the JSON
        return {self.case_of(r): r for r in rows}, repair

    # --- writing -------------------------------------------------------
    def clear(self) -> None:
        """Start an empty log (a new sweep in this folder)."""
        for p in (self.jsonl, self.csv):
            if p is not None:
                p.unlink(missing_ok=True)
        fsync_folder(self.folder)

    def rewrite(self, rows: Iterable[dict]) -> None:
        """Replace both files with ``rows``, atomically (each file)."""
        rows = list(rows)
        write_text(self.jsonl, "".join(_json_line(r) for r in rows))
        if self.csv is not None:
            write_text(self.csv, csv_text(rows, self.columns))

    def append(self, rows: Iterable[dict]) -> None:
        """Append finished cases: one write per file, then fsync (see ``fsync``)."""
        rows = list(rows)
        if not rows:
            return
        self._append(self.jsonl, "".join(_json_line(r) for r in rows).encode())
        if self.csv is not None:
            header = not self.csv.exists() or self.csv.stat().st_size == 0
            self._append(self.csv, csv_text(rows, self.columns, header=header).encode())

    def _append(self, path: Path, data: bytes) -> None:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view) :]
            if self.fsync:
                os.fsync(fd)
        finally:
            os.close(fd)


def _json_line(row: dict) -> str:
    return json.dumps(json_clean(row), allow_nan=False) + "\n"
