"""Issue 17 §1: ``status: ok`` means finished; ``verdict`` says whether the run tracked."""

import json
import math

import numpy as np
import pytest

import auvtrack
from auvtrack import metrics
from auvtrack.campaign import FailureRule, failure_of
from auvtrack.campaign.stats import failure_rows
from auvtrack.cli import main
from auvtrack.config import build_scenario, parse_config
from auvtrack.controllers import BacksteppingController, SMCController
from auvtrack.experiments.findings import SAME_LAW_NOTE, same_law
from auvtrack.sweep import run_sweep

OK_ROW = {
    "status": "ok",
    "peak_x": 0.1,
    "peak_y": 0.2,
    "z_final": 0.01,
    "saturated_x": 0.0,
    "saturated_y": 0.1,
    "saturated_psi": 0.0,
}


def _old_failure_of(row, rule):
    """The campaign's rule as it was before the verdict (campaign/spec.py), the reference."""
    if row.get("status") != "ok":
        return str(row.get("status") or "error")

    def f(v):
        return math.nan if v is None else float(v)

    reasons = []
    peak = max(f(row.get("peak_x")), f(row.get("peak_y")))
    if not math.isfinite(peak) or peak > rule.max_peak_error:
        reasons.append("peak error")
    z = f(row.get("z_final"))
    if not math.isfinite(z) or z > rule.max_final_error:
        reasons.append("final error")
    sat = max(f(row.get(f"saturated_{c}")) for c in ("x", "y", "psi"))
    if not math.isfinite(sat) or sat > rule.max_saturated:
        reasons.append("saturated")
    return ", ".join(reasons)


def test_verdict_names_the_first_rule_broken_with_its_numbers():
    assert metrics.verdict(OK_ROW) == "tracked"
    assert metrics.verdict({**OK_ROW, "status": "diverged"}) == "diverged"
    assert metrics.verdict({**OK_ROW, "saturated_y": 1.0}) == "saturated: sway 100 % > 50 %"
    assert metrics.verdict({**OK_ROW, "peak_y": 8.2}) == "error: peak y error 8.2 m > 2 m"
    assert metrics.verdict({**OK_ROW, "z_final": 1.3}) == "error: final error z(T) 1.3 > 1"
    # saturation first: it is the cause of the error that comes with it
    both = {**OK_ROW, "saturated_x": 0.93, "peak_x": 5.0}
    assert metrics.verdict(both) == "saturated: surge 93 % > 50 %"
    assert metrics.verdict({**OK_ROW, "peak_x": None, "peak_y": None}).startswith(
        "error: no peak error after t0"
    )
    # the thresholds are keyword arguments with the campaign's defaults
    assert metrics.verdict({**OK_ROW, "peak_y": 1.5}) == "tracked"
    assert metrics.verdict({**OK_ROW, "peak_y": 1.5}, max_peak_error=1.0) == (
        "error: peak y error 1.5 m > 1 m"
    )
    assert metrics.verdict({**OK_ROW, "saturated_y": 0.1}, max_saturated=0.05) == (
        "saturated: sway 10 % > 5 %"
    )
    assert FailureRule() == metrics.FailureRule(2.0, 1.0, 0.5)


def test_campaign_failures_unchanged_by_the_shared_rule():
    rng = np.random.default_rng(3)
    rows = []
    for i in range(400):
        v = rng.uniform(0.0, 3.0, 6)
        row = {
            "controller": "a" if i % 2 else "b",
            "status": "diverged" if i % 37 == 0 else "ok",
            "peak_x": v[0],
            "peak_y": v[1],
            "z_final": v[2] / 2,
            "saturated_x": v[3] / 5,
            "saturated_y": v[4] / 4,
            "saturated_psi": v[5] / 6,
        }
        if i % 41 == 0:  # a run that ended before t0: its windowed metrics are NaN
            row["peak_x"] = row["peak_y"] = math.nan
        rows.append(row)
    for rule in (FailureRule(), FailureRule(1.0, 0.5, 0.3)):
        new = [dict(r, failure=failure_of(r, rule)) for r in rows]
        old = [dict(r, failure=_old_failure_of(r, rule)) for r in rows]
        assert [r["failure"] for r in new] == [r["failure"] for r in old]
        for r in new + old:
            r["failed"] = bool(r["failure"])
        assert failure_rows(new, ["a", "b"]) == failure_rows(old, ["a", "b"])
        counts = failure_rows(new, ["a", "b"])[0]
        assert counts["failed"] > 0 and counts["saturated"] > 0 and counts["peak_error"] > 0
        # a failed campaign row is a run whose verdict is not "tracked", and only that
        for r in new:
            v = rule.verdict(r)
            assert (v != "tracked") == r["failed"], (r, v)


def _sc(**cfg):
    return build_scenario(parse_config({"controller": {"kind": "backstepping"}, **cfg}))


def test_real_runs_saturated_and_tracked_and_both_paths_agree():
    otter = _sc(vehicle={"preset": "otter"})
    cases = [auvtrack.scenarios.paper(controller="proposed"), otter]
    batch = auvtrack.simulate_batch(cases)
    said = []
    for i, sc in enumerate(cases):
        res = auvtrack.simulate(sc)
        summ = metrics.summary(res, 10.0)
        assert res.status == "ok" and summ["status"] == "ok"
        assert summ["verdict"] == batch.row(i)["verdict"] == res.verdict()
        assert list(summ)[-1] == "verdict" and list(metrics.UNITS)[-1] == "verdict"
        said.append(summ["verdict"])
    # the paper's proposed run tracks; the Otter on the paper path finishes "ok" with its
    # sway force saturated the whole run
    assert said == ["tracked", "saturated: sway 100 % > 50 %"]
    assert batch.row(1)["saturated_y"] == pytest.approx(1.0, abs=1e-3)


def test_cli_run_says_when_a_finished_run_did_not_track(capsys, tmp_path):
    cfg = tmp_path / "otter.toml"
    cfg.write_text('[vehicle]\npreset = "otter"\n[controller]\nkind = "backstepping"\n')
    code = main(["run", str(cfg), "--out", str(tmp_path / "o"), "--no-figures"])
    out = capsys.readouterr().out
    assert code == 0  # finished: not an error, the verdict is the field to check
    last = [line for line in out.splitlines() if line.strip()][-2:]
    assert last[0].startswith("status: ok")
    assert last[1] == "verdict: did not track: saturated: sway 100 % > 50 %"
    saved = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert saved["verdict"] == "saturated: sway 100 % > 50 %"


def test_sweep_rows_have_a_verdict_and_old_folders_resume(tmp_path):
    base = {"simulation": {"duration": 12.0}}
    grid = {"controller.feedback_gain": [6.0, 8.0]}
    res = run_sweep(base, grid=grid, out=tmp_path, workers=1)
    assert [r["verdict"] for r in res.rows] == ["tracked", "tracked"]
    header = (tmp_path / "cases.csv").read_text().splitlines()[0].split(",")
    assert header[-2:] == ["message", "verdict"]
    assert [a["tracked"] for a in res.aggregate()] == [1, 1]
    # a folder written before rows had a verdict: no such key, no such column
    log = tmp_path / "cases.jsonl"
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    log.write_text(
        "".join(json.dumps({k: v for k, v in r.items() if k != "verdict"}) + "\n" for r in rows[:1])
    )
    again = run_sweep(base, grid=grid, out=tmp_path, workers=1, resume=True)
    assert [r["verdict"] for r in again.rows] == ["tracked", "tracked"]
    assert [r["iae_x"] for r in again.rows] == [r["iae_x"] for r in res.rows]
    logged = [json.loads(line) for line in log.read_text().splitlines()]
    assert [r["verdict"] for r in logged] == ["tracked", "tracked"]
    csv_rows = (tmp_path / "cases.csv").read_text().splitlines()[1:]
    assert [line.rsplit(",", 1)[1] for line in csv_rows] == ["tracked", "tracked"]


def _commands(phi: float, states):
    bs, smc = BacksteppingController(), SMCController(boundary_layer=phi)
    out = []
    for eta, nu, eta_d, eta_d_dot in states:
        args = (0.0, eta, nu, eta_d, eta_d_dot, np.zeros(3))
        bs.reset(eta, nu)
        smc.reset(eta, nu)
        tb, ts = bs.step(*args), smc.step(*args)
        out.append((tb, ts, np.abs(smc.diagnostics_dict()["s"]).max()))
    return out


def test_backstepping_and_smc_are_one_law_inside_the_boundary_layer():
    rng = np.random.default_rng(0)
    states = []
    for i in range(40):
        size = 0.1 if i % 2 else 1.0  # half near the reference, half far from it
        eta = rng.uniform(-0.3, 0.3, 3)
        nu = np.array([1.0, 0.0, 0.0]) + rng.uniform(-size, size, 3)
        eta_d = eta + rng.uniform(-size, size, 3)
        states.append((eta, nu, eta_d, np.array([1.0, 0.1, 0.0])))
    inside = outside = 0
    for tb, ts, s_max in _commands(0.5, states):
        if s_max <= 0.5:  # every channel in the layer: the same command to round-off
            inside += 1
            np.testing.assert_allclose(ts, tb, rtol=1e-9, atol=1e-9)
        else:
            outside += 1
            assert np.max(np.abs(ts - tb)) > 1e-3
    assert inside > 5 and outside > 5
    # a layer 50 times thinner, the same states: SMC is a different controller
    thin = _commands(0.01, states)
    assert sum(np.max(np.abs(ts - tb)) > 1e-3 for tb, ts, _ in thin) > inside + outside - 3
    # what the report checks before it says so where the rows are
    records = {
        "backstepping": {"settings": {"controller": BacksteppingController().settings()}},
        "smc": {"settings": {"controller": SMCController().settings()}},
    }
    assert same_law(records) and "by construction" in SAME_LAW_NOTE
    records["smc"] = {"settings": {"controller": SMCController(boundary_layer=0.01).settings()}}
    assert not same_law(records)


def test_paper_rows_agree_from_t0_and_a_thin_layer_separates_them():
    iae = {}
    for name, options in (("bs", None), ("smc", {}), ("thin", {"boundary_layer": 0.01})):
        kind = "backstepping" if name == "bs" else "smc"
        sc = auvtrack.scenarios.paper(controller=kind, controller_options=options)
        res = auvtrack.simulate(sc)
        iae[name] = (metrics.iae(res, 10.0), metrics.iae(res, 0.0))
    np.testing.assert_allclose(iae["smc"][0], iae["bs"][0], rtol=1e-3)  # the paper rows
    assert np.max(np.abs(iae["smc"][1] / iae["bs"][1] - 1)) > 1e-3  # from 0 s they differ
    assert np.max(np.abs(iae["thin"][0] / iae["bs"][0] - 1)) > 1e-2
