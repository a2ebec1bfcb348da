"""An advisory lock on an output folder, so two processes never write into one at once.

``auvtrack run``, ``sweep`` (``--resume`` and ``--repair`` included) and
``reproduce`` take an exclusive OS lock (``flock``; ``msvcrt.locking`` on
Windows) on ``DIR/.auvtrack.lock`` before they write anything into ``DIR``.
A second writer does not wait: it is refused at once with one line that names
the holder (:class:`FolderInUse`, a :class:`~auvtrack.ConfigError`, exit 2 in
the CLI). Refusing, not waiting, because a queued writer would overwrite the
first one's results when it finally ran, which is rarely what was meant.

The OS drops the lock when the holder exits, however it exits (even SIGKILL),
so a stale lock file never blocks anyone; the file itself stays (removing it
would race with a process opening it). Inside one process the lock is
re-entrant: ``auvtrack run`` holds it and the library's ``write_run`` takes it
again without deadlocking.

A lock may be *shared* (``shared=True``): holders that mean to work in one folder
together (``auvtrack tune --resume``: processes adding trials to one study) share
it, and an exclusive writer (a new study, which deletes the old one) is refused
while any of them runs, as they are while it runs. :meth:`FolderLock.share` turns
a held exclusive lock into a shared one: a process that took it exclusively knows
it was alone at that moment (e.g. that no other process is running a trial).
"""

from __future__ import annotations

import os
import sys
import threading
from pathlib import Path

from .._validation import ConfigError

__all__ = ["FolderLock", "FolderInUse", "LOCK_NAME"]

LOCK_NAME = ".auvtrack.lock"

if sys.platform == "win32":  # pragma: no cover - exercised on Windows only
    import msvcrt

    def _try_lock(fd: int, shared: bool = False) -> bool:
        # msvcrt has no shared lock: a shared holder excludes everyone, the safe side
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
            return True
        except OSError:
            return False

    def _unlock(fd: int) -> None:
        os.lseek(fd, 0, os.SEEK_SET)
        msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)
else:
    import fcntl

    def _try_lock(fd: int, shared: bool = False) -> bool:
        try:
            fcntl.flock(fd, (fcntl.LOCK_SH if shared else fcntl.LOCK_EX) | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            return False

    def _unlock(fd: int) -> None:
        fcntl.flock(fd, fcntl.LOCK_UN)


class FolderInUse(ConfigError):
    """Another process holds the lock of the output folder."""


# folders this process holds: (st_dev, st_ino) -> [fd, count]
_held: dict[tuple[int, int], list[int]] = {}
_guard = threading.Lock()


class FolderLock:
    """Exclusive, re-entrant (within a process) advisory lock of ``folder``.

    Parameters
    ----------
    folder : path-like
        An existing folder.
    field : str
        How the folder is named in the refusal, e.g. ``"--out"`` or ``"out"``.
    what : str
        What the holder is doing; written into the lock file so a refused
        process can say who holds it.
    shared : bool
        Take a shared lock: other shared holders are let in, an exclusive one is
        refused (default: exclusive).

    Use as a context manager, or :meth:`acquire` / :meth:`release`.
    """

    def __init__(self, folder, *, field: str = "out", what: str = "", shared: bool = False):
        self.folder = Path(folder)
        self.shared = shared
        self.field = field
        self.what = what or " ".join(["auvtrack", *sys.argv[1:2]])
        self._key: tuple[int, int] | None = None

    def acquire(self) -> FolderLock:
        """Take the lock or raise :class:`FolderInUse` at once."""
        st = os.stat(self.folder)
        key = (st.st_dev, st.st_ino)
        with _guard:
            if key in _held:
                _held[key][1] += 1
                self._key = key
                return self
            path = self.folder / LOCK_NAME
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
            if not _try_lock(fd, self.shared):
                holder = _read_holder(fd)
                os.close(fd)
                raise FolderInUse(
                    f"{self.field}: {self.folder} is in use by another auvtrack process"
                    f"{f' ({holder})' if holder else ''}; wait until it ends or choose "
                    f"another {self.field}"
                )
            try:  # who holds it, for the message of the next one
                if not self.shared:  # a shared holder leaves the others' line
                    os.ftruncate(fd, 0)
                os.pwrite(fd, f"pid {os.getpid()}: {self.what}\n".encode(), 0)
            except (OSError, AttributeError):
                pass
            _held[key] = [fd, 1]
            self._key = key
        return self

    def share(self) -> None:
        """Turn the held exclusive lock into a shared one (other shared holders may join)."""
        with _guard:
            if self._key is None or self._key not in _held or self.shared:
                return
            if not _try_lock(_held[self._key][0], True):  # pragma: no cover - never refused
                return
            self.shared = True

    def release(self) -> None:
        """Give the lock back (the last release of this process unlocks)."""
        with _guard:
            if self._key is None or self._key not in _held:
                return
            entry = _held[self._key]
            entry[1] -= 1
            if entry[1] == 0:
                del _held[self._key]
                try:
                    _unlock(entry[0])
                finally:
                    os.close(entry[0])
            self._key = None

    @property
    def held(self) -> bool:
        """True while this object holds the lock."""
        return self._key is not None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def _read_holder(fd: int) -> str:
    try:
        text = os.pread(fd, 200, 0).decode("utf-8", "replace").strip()
    except (OSError, AttributeError):  # no pread on Windows
        return ""
    # shared holders write over each other's line without truncating: the first line is
    # the last one written
    return text.splitlines()[0] if text else ""
