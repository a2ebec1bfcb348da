"""The runs of a reproduction on worker processes: the same records as one after another,
each handed over (and written) as it finishes, and a killed reproduction leaves them."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest
from proc_tools import alive, children, default_sigint

from auvtrack.experiments.pool import RunPool
from auvtrack.experiments.runs import RUNS

SPECS = [s for s in RUNS if s.name in ("proposed", "pid", "b-orl+noise", "sensitivity-01")]
ARGS = {"duration": 11.5, "seed": 0, "t0": 0.0}


def _finished(workers: int, keep):
    handed = []
    with RunPool(workers, **ARGS) as pool:
        out = list(pool.finished(SPECS, keep, lambda i, rec: handed.append((i, rec["name"]))))
    return out, handed


def test_worker_processes_give_the_records_of_runs_one_after_another():
    assert len(SPECS) == 4
    keep = [True, False, True, False]
    here, handed_here = _finished(1, keep)
    there, handed_there = _finished(2, keep)
    assert [i for i, _, _ in here] == [0, 1, 2, 3]  # one after another: in order
    assert sorted(i for i, _, _ in there) == [0, 1, 2, 3]
    # every run handed over once, before it is yielded
    assert sorted(handed_there) == [(i, s.name) for i, s in enumerate(SPECS)]
    assert handed_here == [(i, s.name) for i, s in enumerate(SPECS)]
    by_index = {i: (rec, res) for i, rec, res in there}
    for i, rec, res in here:
        other, other_res = by_index[i]
        assert rec["status"] == "ok" and rec["name"] == SPECS[i].name
        assert {**rec, "wall_time_s": 0} == {**other, "wall_time_s": 0}
        assert list(rec) == list(other)
        # a Result comes back only when kept, and it is the same run
        assert (res is None, other_res is None) == (not keep[i], not keep[i])
        if keep[i]:
            assert (res.eta == other_res.eta).all() and (res.tau == other_res.tau).all()
    assert there[0][1]["metrics"]["iae_x"] > 0


def test_a_worker_count_must_be_positive():
    with pytest.raises(ValueError, match="workers"):
        RunPool(0, **ARGS)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_a_killed_reproduction_leaves_the_finished_records(tmp_path, sig):
    """SIGKILL: the workers die with it. SIGINT (Ctrl-C): the runs under way finish, their
    records are written, the process ends (it used to wait forever for a Result that a
    killed worker had half sent)."""
    script = tmp_path / "reproduce.py"
    script.write_text(
        textwrap.dedent(
            """
            import sys
            from auvtrack.experiments import reproduce

            if __name__ == "__main__":
                reproduce(sys.argv[1], duration=11.5, progress=False, workers=2)
            """
        )
    )
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, str(script), str(out)], env=os.environ.copy(), preexec_fn=default_sigint
    )
    try:
        deadline = time.monotonic() + 300  # a guard only: the test waits for files
        while len(list((out / "runs").glob("*.json"))) < 3:
            assert proc.poll() is None, "the reproduction ended before it was killed"
            assert time.monotonic() < deadline, "no three records in 300 s"
            time.sleep(0.05)
        workers = children(proc.pid)
        assert len(workers) >= 2
        proc.send_signal(sig)
        assert proc.wait(timeout=60) != 0
    finally:
        if proc.poll() is None:
            proc.kill()
    written = sorted((out / "runs").glob("*.json"))
    assert len(written) >= 3
    names = {s.name for s in RUNS}
    for path in written:  # each record whole: written atomically
        rec = json.loads(path.read_text())
        assert rec["name"] == path.stem and rec["name"] in names
        assert rec["status"] == "ok" and rec["metrics"]["iae_x"] > 0
    if sig != signal.SIGKILL:
        # Ctrl-C lets each write finish; a SIGKILL can land inside one and leave its
        # temporary file (never a half-written record: the rename is what publishes it)
        assert not list((out / "runs").glob(".*.tmp"))
    # the worker processes end with the reproduction (PR_SET_PDEATHSIG on a kill)
    deadline = time.monotonic() + 60
    while any(alive(w) for w in workers):
        assert time.monotonic() < deadline, "worker processes outlived the reproduction"
        time.sleep(0.05)
