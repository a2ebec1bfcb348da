"""The figures of a run drawn in forked processes (auvtrack.plots.background): the same files
as the serial drawing, a failure named, a killed process reported and cleaned up after."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from auvtrack.plots.background import (
    ALIGN,
    COST,
    DEFAULT_COST,
    FigureFailed,
    _queue,
    _read_shared,
    _shared_file,
    _taken,
    _write_shared,
    heaviest_first,
)
from auvtrack.scenarios import paper
from auvtrack.sim import simulate

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork on Linux only")

# A fresh process, with one thread, as `auvtrack run` forks from: pytest's own process may
# run threads (xdist), where FigureDrawer.start rightly refuses to fork.
SCRIPT = """
import json, os, signal, sys
from pathlib import Path
import auvtrack.plots.figures as figures
from auvtrack import plots
from auvtrack.plots.background import FigureDrawer, FigureFailed
from auvtrack.sim import Result

res = Result.load_npz(sys.argv[1])
out = Path(sys.argv[2])
{patch}
report = {{}}
with FigureDrawer.start(processes=2) as drawer:  # two even where one CPU is allowed
    assert drawer is not None
    drawer.submit(res, out / "background")
    try:
        report["paths"] = [str(p) for p in drawer.wait()]
    except FigureFailed as exc:
        report["failures"] = exc.failures
        report["message"] = str(exc)
try:
    os.waitpid(-1, os.WNOHANG)
    report["children_left"] = True
except ChildProcessError:
    report["children_left"] = False
if {serial}:
    report["serial"] = [str(p) for p in plots.run_figures(res, out / "serial")]
print(json.dumps(report))
"""


@pytest.fixture(scope="module")
def saved_run(tmp_path_factory):
    # 12 s: every figure of the proposed controller, with its insets (t >= 10 s)
    path = tmp_path_factory.mktemp("run") / "run.npz"
    simulate(paper("proposed", duration=12.0)).save_npz(path)
    return path


def _python(code: str, *args) -> subprocess.CompletedProcess:
    """``code`` run by a fresh interpreter (one thread, as `auvtrack run` forks from)."""
    return subprocess.run(
        [sys.executable, "-c", code, *map(str, args)],
        capture_output=True,
        text=True,
        timeout=300,
        env=os.environ,
    )


def _draw(saved_run, out, *, patch: str = "", serial: bool = False) -> dict:
    done = _python(SCRIPT.format(patch=textwrap.dedent(patch), serial=serial), saved_run, out)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_figures_drawn_in_the_background_are_the_serial_ones(saved_run, tmp_path):
    report = _draw(saved_run, tmp_path, serial=True)
    names = [os.path.basename(p) for p in report["paths"]]
    assert names == [os.path.basename(p) for p in report["serial"]]  # the serial order
    assert len(names) == 10
    for name in names:
        drawn = (tmp_path / "background" / name).read_bytes()
        assert drawn[:4] == b"\x89PNG"
        assert drawn == (tmp_path / "serial" / name).read_bytes(), name
    assert not report["children_left"]
    assert not list((tmp_path / "background").glob(".*.tmp"))


def test_without_a_shared_file_the_result_goes_through_the_pipe(saved_run, tmp_path):
    patch = """
    import auvtrack.plots.background as background
    background._shared_file = lambda: None  # no memfd to be had
    """
    report = _draw(saved_run, tmp_path, patch=patch, serial=True)
    names = [os.path.basename(p) for p in report["paths"]]
    assert len(names) == 10 and names == [os.path.basename(p) for p in report["serial"]]
    for name in names:
        drawn = (tmp_path / "background" / name).read_bytes()
        assert drawn == (tmp_path / "serial" / name).read_bytes(), name
    assert not report["children_left"]


def test_a_figure_that_fails_is_named_and_the_others_are_written(saved_run, tmp_path):
    patch = """
    def broken(result, **kw):
        raise ValueError("no cost today")
    figures.cost_figure = broken
    """
    report = _draw(saved_run, tmp_path, patch=patch)
    assert list(report["failures"]) == ["cost"]
    assert report["failures"]["cost"] == "ValueError: no cost today"
    assert report["message"] == "figure 'cost': ValueError: no cost today"
    written = sorted(p.name for p in (tmp_path / "background").iterdir())
    assert len(written) == 9 and "cost.png" not in written
    assert not report["children_left"]


@pytest.mark.parametrize(
    "role, said",
    [
        # the second process: the figure it was writing is missing, the first draws the rest
        ("second", "its drawing process died before writing it"),
        # the first, which reports to the caller: every figure is named as failed
        ("first", "the drawing process failed: killed by signal 9"),
    ],
)
def test_a_drawing_process_killed_is_reported_by_name_and_leaves_no_temporary_file(
    saved_run, tmp_path, role, said
):
    # the process dies in the middle of writing the first figure it takes; which figure
    # that is depends on which process takes it first, so it writes the name down
    patch = f"""
    script = os.getpid()  # the first drawing process's parent
    real_save = figures.save_figure
    def dying(fig, path, **kw):
        if ("first" if os.getppid() == script else "second") == "{role}":
            (out / "killed-on").write_text(path.name)
            (path.parent / f".{{path.name}}.half.tmp").write_bytes(b"half")
            os.kill(os.getpid(), signal.SIGKILL)
        return real_save(fig, path, **kw)
    figures.save_figure = dying
    """
    report = _draw(saved_run, tmp_path, patch=patch)
    name = (tmp_path / "killed-on").read_text().removesuffix(".png")
    assert report["failures"][name] == said
    drawn = sorted(p.name for p in (tmp_path / "background").iterdir())
    if role == "second":
        assert list(report["failures"]) == [name]
        assert len(drawn) == 9 and f"{name}.png" not in drawn  # the first drew all the rest
    else:
        assert len(report["failures"]) == 10 and set(report["failures"].values()) == {said}
        assert f"{name}.png" not in drawn
    assert not list((tmp_path / "background").glob(".*.tmp"))
    assert not report["children_left"]


def test_a_drawing_process_that_fails_before_it_draws_names_every_figure(saved_run, tmp_path):
    patch = """
    import auvtrack.plots.background as background
    def no_fonts():
        raise RuntimeError("no fonts")
    background._warm = no_fonts
    """
    report = _draw(saved_run, tmp_path, patch=patch)
    assert len(report["failures"]) == 10 and "cost" in report["failures"]
    assert set(report["failures"].values()) == {
        "the drawing process failed: RuntimeError: no fonts"
    }
    assert not report["children_left"]


EARLY_CLOSE = """
import json, os, signal, sys, time
from pathlib import Path
import auvtrack.plots.figures as figures
from auvtrack.plots.background import FigureDrawer
from auvtrack.sim import Result

res = Result.load_npz(sys.argv[1])
out = Path(sys.argv[2])

def hanging(fig, path, **kw):  # every figure stops in the middle of its write
    (path.parent / f".{path.name}.half.tmp").write_bytes(b"half")
    signal.pause()

figures.save_figure = hanging
try:
    with FigureDrawer.start(processes=2) as drawer:
        drawer.submit(res, out)
        while len(list(out.glob(".*.tmp"))) < 2:  # both processes are writing
            time.sleep(0.01)
        raise KeyboardInterrupt  # Ctrl-C while the command writes its other files
except KeyboardInterrupt:
    pass
state = "gone"
try:
    state = Path(f"/proc/{drawer._helper}/stat").read_text().rsplit(")", 1)[1].split()[0]
except OSError:
    pass
try:
    os.waitpid(-1, os.WNOHANG)
    children = True
except ChildProcessError:
    children = False
print(json.dumps({"tmp": sorted(p.name for p in out.glob(".*.tmp")), "helper": drawer._helper,
                  "helper_state": state, "children_left": children}))
"""


def test_closing_before_the_figures_are_done_kills_both_processes_and_their_files(
    saved_run, tmp_path
):
    done = _python(EARLY_CLOSE, saved_run, tmp_path)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["tmp"] == []  # both half-written figures removed
    assert report["helper"] > 0  # the plan, unread by the caller, named the second process
    assert report["helper_state"] in ("gone", "Z", "X")  # it no longer runs
    assert not report["children_left"]


def test_the_figures_are_taken_heaviest_first_each_once():
    names = ["path", "inputs", "weight_norms", "unknown", "error_derivatives"]
    order = heaviest_first(names)
    assert order == [1, 4, 3, 0, 2]  # 0.45, 0.45 (serial order), DEFAULT_COST, 0.15, 0.10
    assert COST["inputs"] == COST["error_derivatives"] > DEFAULT_COST > COST["path"]
    queue = _queue(order)
    try:
        first = _taken(queue)
        assert [next(first), next(first)] == [1, 4]
        assert list(_taken(queue)) == [3, 0, 2]  # another reader takes what is left
        assert list(first) == []
    finally:
        os.close(queue)


def test_a_request_goes_through_the_shared_file_its_arrays_mapped_and_equal():
    block = np.arange(3000 * 5, dtype=float).reshape(3000, 5)
    column = block[:, 1]  # a strided view, as a run's series are
    request = {
        "column": column,
        "again": column,  # one array referenced twice stays one array
        "ints": np.arange(4000, dtype=np.int32).reshape(2, 2000, order="F"),
        "small": np.array([1.5, np.nan]),  # pickled with the rest
        "text": "paper/proposed",
        "path": Path("out"),
    }
    fd = _shared_file()
    assert fd is not None  # Linux has memfd_create
    try:
        head, specs = _write_shared(fd, request)
        back = _read_shared(fd, head, specs)
    finally:
        os.close(fd)
    assert len(specs) == 2 and len(head) < 1000  # the arrays' bytes are not in the pickle
    assert all(offset % ALIGN == 0 for offset, _, _ in specs)
    np.testing.assert_array_equal(back["column"], column)
    np.testing.assert_array_equal(back["ints"], request["ints"])
    assert back["ints"].dtype == np.int32
    assert back["again"] is back["column"]
    np.testing.assert_array_equal(back["small"], request["small"])
    assert back["text"] == "paper/proposed" and back["path"] == Path("out")
    back["column"][0] = -1.0  # a private mapping: writable, the caller's data untouched
    assert column[0] == 1.0 and back["column"].flags.aligned


def test_figure_failed_names_each_figure():
    exc = FigureFailed({"cost": "ValueError: x", "path": "OSError: y"})
    assert str(exc) == "figure 'cost': ValueError: x; figure 'path': OSError: y"
    assert isinstance(exc, RuntimeError)


CLI_SCRIPT = """
import sys
import auvtrack.plots.figures as figures
from auvtrack.cli import main

def broken(result, **kw):
    raise ValueError("no cost today")

figures.cost_figure = broken
sys.exit(main(["run", sys.argv[1], "--out", sys.argv[2]]))
"""


def test_auvtrack_run_names_the_figure_that_failed_and_writes_the_rest(saved_run, tmp_path):
    # the JIT cache holds this loop (the fixture ran it), so the command does not compile
    cfg = tmp_path / "run.toml"
    cfg.write_text('[controller]\nkind = "proposed"\n[simulation]\nduration = 12.0\n')
    out = tmp_path / "out"
    out.mkdir()
    (out / "timeseries.csv").write_text("an earlier run's series\n")  # not saved this time
    done = _python(CLI_SCRIPT, cfg, out)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines()[-1] == (
        "auvtrack: error: figure 'cost': ValueError: no cost today"
    )
    written = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert "cost.png" not in written and len([n for n in written if n.endswith(".png")]) == 9
    assert {"metrics.json", "metrics.csv", "config.toml", "timeseries.npz"} <= set(written)
    assert not list(out.glob(".*.tmp"))
    assert "timeseries.csv" not in written  # the earlier run's file, removed though a figure failed


def test_a_fork_that_fails_leaves_the_figures_to_the_serial_drawing():
    code = textwrap.dedent(
        """
        import errno, gc, os
        from auvtrack.plots.background import FigureDrawer
        def no_fork():
            raise OSError(errno.EAGAIN, "Resource temporarily unavailable")
        os.fork = no_fork
        print(FigureDrawer.start() is None, gc.get_freeze_count())
        """
    )
    done = _python(code)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["True", "0"]  # no drawer, and the collector unfrozen
