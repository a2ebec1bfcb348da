"""The paper's experiment: files, tables, report, divergence handling, noise seeding."""

import csv
import json
import re

import numpy as np
import pytest

from auvtrack import metrics
from auvtrack.experiments import paper as exp
from auvtrack.experiments import reproduce
from auvtrack.scenarios import paper
from auvtrack.sim import simulate

TABLES = (
    "table1",
    "table2",
    "reductions",
    "table_extra",
    "ablation",
    "sensitivity",
    "noise_scale",
    "noise_bandwidth",
    "inertia_sweep",
)


@pytest.fixture(scope="module")
def short(short_reproduction):
    return short_reproduction


def test_writes_every_promised_file(short):
    out, _ = short
    for stem in TABLES:
        assert (out / f"{stem}.csv").stat().st_size > 0
        assert (out / f"{stem}.md").stat().st_size > 0
    for i in range(2, 12):
        found = list(out.glob(f"fig{i:02d}_*.png"))
        assert len(found) == 1, i
        assert found[0].read_bytes()[:4] == b"\x89PNG"
    assert (out / "report.md").exists() and (out / "report.html").exists()
    for spec in exp.RUNS:
        rec = json.loads((out / "runs" / f"{spec.name}.json").read_text())
        assert rec["name"] == spec.name
        assert rec["status"] in ("ok", "diverged", "unavailable", "error")


def test_table_shapes_and_values(short):
    out, tab = short
    t1 = tab["table1"]
    assert [r["run"] for r in t1] == ["proposed", "l-orl", "b-orl", "proposed-matched"]
    assert [r["run"] for r in tab["table2"]] == ["proposed+noise", "l-orl+noise", "b-orl+noise"]
    assert len(tab["reductions"]) == 6
    assert [r["run"] for r in tab["table_extra"]] == [s.name for s in exp.RUNS]
    for r, ctrl in zip(t1[:3], ("proposed", "l-orl", "b-orl"), strict=True):
        assert [r[f"paper_{c}"] for c in exp.CHANNELS] == list(exp.PAPER_TABLE1[ctrl])
        for c in exp.CHANNELS:
            if np.isfinite(r[f"iae_{c}"]):
                assert r[f"ratio_{c}"] == pytest.approx(r[f"iae_{c}"] / r[f"paper_{c}"])
    assert all(np.isnan(t1[3][f"paper_{c}"]) for c in exp.CHANNELS)
    # the proposed row is the IAE of an independent run of the same scenario
    res = simulate(paper("proposed", duration=12.0))
    np.testing.assert_allclose(
        [t1[0][f"iae_{c}"] for c in exp.CHANNELS], metrics.iae(res, 10.0), rtol=1e-12
    )
    assert t1[0]["status"] == "ok" and t1[3]["status"] == "ok"
    # CSV mirrors the returned rows
    with (out / "table1.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4 and {"iae_x", "paper_psi", "ratio_y", "status"} <= set(rows[0])
    assert float(rows[0]["iae_x"]) == pytest.approx(t1[0]["iae_x"])
    extra = {r["run"]: r for r in tab["table_extra"]}["proposed"]
    for k in ("iae0_x", "ise_y", "rms_psi", "peak_x", "energy", "saturated_x"):
        assert np.isfinite(extra[k])
    assert extra["iae0_x"] > extra["iae_x"] > 0  # the transient counts from t = 0
    assert 0 < extra["saturated_x"] < 1  # the start saturates surge (Fig. 7)


def test_ablation_and_sensitivity_tables(short):
    _, tab = short
    assert [r["run"] for r in tab["ablation"]] == list(exp.ABLATION_ROWS)
    sens = tab["sensitivity"]
    assert [(r["option"]) for r in sens] == [o for o, _, _ in exp.SENSITIVITY]
    base = {r["run"]: r for r in tab["table1"]}["proposed"]
    for r in sens:
        for c in exp.CHANNELS:
            if r["status"] == "ok":
                assert r[f"change_{c}"] == pytest.approx(
                    100 * (r[f"iae_{c}"] / base[f"iae_{c}"] - 1)
                )
    # the printed eq. (41) below kappa never starts chi: same run as far as chi stays tiny
    hold = next(r for r in sens if r["option"] == "aux_below_threshold")
    assert abs(hold["change_x"]) < 1.0


def test_noise_magnitude_table(short):
    _, tab = short
    rows = tab["noise_scale"]
    assert [(r["method"], r["scale"]) for r in rows] == [
        (m, k) for m in ("Proposed", "L-ORL", "B-ORL") for k in (0.0, 1.0, 3.0, 10.0)
    ]
    by = {r["run"]: r for r in rows}
    assert by["proposed"]["change_x"] == 0.0
    # 12 s runs end before the 50-55 s window opens: noise cannot change anything yet
    assert by["b-orl+noise-x10"]["iae_y"] == by["b-orl"]["iae_y"]


def test_paper_reductions_formula():
    # the text's percentages are (IAE_other - IAE_prop) / IAE_prop of Table 1
    rows = exp._reductions([])
    for r in rows:
        assert r["paper_table_pct"] == pytest.approx(r["paper_text_pct"], abs=0.06)
        assert np.isnan(r["ours_pct"])
    first = rows[0]
    assert (first["channel"], first["versus"]) == ("x", "L-ORL")
    assert first["paper_table_pct"] == pytest.approx(100 * (2.237 - 1.547) / 1.547)
    assert first["paper_conventional_pct"] == pytest.approx(100 * (2.237 - 1.547) / 2.237)


def test_report_contains_every_table_and_no_placeholder(short):
    out, tab = short
    md = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    for stem in TABLES:
        header = (out / f"{stem}.md").read_text().splitlines()[0]
        assert header in md, stem
    for r in tab["table1"]:
        assert r["method"] in md
    assert f"{tab['table1'][0]['iae_x']:.4g}" in md
    for text in (md, re.sub(r"base64,[A-Za-z0-9+/=]+", "base64,", html)):
        assert not re.search(r"\{[A-Za-z_][A-Za-z_0-9]*\}", text.replace("{font", ""))
        assert "nan" not in text.lower().replace("nano", "")
        assert "None" not in text
    for s in tab["findings"]:
        assert s in md
    # self-contained: every figure embedded, no external resource
    assert html.count("data:image/png;base64,") == len(list(out.glob("*.png")))
    assert not re.search(r"(src|href)\s*=\s*\"(https?:|//|[^d\"][^\"]*\.png)", html)
    assert "Defaults where the paper is silent" in md and "initial_inertia = [10, 10, 1]" in md


def test_divergence_and_missing_controller_are_recorded(tmp_path, monkeypatch):
    runs = (
        exp.RunSpec("proposed", "proposed", label="Proposed"),
        exp.RunSpec("b-orl", "no-such-controller", label="B-ORL"),
        exp.RunSpec("proposed+noise", "proposed", True, label="Proposed", group="noise"),
    )
    import auvtrack.experiments.runs as runs_module

    real = runs_module.paper

    def fragile(controller, **kw):
        if kw.get("sensor_noise"):
            kw["divergence_bound"] = 0.5  # the initial 5 m error trips it at once
        return real(controller, **kw)

    monkeypatch.setattr(runs_module, "paper", fragile)
    # in this process: worker processes would not see the patch
    tab = reproduce(tmp_path, duration=11.5, progress=False, runs=runs, workers=1)
    recs = tab["runs"]
    assert recs["proposed"]["status"] == "ok"
    assert recs["b-orl"]["status"] == "unavailable"
    assert recs["proposed+noise"]["status"] == "diverged"
    assert recs["proposed+noise"]["t_stop"] < 1.0
    t2 = {r["run"]: r for r in tab["table2"]}
    assert t2["proposed+noise"]["status"] == "diverged"
    assert np.isnan(t2["proposed+noise"]["iae_x"])
    md = (tmp_path / "report.md").read_text()
    assert "proposed+noise diverged at t =" in md
    assert "not registered" in md
    saved = json.loads((tmp_path / "runs" / "proposed+noise.json").read_text())
    assert saved["status"] == "diverged" and saved["t_stop"] == recs["proposed+noise"]["t_stop"]


def _noisy_iae(seed):
    return metrics.iae(
        simulate(paper("proposed", sensor_noise=True, seed=seed, duration=56.0)), 10.0
    )


def test_noise_experiment_is_seeded():
    a, b, c = _noisy_iae(1), _noisy_iae(1), _noisy_iae(2)
    np.testing.assert_array_equal(a, b)
    assert np.all(a != c)
    clean = metrics.iae(simulate(paper("proposed", duration=56.0)), 10.0)
    assert np.all(a != clean)


@pytest.mark.slow
def test_full_reproduction(tmp_path):
    tab = reproduce(tmp_path, duration=90.0, progress=False)
    prop = tab["table1"][0]
    assert prop["status"] == "ok"
    # docs/design.md §3: the proposed controller lands near Table 1 on x and y
    assert 0.75 <= prop["ratio_x"] <= 1.25
    assert 0.75 <= prop["ratio_y"] <= 1.25
    assert 0 < prop["ratio_psi"] < 2
    noisy = tab["table2"][0]
    assert noisy["status"] == "ok" and 0.5 < noisy["ratio_x"] < 1.5
    assert (tmp_path / "report.html").stat().st_size > 100_000
