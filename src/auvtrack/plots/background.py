"""A run's figures drawn in forked processes while the caller writes the rest of the run.

``auvtrack run`` spends most of its wall time on its ten figures (about 2.3 s of CPU for the
paper run, against 0.2 s for the compiled loop), on a machine with two cores. So the command
forks a drawing process before it simulates (:meth:`FigureDrawer.start`); it imports
matplotlib and draws a throw-away figure (fonts, the mathtext parser) while the caller
simulates. When the result is handed over (:meth:`FigureDrawer.submit`: its arrays copied
into a shared memory file, a few bytes through a pipe, so the caller does not wait for the
drawing process), that process forks once more, and the two draw the figures of
:func:`auvtrack.plots.run_figures` between them, each taking the next from a queue as it
finishes one (heaviest first), each written atomically by
:func:`auvtrack.plots.save` exactly as the serial drawing writes it; meanwhile the caller
writes the metrics and the time series. :meth:`FigureDrawer.wait` returns the paths in the
serial order, or raises naming each figure that failed.

Fork is used only where it is safe: on Linux, from a process with a single thread (the
``auvtrack`` command before it simulates); elsewhere :meth:`FigureDrawer.start` returns
None and the caller draws serially. The drawing processes die with their parent
(``PR_SET_PDEATHSIG``), ignore Ctrl-C (their parent handles it and closes them), and never
return into the caller's code: each ends with ``os._exit``. A figure that a killed process
left half-written is only ever a temporary file, which :meth:`FigureDrawer.close` removes.
"""

from __future__ import annotations

import contextlib
import gc
import io
import math
import mmap
import os
import pickle
import signal
import sys
import threading
import time
import traceback
from collections.abc import Iterator
from multiprocessing.connection import Connection, Pipe
from pathlib import Path

import numpy as np

from .._workers import _set_parent_death_signal
from .figures import _run_figure_makers, save
from .style import subplots

__all__ = ["FigureDrawer", "FigureFailed", "can_fork"]

COST = {
    "path": 0.15,
    "tracking_errors": 0.37,
    "error_derivatives": 0.45,
    "comprehensive_error": 0.18,
    "velocities": 0.25,
    "inputs": 0.45,
    "weight_norms": 0.10,
    "cost": 0.19,
    "bellman_error": 0.14,
    "estimates": 0.21,
    "environment": 0.40,
    "actuators": 0.35,
}
"""CPU seconds to build and save each figure of the paper run (proposed controller, 2
cores, measured one figure at a time): the order in which the drawing processes take the
figures, heaviest first (:func:`heaviest_first`). A figure not listed weighs
:data:`DEFAULT_COST`."""

DEFAULT_COST = 0.3

ALIGN = 64
"""Byte alignment of each array's data in the shared file (a cache line), so the arrays the
drawing process maps are aligned as numpy's own are."""


class FigureFailed(RuntimeError):
    """One or more figures could not be drawn; the message names each and says why.

    Attributes
    ----------
    failures : dict
        ``{figure name: error text}``.
    """

    def __init__(self, failures: dict[str, str]):
        self.failures = dict(failures)
        said = "; ".join(f"figure {name!r}: {why}" for name, why in self.failures.items())
        super().__init__(said)


def can_fork() -> bool:
    """Whether a drawing process may be forked from here: Linux, and no thread but this one
    (a fork copies only the calling thread: a lock another thread holds would never be
    released in the child)."""
    return sys.platform.startswith("linux") and threading.active_count() == 1


def heaviest_first(names: list[str]) -> list[int]:
    """Indices of ``names``, the heaviest figure first (by :data:`COST`; equal costs in the
    serial order): the order the drawing processes take them in, so that the last figure
    taken is a light one and the processes end close together."""
    return sorted(range(len(names)), key=lambda i: -COST.get(names[i], DEFAULT_COST))


def _queue(order: list[int]) -> int:
    """The reading end of a pipe that holds ``order``, two bytes an index, its writing end
    closed: each drawing process takes the next figure from it (:func:`_taken`) as it
    finishes one, so a process that is slower (a busy core) draws fewer. A read of two bytes
    from a pipe is atomic: two processes never take one figure, nor split an index."""
    if len(order) > 16384:  # more than the 64 kB a pipe holds without a reader
        raise ValueError(f"{len(order)} figures: at most 16384 are drawn in the background")
    read, write = os.pipe()
    try:
        os.write(write, b"".join(i.to_bytes(2, "big") for i in order))
    finally:
        os.close(write)
    return read


def _taken(queue: int) -> Iterator[int]:
    """The indices this process takes from ``queue`` (:func:`_queue`), until it is empty."""
    while index := os.read(queue, 2):
        yield int.from_bytes(index, "big")


def _shared_file() -> int | None:
    """A file in memory that the drawing process inherits (its descriptor), for the result's
    arrays; None where the system has none to give (the result then goes through the pipe)."""
    try:
        return os.memfd_create("auvtrack-figures")
    except (AttributeError, OSError):
        return None


SHARED_BYTES = 4096
"""An array of at least this many bytes goes through the shared file; a smaller one is
pickled with the rest."""


class _Sharing(pickle.Pickler):
    """A pickler that leaves out the data of each large numpy array (in ``arrays``, once
    each), keeping its place by its index there."""

    def __init__(self, file, arrays: list[np.ndarray]):
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self.arrays = arrays
        self._index: dict[int, int] = {}  # id -> index; the arrays live while pickled

    def persistent_id(self, obj):
        if type(obj) is not np.ndarray or obj.dtype.hasobject or obj.nbytes < SHARED_BYTES:
            return None
        if id(obj) not in self._index:
            self._index[id(obj)] = len(self.arrays)
            self.arrays.append(obj)
        return self._index[id(obj)]


def _write_shared(fd: int, request) -> tuple[bytes, list]:
    """Write each large array of ``request`` into the file ``fd`` (once, C-ordered, at an
    aligned offset) and pickle the rest; returns the pickle and, per array, (offset, shape,
    dtype): what :func:`_read_shared` needs.

    A run's series are mostly strided views (columns of the recorded block), which a pickle
    copies twice (into the pickle, then into the pipe): here each is copied once into the
    file, 30 MB in about 25 ms. Sending the same bytes through the pipe blocked the caller
    until the drawing process, still warming up, had read them all."""
    arrays: list[np.ndarray] = []
    buf = io.BytesIO()
    _Sharing(buf, arrays).dump(request)
    specs, offset = [], 0
    os.ftruncate(fd, 0)  # nothing of an earlier request is left
    for arr in arrays:
        specs.append((offset, arr.shape, arr.dtype))
        data = np.ascontiguousarray(arr).reshape(-1).view(np.uint8).data
        done = 0
        while done < data.nbytes:  # pwrite may write less than asked
            done += os.pwrite(fd, data[done:], offset + done)
        offset += -(-arr.nbytes // ALIGN) * ALIGN
    return buf.getvalue(), specs


class _Mapped(pickle.Unpickler):
    def __init__(self, file, arrays: list[np.ndarray]):
        super().__init__(file)
        self.arrays = arrays

    def persistent_load(self, pid):
        return self.arrays[pid]


def _read_shared(fd: int, head: bytes, specs: list):
    """The request :func:`_write_shared` wrote, its arrays mapped from ``fd``, not copied (a
    private mapping: writable, a page copied only where written)."""
    arrays: list[np.ndarray] = []
    if specs:
        at, shape, dtype = specs[-1]
        mm = mmap.mmap(fd, at + math.prod(shape) * dtype.itemsize, access=mmap.ACCESS_COPY)
        arrays = [np.ndarray(shape, dtype, buffer=mm, offset=at) for at, shape, dtype in specs]
    return _Mapped(io.BytesIO(head), arrays).load()


def _warm() -> None:
    """Import matplotlib's Agg path and draw a small figure with text and mathtext once, so
    the fonts and the mathtext parser are loaded before the run's figures are asked for."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # deferred: matplotlib

    fig, ax = subplots(figsize=(2, 1.5))
    ax.plot([0.0, 1.0], [0.0, 1.0], label=r"$\hat J$")
    ax.set_ylabel(r"$\eta_{e,x}$ [m]")
    ax.legend(fontsize=8)
    fig.suptitle("warm")
    FigureCanvasAgg(fig).draw()


def _draw(makers, indices, out: Path, prefix: str) -> list[tuple[int, str | None, object]]:
    """Draw the figures ``indices`` (any iterable) of ``makers``: (index, path or None, error
    or None) of each."""
    done: list[tuple[int, str | None, object]] = []
    renderers: dict = {}  # as run_figures shares them
    for i in indices:
        name, make = makers[i]
        try:
            path = save(make(), out / f"{prefix}{name}.png", renderers=renderers)
            done.append((i, str(path), None))
        except Exception as exc:  # reported by name to the caller, who raises
            done.append((i, None, _portable(exc)))
    return done


def _portable(exc: BaseException) -> object:
    """``exc`` itself when it pickles (an OSError keeps its errno and file name), else its
    text; the traceback is kept as a note either way."""
    text = "".join(traceback.format_exception(exc)).rstrip()
    try:
        exc.add_note(f"in the drawing process:\n{text}")
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:
        return f"{type(exc).__name__}: {exc}\n{text}"


def _serve(conn: Connection, processes: int, shared: int | None) -> None:
    """The drawing process: warm up, wait for (result, folder, prefix), plan, draw, report.

    The request comes as ("shared", pickle, specs), its arrays in the file ``shared``
    (:func:`_write_shared`), or as ("pickled", request) through the pipe."""
    _warm()
    request = conn.recv()
    if request is None:
        return
    how, *what = request
    if how == "shared" and shared is not None:
        what = _read_shared(shared, *what)
    else:
        (what,) = what
    result, out, prefix = what
    # matplotlib's modules, the warm-up's and the result's objects out of the collector's
    # reach: its full collections while the figures are drawn would walk them each time
    # (the figures' own garbage is still collected): 1.98-2.05 -> 1.93-1.94 s of CPU for
    # the paper run's ten figures drawn in one process
    gc.freeze()
    makers = _run_figure_makers(result)
    names = [name for name, _ in makers]
    queue = _queue(heaviest_first(names))
    helper: tuple[int, Connection] | None = None  # the second process and its pipe
    if processes > 1 and len(names) > 1:
        mine, theirs = Pipe(duplex=False)
        first = os.getpid()
        pid = os.fork()
        if pid == 0:  # the second drawing process: figures from the queue, then exit
            code = 1
            try:
                _set_parent_death_signal()
                if os.getppid() != first:  # the first died before the signal was set
                    return
                mine.close()
                conn.close()  # the caller sees the end of the pipe when the first process ends
                theirs.send(_draw(makers, _taken(queue), Path(out), prefix))
                code = 0
            finally:
                os._exit(code)
        theirs.close()
        helper = (pid, mine)
    # the second process's pid goes with the plan: a caller that closes early waits for it
    conn.send(("plan", names, helper[0] if helper is not None else 0))
    done = _draw(makers, _taken(queue), Path(out), prefix)
    if helper is not None:
        try:
            done += helper[1].recv()
        except EOFError:
            pass  # the helper died: the figure it was drawing is missing, the caller says so
    conn.send(("done", sorted(done, key=lambda d: d[0])))
    if helper is not None:  # reaped once the caller has its answer: its exit takes 15-20 ms
        os.waitpid(helper[0], 0)


def _child(
    conn: Connection, parent: Connection, processes: int, parent_pid: int, shared: int | None
) -> None:
    """The forked drawing process, from its first line to its ``os._exit``."""
    code = 1
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _set_parent_death_signal()
        if os.getppid() != parent_pid:  # the parent died before the signal was set
            return
        parent.close()
        _serve(conn, processes, shared)
        code = 0
    except BaseException:
        with contextlib.suppress(Exception):  # the error's last line: one line for the caller
            conn.send(("crashed", traceback.format_exc().strip().splitlines()[-1]))
    finally:
        os._exit(code)  # never back into the caller's stack


class FigureDrawer:
    """Forked processes that draw one run's figures (:mod:`auvtrack.plots.background`).

    Use as a context manager around the run: ``with FigureDrawer.start() as drawer`` (None
    where forking is not safe), then :meth:`submit` the result, write the rest, and
    :meth:`wait` for the figures' paths. Leaving the block closes the processes, and
    removes the temporary file of a figure that was being written, if any.
    """

    def __init__(self, pid: int, conn: Connection, shared: int | None = None):
        self.pid = pid
        self._conn = conn
        self._shared = shared  # the file the result's arrays go through, if any
        self._names: list[str] | None = None
        self._helper = 0  # the second drawing process, once the plan says it
        self._out: Path | None = None
        self._prefix = ""
        self._result = None
        self._finished = False

    @classmethod
    def start(cls, processes: int | None = None) -> FigureDrawer | None:
        """Fork the drawing process now, or None where :func:`can_fork` says no.

        ``processes``: how many draw once the result comes (default: 2 where the process
        may run on two CPUs or more, else 1)."""
        if not can_fork():
            return None
        if processes is None:
            processes = 2 if len(os.sched_getaffinity(0)) >= 2 else 1
        ours, theirs = Pipe(duplex=True)
        shared = _shared_file()
        for stream in (sys.stdout, sys.stderr):  # nothing buffered is written twice
            with contextlib.suppress(Exception):
                stream.flush()
        # every object made so far out of the collector's reach while the processes share
        # their pages: a collection touches every object it tracks, and each page touched
        # is copied, here or in the drawing process (0.3 s of CPU in a run); given back to
        # the collector by close()
        gc.freeze()
        parent_pid = os.getpid()
        try:
            pid = os.fork()
        except OSError:  # no process to be had (a process limit): the caller draws serially
            gc.unfreeze()
            ours.close()
            theirs.close()
            if shared is not None:
                os.close(shared)
            return None
        if pid == 0:
            _child(theirs, ours, processes, parent_pid, shared)  # never returns
        theirs.close()
        return cls(pid, ours, shared)

    def __enter__(self) -> FigureDrawer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def submitted(self) -> bool:
        """Whether a result has been handed over (:meth:`submit` is called once)."""
        return self._result is not None

    def submit(self, result, out_dir, *, prefix: str = "") -> None:
        """Hand over ``result``: its figures are drawn into ``out_dir`` from now on.

        Returns at once (the arrays copied into the shared file, a few bytes sent), not
        once the drawing process has finished warming up and read them."""
        self._out, self._prefix, self._result = Path(out_dir), prefix, result
        self._out.mkdir(parents=True, exist_ok=True)
        request = (result, self._out, prefix)
        message: tuple = ("pickled", request)
        if self._shared is not None:
            try:
                message = ("shared", *_write_shared(self._shared, request))
            except OSError:  # no memory to be had for it: through the pipe, as it can
                pass
            finally:  # the drawing process has its own descriptor of the file
                os.close(self._shared)
                self._shared = None
        with contextlib.suppress(BrokenPipeError):  # it has died: wait() says how, by name
            self._conn.send(message)

    def _planned(self) -> list[str]:
        """The figures the submitted result would get, named here when the drawing process
        could not say (it failed before it planned them)."""
        return [name for name, _ in _run_figure_makers(self._result)] if self._result else []

    def wait(self) -> list[Path]:
        """The figures' paths, in the order :func:`~auvtrack.plots.run_figures` returns them.

        Raises
        ------
        OSError
            A figure could not be written (a full disk): the first such error, its file
            named.
        FigureFailed
            Any other failure, or a drawing process that died: every figure concerned,
            named.
        """
        try:
            kind, *rest = self._conn.recv()
            if kind == "plan":
                self._names, self._helper = rest
                kind, *rest = self._conn.recv()
        except EOFError:
            kind, rest = "crashed", [self._death()]
        if kind == "crashed":
            names = self._names or self._planned()
            raise FigureFailed({name: f"the drawing process failed: {rest[0]}" for name in names})
        (done,) = rest
        # every figure is written: the processes end on their own, and close() (leaving the
        # block) reaps them, so the caller does not wait here for their exit (15-20 ms)
        self._finished = True
        names = self._names or []
        paths = {i: path for i, path, _ in done if path is not None}
        errors = {names[i]: err for i, _, err in done if err is not None}
        for err in errors.values():
            if isinstance(err, OSError):
                raise err
        failures = {
            name: err if isinstance(err, str) else _said(err) for name, err in errors.items()
        }
        reported = {i for i, _, _ in done}
        missing = [name for i, name in enumerate(names) if i not in reported]
        for name in missing:
            failures[name] = "its drawing process died before writing it"
        self._remove_temporaries(missing)
        if failures:
            failed = FigureFailed(failures)
            for err in errors.values():  # each traceback of the drawing processes
                for note in getattr(err, "__notes__", ()):
                    failed.add_note(note)
            raise failed
        return [Path(paths[i]) for i in sorted(paths)]

    def _death(self) -> str:
        """How the drawing process ended, once it has (it closed its end of the pipe)."""
        try:
            _, status = os.waitpid(self.pid, 0)
        except ChildProcessError:
            return "it ended"
        self.pid = 0
        if os.WIFSIGNALED(status):
            return f"killed by signal {os.WTERMSIG(status)}"
        return f"it exited with status {os.waitstatus_to_exitcode(status)}"

    def close(self) -> None:
        """End the drawing processes if they still run, and remove what they left half-written."""
        if self.pid:
            if not self._finished:  # the second process, if any, dies with this one
                with contextlib.suppress(ProcessLookupError):
                    os.kill(self.pid, signal.SIGKILL)
            with contextlib.suppress(ChildProcessError):
                os.waitpid(self.pid, 0)
            self.pid = 0
        if not self._finished:
            self._read_plan()
        if self._shared is not None:  # never submitted
            os.close(self._shared)
            self._shared = None
        if not self._conn.closed:
            self._conn.close()
            gc.unfreeze()  # what start() froze, once the processes no longer share pages
        if not self._finished:
            # the second process was sent its parent's death signal as the first died; a
            # file it was creating then may still appear until it is gone
            _wait_gone(self._helper)
            self._remove_temporaries(None)

    def _read_plan(self) -> None:
        """The plan (names, second process) from what the dead drawing process sent, unread."""
        with contextlib.suppress(EOFError, OSError):
            while not self._conn.closed and self._conn.poll():
                kind, *rest = self._conn.recv()
                if kind == "plan":
                    self._names, self._helper = rest

    def _remove_temporaries(self, names) -> None:
        """Remove the temporary file a killed process left of each figure of ``names``, or of
        any figure of this run when ``names`` is None (the folder is the run's, locked)
        (:func:`auvtrack.io.atomic_write` names it ``.<file>.<random>.tmp``)."""
        if self._out is None:
            return
        patterns = [f"{name}.png" for name in names] if names is not None else ["*.png"]
        for pattern in patterns:
            for tmp in self._out.glob(f".{self._prefix}{pattern}.*.tmp"):
                tmp.unlink(missing_ok=True)


def _wait_gone(pid: int, limit: float = 2.0) -> None:
    """Return once process ``pid`` is dead (gone, or a zombie no longer running code): it
    was sent SIGKILL, so this is the time the kernel takes to end it (``limit`` seconds at
    most, in case the pid was reused since)."""
    if pid <= 0:
        return
    stat = Path(f"/proc/{pid}/stat")
    end = time.monotonic() + limit
    while time.monotonic() < end:
        try:
            state = stat.read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            return  # gone (or no /proc to ask)
        if state in ("Z", "X", "x"):
            return
        os.sched_yield()


def _said(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"
