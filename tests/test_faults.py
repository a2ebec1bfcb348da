"""The newer surfaces under faults and bad input (issue 17 §3): campaigns, tuning, clusters,
vehicles and references refuse with one line naming the field, never hang, lose nothing."""

from __future__ import annotations

import http.server
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest
from proc_tools import HANG_GUARD, default_sigint, study_trials

from auvtrack import ConfigError
from auvtrack.campaign import parse_campaign, run_campaign
from auvtrack.campaign.spec import MAX_SAMPLES
from auvtrack.campaign.tune import parse_tune
from auvtrack.cli import main

CAMPAIGN = """
[simulation]
duration = 1.0
[metrics]
t0 = 0.5
[campaign]
controllers = ["pid"]
samples = 2
"""


def _one_line_error(capsys, field: str) -> str:
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"auvtrack: error: {field}"), err
    assert "\n" not in err and "Traceback" not in err
    return err


# --- samples: bounded, refused before any work --------------------------------------------


@pytest.mark.parametrize("n", [MAX_SAMPLES + 1, 10**8])
def test_campaign_samples_above_the_bound_are_refused_before_any_work(tmp_path, capsys, n):
    cfg = tmp_path / "c.toml"
    cfg.write_text(CAMPAIGN)
    start = time.perf_counter()
    assert main(["campaign", str(cfg), "--out", str(tmp_path / "o"), "--samples", str(n)]) == 2
    assert time.perf_counter() - start < 10
    assert str(MAX_SAMPLES) in _one_line_error(capsys, "--samples: ")
    assert not (tmp_path / "o").exists()
    with pytest.raises(ConfigError, match=r"^campaign\.samples: at most 100000"):
        parse_campaign({"campaign": {"samples": n}})
    assert parse_campaign({"campaign": {"samples": MAX_SAMPLES}}).samples == MAX_SAMPLES


def test_tune_samples_above_the_bound_are_refused():
    with pytest.raises(ConfigError, match=r"^tune\.samples: at most 100000"):
        parse_tune({"tune": {"samples": 10**8}})
    with pytest.raises(ConfigError, match=r"^--samples: at most 100000"):
        parse_tune({}, samples=MAX_SAMPLES + 1)
    assert parse_tune({"tune": {"samples": MAX_SAMPLES}}).samples == MAX_SAMPLES


# --- --scheduler: bounded by the machine, never a hang ------------------------------------


def test_a_local_cluster_larger_than_the_machine_is_refused_with_the_field():
    pytest.importorskip("distributed")
    import os

    from auvtrack.runs.cluster import MAX_LOCAL_WORKERS_PER_CPU, connect

    limit = (os.cpu_count() or 1) * MAX_LOCAL_WORKERS_PER_CPU
    with pytest.raises(ConfigError, match=rf"^--scheduler: local:N at most {limit} workers"):
        connect("local:100000")
    with pytest.raises(ConfigError, match="^--scheduler: "):
        connect(f"local:{limit + 1}")


def test_a_closed_port_fails_at_once():
    pytest.importorskip("distributed")
    from auvtrack.runs.cluster import connect

    with socket.socket() as s:  # a port nobody listens on once this socket is closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.perf_counter()
    with pytest.raises(ConfigError, match=f"^--scheduler: cannot reach .*127.0.0.1:{port}"):
        connect(f"tcp://127.0.0.1:{port}")
    assert time.perf_counter() - start < 5


def test_a_port_that_speaks_http_fails_within_the_timeout():
    pytest.importorskip("distributed")
    from auvtrack.runs.cluster import CONNECT_TIMEOUT_S, connect

    server = http.server.HTTPServer(("127.0.0.1", 0), http.server.BaseHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        port = server.server_address[1]
        start = time.perf_counter()
        with pytest.raises(ConfigError, match="^--scheduler: .*not a Dask scheduler"):
            connect(f"tcp://127.0.0.1:{port}")
        assert time.perf_counter() - start < CONNECT_TIMEOUT_S + 5
    finally:
        server.shutdown()
        server.server_close()


def test_a_real_scheduler_still_connects_after_the_probe():
    distributed = pytest.importorskip("distributed")
    from auvtrack.runs.cluster import connect

    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        dashboard_address=None,
        protocol="tcp://",
        host="127.0.0.1",
    ) as cluster:
        client, to_close = connect(cluster.scheduler_address)
        try:
            assert client.submit(sum, [1, 2]).result() == 3
        finally:
            for thing in to_close:
                thing.close()


# --- a campaign's folder -------------------------------------------------------------------

SMALL = {
    "simulation": {"duration": 1.0},
    "metrics": {"t0": 0.5},
    "campaign": {"controllers": ["pid"], "samples": 2},
    "uncertainty": {"mass_scale": {"dist": "uniform", "low": 0.8, "high": 1.2}},
}


def test_a_resume_without_campaign_json_but_with_rows_is_refused(tmp_path):
    run_campaign(parse_campaign(SMALL), tmp_path, workers=1)
    (tmp_path / "campaign.json").unlink()
    other = parse_campaign({**SMALL, "campaign": {**SMALL["campaign"], "seed": 7}})
    with pytest.raises(ConfigError, match=r"^--resume: .*campaign\.json is missing"):
        run_campaign(other, tmp_path, workers=1, resume=True)
    assert len((tmp_path / "samples.jsonl").read_text().splitlines()) == 2  # nothing lost


@pytest.mark.parametrize("garbage", ["[1,", "[1, 2]", ""])
def test_a_garbage_campaign_json_on_resume_is_one_line(tmp_path, capsys, garbage):
    cfg = tmp_path / "c.toml"
    cfg.write_text(CAMPAIGN)
    out = tmp_path / "o"
    out.mkdir()
    (out / "campaign.json").write_text(garbage)
    assert main(["campaign", str(cfg), "--out", str(out), "--resume", "-j", "1"]) == 2
    assert "campaign.json is unreadable" in _one_line_error(capsys, "--resume: ")


def _without(*keys):
    return lambda row: {k: v for k, v in row.items() if k not in keys}


@pytest.mark.parametrize(
    "spoil",
    [
        _without("iae_x", "failed"),  # an "ok" row without its metrics
        lambda row: {**row, "iae_x": "a"},  # a metric that is not a number
        lambda row: {**row, "sample": [0]},  # unhashable
        _without("status"),
    ],
)
def test_log_rows_that_are_not_campaign_rows_run_again(tmp_path, spoil):
    from auvtrack.campaign.stats import summary_rows

    spec = parse_campaign(SMALL)
    full = run_campaign(spec, tmp_path, workers=1)
    log = tmp_path / "samples.jsonl"
    lines = log.read_text().splitlines()
    log.write_text(json.dumps(spoil(json.loads(lines[0]))) + "\n" + lines[1] + "\n")
    again = run_campaign(spec, tmp_path, workers=1, resume=True)
    assert again.resumed == 1
    assert [r["iae_sum"] for r in again.rows] == [r["iae_sum"] for r in full.rows]
    assert summary_rows(again.rows, list(spec.controllers), seed=0)  # no KeyError
    recorded = [json.loads(x) for x in log.read_text().splitlines()]
    assert [r["sample"] for r in recorded] == [1, 0]  # the spoilt row is gone, not kept


# --- signals: 143 for SIGTERM, 130 for SIGINT, and a line saying what is recorded ---------


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "auvtrack.cli", *args]


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}


def _wait_for_file(proc, predicate, what: str, timeout: float = HANG_GUARD) -> None:
    """Poll until ``predicate()`` (an event in a file the process writes)."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert proc.poll() is None, f"the process ended before {what}"
        assert time.monotonic() < deadline, f"no {what} within {timeout} s"
        time.sleep(0.01)


def _signalled(argv: list[str], begun, sig, stdout=subprocess.PIPE) -> tuple[subprocess.Popen, str]:
    """Start ``argv``, wait for ``begun(proc)`` (an event it shows), send ``sig``: the ended
    process and its stderr. ``stdout`` DEVNULL where nothing reads it until the end (a
    full pipe would stop the process before its event)."""
    proc = subprocess.Popen(
        argv,
        env=_env(),
        stdout=stdout,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    try:
        begun(proc)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=HANG_GUARD)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc, err


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_campaign_stopped_by_a_signal_exits_like_a_sweep(tmp_path, sig, code):
    cfg = tmp_path / "c.toml"
    cfg.write_text(
        "[simulation]\nduration = 10.0\n[metrics]\nt0 = 1.0\n[campaign]\n"
        'controllers = ["pid"]\nsamples = 400\n[uncertainty]\n'
        'mass_scale = { dist = "uniform", low = 0.8, high = 1.2 }\n'
    )
    out = tmp_path / "out"
    log = out / "samples.jsonl"
    proc, err = _signalled(
        _cli("campaign", str(cfg), "--out", str(out), "-j", "1"),
        lambda p: _wait_for_file(
            p, lambda: log.exists() and log.read_bytes().count(b"\n") >= 1, "a row"
        ),
        sig,
        stdout=subprocess.DEVNULL,
    )
    assert proc.returncode == code, err
    name = "SIGTERM" if sig == signal.SIGTERM else "SIGINT"
    rows = log.read_bytes().count(b"\n")
    assert f"interrupted by {name}: {rows} of 400 cases finished, recorded in {log}" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_run_stopped_by_a_signal_says_so_and_leaves_no_half_written_file(tmp_path, sig, code):
    cfg = tmp_path / "r.toml"
    cfg.write_text('[simulation]\nduration = 3600.0\n[controller]\nkind = "pid"\n')
    out = tmp_path / "out"

    def begun(p):  # the run's header line: it has begun (the event waited on)
        first = p.stdout.readline()
        assert "pid controller" in first, first

    proc, err = _signalled(_cli("run", str(cfg), "--out", str(out)), begun, sig)
    assert proc.returncode == code, err
    name = "SIGTERM" if sig == signal.SIGTERM else "SIGINT"
    assert f"auvtrack: interrupted by {name}" in err
    assert "Traceback" not in err
    assert not list(out.glob(".*.tmp"))


# --- tuning: its study.db, its folder, its interrupts ----------------------------------------

# 1 s runs are all transient: the failure rule and the tuner's command bounds are loosened
# so that trials are feasible, and no held-out evaluation (these tests are of the study)
TUNE = (
    "[simulation]\nduration = 1.0\n[metrics]\nt0 = 0.5\n[campaign]\n"
    'controllers = ["pid"]\nmax_saturated = 1.0\nmax_peak_error = 100.0\n'
    "max_final_error = 100.0\n[tune]\nsamples = 1\nmax_saturated_time = 1.0\n"
    "max_command_ratio = 1e6\nmax_command_variation = 1e6\n"
    'holdout_samples = 0\nprofile = "ideal"\n'
)


@pytest.mark.parametrize(
    "spoil", ["garbage", "truncated", "directory"], ids=["garbage", "truncated", "dir"]
)
def test_a_study_db_that_is_not_a_study_is_one_line(tmp_path, capsys, spoil):
    pytest.importorskip("optuna")
    cfg = tmp_path / "c.toml"
    cfg.write_text(TUNE)
    out = tmp_path / "o"
    args = ["tune", str(cfg), "-c", "pid", "-n", "1", "-j", "1", "--out", str(out)]
    db = out / "study.db"
    if spoil == "truncated":
        assert main(args) == 0
        data = db.read_bytes()
        db.write_bytes(data[: len(data) // 3])
    else:
        out.mkdir()
        db.mkdir() if spoil == "directory" else db.write_text("not a database\n")
    capsys.readouterr()
    assert main([*args, "--resume"]) == 2
    assert "study.db" in _one_line_error(capsys, "--out: ")


def _hold(out):
    """A subprocess that holds ``out`` as a running tune would, until its stdin closes."""
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys\nfrom auvtrack.io import FolderLock\n"
            "FolderLock(sys.argv[1], what='auvtrack tune --resume', shared=True).acquire()\n"
            "print('held', flush=True)\nsys.stdin.read()\n",
            str(out),
        ],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=_env(),
    )
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_a_new_study_is_refused_while_another_tune_runs_in_the_folder(tmp_path, capsys):
    pytest.importorskip("optuna")
    cfg = tmp_path / "c.toml"
    cfg.write_text(TUNE)
    out = tmp_path / "o"
    args = ["tune", str(cfg), "-c", "pid", "-n", "1", "-j", "1", "--out", str(out)]
    assert main(args) == 0
    before = (out / "study.db").read_bytes()
    holder = _hold(out)
    try:
        capsys.readouterr()
        assert main(args) == 2  # a new study would delete study.db under the other one
        assert "in use by another auvtrack process" in _one_line_error(capsys, "--out: ")
        assert (out / "study.db").read_bytes() == before
        assert main([*args, "-n", "2", "--resume"]) == 0  # resumes share the folder
    finally:
        holder.stdin.close()
        holder.wait()


def test_a_stale_running_trial_fails_on_resume_and_resumes_repeat(tmp_path):
    optuna = pytest.importorskip("optuna")
    import shutil
    import tomllib

    from auvtrack.campaign.tune import tune

    data = tomllib.loads(TUNE)
    out = tmp_path / "o"
    tune(data, "pid", 2, out, workers=1)
    storage = f"sqlite:///{out / 'study.db'}"
    optuna.load_study(study_name="auvtrack-pid", storage=storage).ask()  # as after kill -9
    copies = [tmp_path / "a", tmp_path / "b"]
    for c in copies:
        shutil.copytree(out, c)
    studies = [tune(data, "pid", 5, c, workers=1, resume=True)["study"] for c in copies]
    states = [[t.state.name for t in s.trials] for s in studies]
    assert states[0] == states[1] == ["COMPLETE"] * 2 + ["FAIL"] + ["COMPLETE"] * 3
    assert [t.params for t in studies[0].trials] == [t.params for t in studies[1].trials]
    assert "stale" in studies[0].trials[2].user_attrs["error"]


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_tune_stopped_by_a_signal_says_so_and_leaves_no_failed_trial(tmp_path, sig, code):
    optuna = pytest.importorskip("optuna")
    cfg = tmp_path / "c.toml"
    cfg.write_text(TUNE.replace("duration = 1.0", "duration = 5.0").replace("= 1\n", "= 30\n"))
    out = tmp_path / "o"
    args = ["tune", str(cfg), "-c", "pid", "-n", "50", "-j", "1", "--out", str(out)]
    storage = f"sqlite:///{out / 'study.db'}"

    def a_trial_complete():
        trials = study_trials(out / "study.db") or []
        return any(state == "COMPLETE" for state, _ in trials) and any(
            state == "RUNNING" and n == 3 for state, n in trials
        )  # a trial running its cases: its three gains suggested

    proc, err = _signalled(
        _cli(*args),
        lambda p: _wait_for_file(p, a_trial_complete, "a trial running after a complete one"),
        sig,
        stdout=subprocess.DEVNULL,
    )
    assert proc.returncode == code, err
    name = "SIGTERM" if sig == signal.SIGTERM else "SIGINT"
    assert f"auvtrack: interrupted by {name}: " in err and "trials complete in" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    study = optuna.load_study(study_name="auvtrack-pid", storage=storage)
    states = [t.state.name for t in study.trials]
    assert "FAIL" not in states and "RUNNING" not in states and states[-1] == "WAITING"
    waiting = study.trials[-1].params
    assert main([*args, "-n", str(states.count("COMPLETE") + 1), "--resume"]) == 0
    again = optuna.load_study(study_name="auvtrack-pid", storage=storage).trials
    assert again[len(states) - 1].state.name == "COMPLETE"
    assert again[len(states) - 1].params == waiting  # the interrupted point ran first


# --- values the bounds do not cover: one line naming the field, before any work ------------


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"x_g": 1e200}, "vehicle.x_g"),
        ({"x_g": -1e160}, "vehicle.x_g"),
        ({"rigid_body_mass": 1e200, "inertia_z": 1e200, "x_g": 1.0}, "vehicle.inertia_z"),
    ],
)
def test_a_vehicle_whose_inertia_overflows_is_refused_by_name(changes, field):
    from auvtrack.vehicles import paper_auv

    with pytest.raises(ConfigError, match=rf"^{field}: "):
        paper_auv().replace(**changes)


def test_x_g_1e200_in_a_run_config_and_a_sweep_set_is_one_line(tmp_path, capsys):
    cfg = tmp_path / "v.toml"
    cfg.write_text("[vehicle]\nx_g = 1e200\n")
    assert main(["run", str(cfg), "--out", str(tmp_path / "r")]) == 2
    _one_line_error(capsys, "vehicle.x_g: ")
    cfg.write_text("[simulation]\nduration = 0.5\n")
    args = ["sweep", str(cfg), "--set", "vehicle.x_g=0.0,1e200", "--out", str(tmp_path / "s")]
    code = main([*args, "-j", "1"])
    # the warnings said before the run (a [vehicle] without a preset modifies the paper's),
    # then the error: one line
    lines = capsys.readouterr().err.strip().splitlines()
    errors = [ln for ln in lines if not ln.startswith("auvtrack: warning: ")]
    assert code == 2 and len(errors) == 1 and "vehicle.x_g" in errors[0], lines
    assert "Traceback" not in "\n".join(lines)


@pytest.mark.parametrize(
    "points, field",
    [
        ([[0, 0], [1e300, 1e300]], r"reference\.waypoints\[1\]: "),
        ([[0, 0], [1e9, 0], [1e9, 1e-9]], r"reference\.waypoints\[1\]: coordinates at most"),
        ([[0, 0], [1e6, 0], [1e6, 1e-12]], r"reference\.waypoints\[2\]: .* too close"),
        ([[0, 0], [1.0, 0], [1.0, 1e-12]], r"reference\.waypoints\[2\]: "),
    ],
)
def test_waypoints_the_spline_cannot_take_are_refused_by_name(tmp_path, capsys, points, field):
    from auvtrack.references import WaypointReference

    with pytest.raises(ConfigError, match="^" + field):
        WaypointReference(waypoints=points)
    cfg = tmp_path / "w.toml"
    cfg.write_text(f'[reference]\nkind = "waypoints"\nwaypoints = {json.dumps(points)}\n')
    assert main(["run", str(cfg), "--out", str(tmp_path / "r")]) == 2
    _one_line_error(capsys, field.replace("\\", "").split(" ")[0])


def _track(rows):
    return "t,x,y,psi\n" + "".join(",".join(map(str, r)) + "\n" for r in rows)


_ROWS = [[0.1 * i, 0.5 * i, 0.0, 0.0] for i in range(10)]


@pytest.mark.parametrize(
    "text, where",
    [
        (_track(_ROWS[:5] + [[0.5, 1e300, 0.0, 0.0]] + _ROWS[6:]), "line 7, column x: "),
        (_track(_ROWS[:3] + [[0.3, 0.0, -1e300, 0.0]] + _ROWS[4:]), "line 5, column y: "),
        (_track(_ROWS[:2] + [[0.2, 0.0, 0.0, 1e300]] + _ROWS[3:]), "line 4, column psi: "),
        (_track(_ROWS[:9] + [[1e300, 0.0, 0.0, 0.0]]), "line 11, column t: "),
        (_track(_ROWS[:4]) + "0.4," + "9" * 140_000 + ",0,0\n" + _track(_ROWS[5:])[10:], "line 6"),
    ],
    ids=["x", "y", "psi", "t", "field-over-131072"],
)
def test_a_csv_track_with_values_or_fields_beyond_reason_is_one_line(tmp_path, capsys, text, where):
    track = tmp_path / "track.csv"
    track.write_text(text)
    cfg = tmp_path / "c.toml"
    cfg.write_text('[simulation]\nduration = 0.5\n[reference]\nkind = "csv"\npath = "track.csv"\n')
    assert main(["run", str(cfg), "--out", str(tmp_path / "r")]) == 2
    err = _one_line_error(capsys, "reference.path: ")
    assert where in err
