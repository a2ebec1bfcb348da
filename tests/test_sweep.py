import json
import math

import pytest

from auvtrack import ConfigError
from auvtrack.cli import main
from auvtrack.sweep import expand, parse_seeds, parse_set, run_sweep

BASE = {"simulation": {"duration": 4.0}}


def test_parse_helpers():
    assert parse_set("controller.feedback_gain=4,6,8") == ("controller.feedback_gain", [4, 6, 8])
    assert parse_set("initial.position=[0,1],[2.5,3]") == ("initial.position", [[0, 1], [2.5, 3]])
    assert parse_set("controller.kind=proposed,l-orl")[1] == ["proposed", "l-orl"]
    assert parse_seeds("0-3,7") == [0, 1, 2, 3, 7]
    assert parse_set('simulation.name="a,b",c')[1] == ["a,b", "c"]
    with pytest.raises(ConfigError, match="empty"):
        parse_seeds("5-3")
    with pytest.raises(ConfigError, match="--seeds"):
        parse_seeds("a-b")
    with pytest.raises(ConfigError, match="--set"):
        parse_set("feedback_gain=4")


def test_expand_is_the_cartesian_product_and_validates_first():
    cases = expand(
        BASE,
        {"controller.feedback_gain": [4.0, 6.0], "sensor_noise.enabled": [False, True]},
        seeds=[0, 1, 2],
    )
    assert len(cases) == 12
    assert cases[5].overrides == {
        "controller.feedback_gain": 4.0,
        "sensor_noise.enabled": True,
        "seed": 2,
    }
    assert cases[5].config["simulation"] == {"duration": 4.0, "seed": 2}
    with pytest.raises(ConfigError, match=r"case 1 \(controller.feedback_gain=-1.0\)"):
        expand(BASE, {"controller.feedback_gain": [4.0, -1.0]})


def test_sweep_writes_rows_as_it_goes_and_resumes(tmp_path):
    grid = {"controller.feedback_gain": [4.0, 6.0]}
    res = run_sweep(BASE, grid=grid, seeds=[0, 1], out=tmp_path, workers=1)
    assert [r["status"] for r in res.rows] == ["ok"] * 4
    lines = (tmp_path / "cases.jsonl").read_text().splitlines()
    assert len(lines) == 4
    assert (tmp_path / "cases.csv").read_text().count("\n") == 5
    # a higher gain tracks better over the same 4 s
    by_gain = {r["controller.feedback_gain"]: r["iae0_x"] for r in res.rows}
    assert by_gain[6.0] < by_gain[4.0]
    # interrupt: drop the last two rows, resume runs only those
    (tmp_path / "cases.jsonl").write_text("\n".join(lines[:2]) + "\n")
    seen = []
    again = run_sweep(
        BASE,
        grid=grid,
        seeds=[0, 1],
        out=tmp_path,
        workers=1,
        resume=True,
        progress=lambda k, n: seen.append(k),
    )
    assert seen == [3, 4]
    assert [r["iae0_x"] for r in again.rows] == [r["iae0_x"] for r in res.rows]
    # resuming a different sweep in the same folder is refused, not silently mixed
    with pytest.raises(ConfigError, match="--resume.*different sweep"):
        run_sweep(
            BASE,
            grid={"controller.feedback_gain": [8.0, 10.0]},
            seeds=[0, 1],
            out=tmp_path,
            workers=1,
            resume=True,
        )


def test_noise_seeds_differ_and_divergence_is_recorded(tmp_path):
    base = {"simulation": {"duration": 56.0}, "sensor_noise": {"enabled": True}}
    res = run_sweep(base, seeds=[0, 1], workers=1)
    assert res.rows[0]["iae_x"] != res.rows[1]["iae_x"]
    bad = {
        "simulation": {"duration": 5.0, "time_step": 0.05},
        "controller": {"feedback_gain": 600.0},
        "vehicle": {"tau_max": [1e9, 1e9, 1e9]},
    }
    out = run_sweep(bad, grid={"controller.feedback_gain": [600.0, 6.0]}, workers=1)
    assert out.rows[0]["status"] == "diverged" and out.rows[0]["t_stop"] < 5.0
    assert out.n_diverged == 1
    agg = out.aggregate("iae0_x")
    assert agg[0]["ok"] == 0 and math.isnan(agg[0]["iae0_x_mean"])


@pytest.mark.slow
def test_parallel_workers_give_the_serial_numbers(tmp_path):
    grid = {"controller.feedback_gain": [5.0, 6.0]}
    serial = run_sweep(BASE, grid=grid, workers=1)
    para = run_sweep(BASE, grid=grid, workers=2, out=tmp_path)
    assert [r["iae0_y"] for r in para.rows] == [r["iae0_y"] for r in serial.rows]
    assert json.loads((tmp_path / "sweep.json").read_text())["grid"] == grid


def test_cli_sweep(tmp_path, capsys):
    code = main(
        [
            "sweep",
            "--set",
            "simulation.duration=3.0",
            "--set",
            "controller.feedback_gain=5,6",
            "--seeds",
            "0",
            "-j",
            "1",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    assert (
        (tmp_path / "summary.csv")
        .read_text()
        .splitlines()[0]
        .startswith("simulation.duration,controller.feedback_gain,runs,ok,iae_x_n,iae_x_mean")
    )
    assert main(["sweep", "--set", "controller.nope=1", "--out", str(tmp_path)]) == 2
    assert "controller.nope" in capsys.readouterr().err


def test_any_executor_can_run_the_cases():
    """The cluster path: run_sweep takes any concurrent.futures.Executor (e.g. dask's)."""
    from concurrent.futures import ThreadPoolExecutor

    grid = {"controller.feedback_gain": [5.0, 6.0]}
    serial = run_sweep(BASE, grid=grid, workers=1)
    with ThreadPoolExecutor(max_workers=2) as pool:
        other = run_sweep(BASE, grid=grid, executor=pool)
    assert [r["iae0_x"] for r in other.rows] == [r["iae0_x"] for r in serial.rows]


# --- the log: torn lines, duplicates, retries (issue 10, finding 4) --------------------

GRID = {"controller.feedback_gain": [4.0, 6.0]}


def _lines(path):
    return path.read_text().splitlines()


def test_resume_drops_a_torn_last_line_and_says_so(tmp_path):
    pd = pytest.importorskip("pandas")
    first = run_sweep(BASE, grid=GRID, seeds=[0, 1], out=tmp_path, workers=1)
    jsonl = tmp_path / "cases.jsonl"
    lines = _lines(jsonl)
    jsonl.write_text("\n".join(lines[:2]) + "\n" + lines[2][:40])  # cut inside case 2
    notes = []
    again = run_sweep(
        BASE, grid=GRID, seeds=[0, 1], out=tmp_path, workers=1, resume=True, note=notes.append
    )
    assert any("torn last line" in n for n in notes) and again.notes == notes
    table = pd.read_json(jsonl, lines=True)  # readable again
    assert sorted(table["case"]) == [0, 1, 2, 3]
    assert [r["iae0_x"] for r in again.rows] == [r["iae0_x"] for r in first.rows]


def test_resume_removes_duplicate_rows(tmp_path):
    run_sweep(BASE, grid=GRID, seeds=[0], out=tmp_path, workers=1)
    jsonl = tmp_path / "cases.jsonl"
    jsonl.write_text(jsonl.read_text() * 2)  # two writers, before the lock
    notes = []
    res = run_sweep(
        BASE, grid=GRID, seeds=[0], out=tmp_path, workers=1, resume=True, note=notes.append
    )
    assert any("removed 2 duplicate row(s)" in n for n in notes)
    assert [json.loads(x)["case"] for x in _lines(jsonl)] == [0, 1]
    assert len(_lines(tmp_path / "cases.csv")) == 3
    assert len(res.rows) == 2


def test_resume_reruns_errors_that_were_not_about_the_config(tmp_path):
    run_sweep(BASE, grid=GRID, seeds=[0], out=tmp_path, workers=1)
    jsonl = tmp_path / "cases.jsonl"
    rows = [json.loads(x) for x in _lines(jsonl)]
    rows[0].update(status="error", message="ConfigError: simulation.duration: too long")
    rows[1].update(status="error", message="FileNotFoundError: a cache file vanished")
    jsonl.write_text("".join(json.dumps(r) + "\n" for r in rows))
    seen = []
    res = run_sweep(
        BASE,
        grid=GRID,
        seeds=[0],
        out=tmp_path,
        workers=1,
        resume=True,
        progress=lambda k, n: seen.append(k),
    )
    assert seen == [2]  # only case 1 ran again
    assert [r["status"] for r in res.rows] == ["error", "ok"]
    assert [json.loads(x)["status"] for x in _lines(jsonl)] == ["error", "ok"]


def test_cli_repair(tmp_path, capsys):
    run_sweep(BASE, grid=GRID, seeds=[0], out=tmp_path, workers=1)
    jsonl = tmp_path / "cases.jsonl"
    jsonl.write_text(jsonl.read_text() * 2 + '{"case": 1, "sta')
    (tmp_path / "cases.csv").write_text("garbage")
    assert main(["sweep", "--repair", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "torn last line" in out and "removed 2 duplicate" in out and "2 case(s)" in out
    assert [json.loads(x)["case"] for x in _lines(jsonl)] == [0, 1]
    assert _lines(tmp_path / "cases.csv")[0].startswith("case,controller.feedback_gain,seed")
    assert main(["sweep", "--repair", str(tmp_path / "nothing")]) == 2


def test_the_case_count_is_bounded_before_anything_is_built():
    """Issue 10, finding 6: --seeds 0-99999999 ran for minutes before writing anything."""
    with pytest.raises(ConfigError, match="more than 100,000 seeds"):
        parse_seeds("0-99999999")
    with pytest.raises(ConfigError, match="2\\*\\*63"):
        parse_seeds(f"{2**63}")
    with pytest.raises(ConfigError, match="= 120,000 cases, more than the limit"):
        expand(BASE, {"controller.feedback_gain": [4.0, 6.0]}, seeds=range(60_000))


# --- signals (issue 10, finding 3) -----------------------------------------------------


def _cli(*args, **popen):
    import os
    import subprocess
    import sys

    return subprocess.Popen(
        [sys.executable, "-m", "auvtrack.cli", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=os.environ.copy(),
        **popen,
    )


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [("SIGTERM", 143), ("SIGINT", 130)])
def test_a_signal_says_what_finished_and_resume_finishes(tmp_path, sig, code):
    """Every wait is on an event the test sees (a line in the log, the message on stderr,
    the process's exit), never on a wall clock: a loaded machine only makes it slower."""
    import os
    import re
    import signal

    from proc_tools import alive, children, default_sigint, wait_for

    cfg = tmp_path / "noise.toml"
    # 400 cases of 90 s: the signal goes out as the first is recorded, 399 still to run
    cfg.write_text("[simulation]\nduration = 90.0\n[sensor_noise]\nenabled = true\n")
    out = tmp_path / "out"
    args = ["sweep", str(cfg), "--seeds", "0-399", "-j", "2", "--out", str(out)]
    # its own session: SIGINT goes to the whole group, as Ctrl-C in a terminal does
    proc = _cli(*args, start_new_session=True, preexec_fn=default_sigint)
    jsonl = out / "cases.jsonl"
    recorded = lambda: jsonl.exists() and jsonl.stat().st_size > 0  # noqa: E731
    wait_for(lambda: recorded() or proc.poll() is not None, math.inf)
    assert recorded(), proc.communicate()[1]
    kids = children(proc.pid)
    if sig == "SIGINT":
        os.killpg(proc.pid, signal.SIGINT)
    else:
        proc.send_signal(signal.SIGTERM)
    err = proc.communicate()[1]  # until the process has said its line and exited
    assert proc.returncode == code, err
    match = re.search(
        rf"interrupted by {sig}: (\d+) of 400 cases finished, recorded in "
        rf".*cases.jsonl; to finish, run the same command again with --resume",
        err,
    )
    assert match, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert len(_lines(jsonl)) == int(match.group(1)) < 400
    assert wait_for(lambda: not [k for k in kids if alive(k)], math.inf)
    done = _cli(*args, "--resume", "-j", "2")
    assert done.communicate()[1].count("\n") == 0 and done.returncode == 0
    assert sorted(json.loads(x)["case"] for x in _lines(jsonl)) == list(range(400))
