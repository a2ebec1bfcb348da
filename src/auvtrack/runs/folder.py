"""The output folder of many runs: one lock, one definition file, one case log, resume.

A sweep (``sweep.json`` + ``cases.jsonl``/``cases.csv``) and a campaign
(``campaign.json`` + ``samples.jsonl``) keep their rows the same way. While the folder
is open it is locked (:class:`~auvtrack.io.FolderLock`: a second writer is refused at
once). Opening it:

- with ``resume``: a definition file that differs from this run's definition is refused
  (a :class:`ConfigError` naming the keys that differ), and so is a log without its
  definition file (nothing says which study its rows answer), so two studies never mix
  in one log; the log is repaired and loaded (:meth:`~auvtrack.io.CaseLog.load`: a torn last
  line, unreadable lines and duplicate rows dropped, each said in a note), and its rows
  that are not final (:func:`~auvtrack.io.is_final`: an error not caused by the config)
  or that the folder does not ``accept`` (a row missing its columns) are removed, so
  those cases run again;
- without: the log is emptied;

then the definition is written. What is left to run is every case whose key has no
final row.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .._validation import ConfigError
from ..io import CaseLog, FolderLock, LogRepair, is_final, write_json

__all__ = ["CaseFolder", "Opened"]


@dataclass
class Opened:
    """An open folder: its log, the final rows already in it by case, what was repaired."""

    log: CaseLog
    done: dict = field(default_factory=dict)
    repair: LogRepair = field(default_factory=LogRepair)


@dataclass(frozen=True)
class CaseFolder:
    """A folder of many runs.

    Parameters
    ----------
    path : Path
        The folder (created when opened).
    log : callable
        ``log(path) -> CaseLog``: the case log of the folder (its file names, columns and
        case key).
    definition_name : str
        File of the run's definition, e.g. ``sweep.json``.
    what : str
        What the folder holds, for messages: ``"sweep"``, ``"campaign"``.
    field : str
        How the folder is named in a refusal: ``"out"``, ``"--out"``.
    accept : callable, optional
        ``accept(row) -> bool``: False for a final row that is not a row of this kind of
        folder (columns missing or of the wrong type); it runs again.
    """

    path: Path
    log: Callable[[Path], CaseLog]
    definition_name: str
    what: str
    field: str = "--out"
    accept: Callable[[dict], bool] | None = None

    @property
    def definition_path(self) -> Path:
        return self.path / self.definition_name

    def lock(self, doing: str | None = None) -> FolderLock:
        """The folder's lock (re-entrant in this process: the CLI may hold it already)."""
        return FolderLock(self.path, field=self.field, what=doing or f"auvtrack {self.what}")

    @contextmanager
    def opened(
        self, definition: dict, *, resume: bool, note: Callable[[str], None] | None = None
    ) -> Iterator[Opened]:
        """Lock the folder, check and write the definition, load (``resume``) or empty the
        log; yields an :class:`Opened`; the lock is released at the end of the block."""
        self.path.mkdir(parents=True, exist_ok=True)
        with self.lock():
            yield self._open(definition, resume, note or (lambda line: None))

    def _open(self, definition: dict, resume: bool, note: Callable[[str], None]) -> Opened:
        definition = json.loads(json.dumps(definition))  # as it reads back from the file
        log = self.log(self.path)
        opened = Opened(log)
        if resume:
            self._check_definition(definition, log)
            rows, opened.repair = log.load()
            for line in opened.repair.messages(log.jsonl):
                note(line)
            final = {k: r for k, r in rows.items() if is_final(r)}
            accept = self.accept or (lambda row: True)
            opened.done = {k: r for k, r in final.items() if accept(r)}
            retry, malformed = len(rows) - len(final), len(final) - len(opened.done)
            if retry:
                note(
                    f"{log.jsonl}: {retry} case(s) failed for a reason other than their "
                    f"config; running them again"
                )
            if malformed:
                note(
                    f"{log.jsonl}: {malformed} row(s) without the columns of a {self.what} "
                    f"row; running those cases again"
                )
            if retry or malformed:
                log.rewrite(opened.done.values())
        else:
            log.clear()
        write_json(self.definition_path, definition)
        return opened

    def _check_definition(self, definition: dict, log: CaseLog) -> None:
        path = self.definition_path
        if not path.exists():
            if log.jsonl.exists() and log.jsonl.stat().st_size > 0:
                raise ConfigError(
                    f"--resume: {path} is missing, so nothing says which {self.what} the "
                    f"rows of {log.jsonl} belong to; use another --out or drop --resume"
                )
            return
        try:
            old = json.loads(path.read_text())
        except (OSError, ValueError):
            old = None
        if old == definition:
            return
        if isinstance(old, dict):
            keys = sorted(k for k in {*old, *definition} if old.get(k) != definition.get(k))
            differ = f"{', '.join(keys)} differ from {path}"
        else:
            differ = f"{path} is unreadable"
        raise ConfigError(
            f"--resume: {self.path} holds a different {self.what} ({differ}); use another "
            f"--out or drop --resume"
        )
