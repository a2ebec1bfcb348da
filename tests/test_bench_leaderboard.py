"""The leaderboard on hand-made tables: ranks, median rank, paired CIs, heat-map, report."""

import math
from pathlib import Path

import pytest

from auvtrack.bench import QUICK, BenchResult, leaderboard, write_report
from auvtrack.bench.leaderboard import cell_rows, overall_rows, rank


def _row(vehicle, scenario, controller, sample, iae, *, status="ok", failed=False):
    return {
        "suite_version": "test",
        "vehicle": vehicle,
        "scenario": scenario,
        "controller": controller,
        "sample": sample,
        "status": status,
        "failed": failed,
        "failure": "peak error" if failed else "",
        "iae_sum": iae,
        "iae0_sum": 2 * iae,
        "energy": 100.0 * iae,
        "saturated_max": 0.1,
        "command_variation_x": 10.0 * iae,
        "command_variation_y": 20.0 * iae,
        "command_variation_psi": 1.0,
        "command_variation_t0_x": 5.0 * iae,
        "command_variation_t0_y": 10.0 * iae,
        "command_variation_t0_psi": 0.5,
        "us_per_step": {"a": 1.0, "b": 2.0, "c": 3.0}[controller],
    }


# per scenario the IAE of each controller on 3 samples: a < b < c on "s1", c < a < b on "s2",
# b < a < c on "s3"
TABLE = {
    "s1": {"a": [1.0, 1.1, 1.2], "b": [2.0, 2.1, 2.2], "c": [3.0, 3.1, 3.2]},
    "s2": {"a": [2.0, 2.1, 2.2], "b": [3.0, 3.1, 3.2], "c": [1.0, 1.1, 1.2]},
    "s3": {"a": [2.0, 2.1, 2.2], "b": [1.0, 1.1, 1.2], "c": [3.0, 3.1, 3.2]},
}


def _rows():
    return [
        _row("paper", s, c, i, v)
        for s, per in TABLE.items()
        for c, values in per.items()
        for i, v in enumerate(values)
    ]


def test_rank_shares_ties_and_puts_nan_last():
    assert rank([(0, 3.0), (0, 1.0), (0, 2.0)]) == [3.0, 1.0, 2.0]
    assert rank([(0, 1.0), (0, 1.0), (0, 2.0)]) == [1.5, 1.5, 3.0]
    assert rank([(0, math.nan), (0, 5.0)]) == [2.0, 1.0]
    assert rank([(1, 0.1), (0, 9.0)]) == [2.0, 1.0]  # a failure ranks below any score


def test_median_rank_over_scenarios():
    board = leaderboard(_rows(), ["a", "b", "c"])
    ranks = {k[1]: {e["controller"]: e["rank"] for e in cell} for k, cell in board["cells"].items()}
    assert ranks == {
        "s1": {"a": 1.0, "b": 2.0, "c": 3.0},
        "s2": {"a": 2.0, "b": 3.0, "c": 1.0},
        "s3": {"a": 2.0, "b": 1.0, "c": 3.0},
    }
    overall = {e["controller"]: e for e in board["overall"]}
    # a: ranks 1, 2, 2 -> median 2; b: 2, 3, 1 -> 2; c: 3, 1, 3 -> 3
    assert [e["controller"] for e in board["overall"]] == ["a", "b", "c"]  # a's mean 1.67 < 2
    assert overall["a"]["median_rank"] == 2.0 and overall["a"]["mean_rank"] == pytest.approx(5 / 3)
    assert overall["b"]["median_rank"] == 2.0
    assert overall["c"]["median_rank"] == 3.0
    assert [overall[c]["wins"] for c in "abc"] == [1, 1, 1]


def test_a_cell_scores_pairs_and_worst_case():
    cell = cell_rows([r for r in _rows() if r["scenario"] == "s1"], ["a", "b", "c"])
    a, b, c = cell
    assert a["score"] == pytest.approx(1.1) and a["worst"] == pytest.approx(1.2)
    assert a["vs_best"] == "a" and a["diff_to_best"] == 0.0
    # b - a is 1.0 on every sample: the paired difference and its interval are exactly 1
    assert b["diff_to_best"] == pytest.approx(1.0)
    assert (b["diff_ci_low"], b["diff_ci_high"]) == pytest.approx((1.0, 1.0))
    assert b["win_rate_vs_best"] == 0.0
    assert c["normalised"] == pytest.approx(3.1 / 1.1)
    assert a["score_ci_low"] < 1.1 < a["score_ci_high"]
    assert a["energy"] == pytest.approx(110.0) and c["us_per_step"] == 3.0
    assert a["command_variation_y"] == pytest.approx(22.0)  # chattering, mean over samples


def test_failures_rank_first_and_a_diverged_run_is_the_worst_case():
    rows = [r for r in _rows() if r["scenario"] == "s1"]
    for r in rows:
        if r["controller"] == "a" and r["sample"] == 0:
            r.update(status="diverged", failed=True, iae_sum=math.nan)
    cell = {e["controller"]: e for e in cell_rows(rows, ["a", "b", "c"])}
    assert cell["a"]["rank"] == 3.0 and cell["b"]["rank"] == 1.0
    assert cell["a"]["failed"] == 1 and cell["a"]["diverged"] == 1
    assert math.isinf(cell["a"]["worst"])
    assert cell["a"]["score"] == pytest.approx(1.15)  # the two runs that finished
    assert overall_rows({("paper", "s1"): list(cell.values())}, ["a"])[0]["failed"] == 1


def test_heatmap_and_report_are_written(tmp_path):
    result = BenchResult(
        out=tmp_path,
        size=QUICK,
        rows=_rows(),
        controllers=["a", "b", "c"],
        scenarios=["s1", "s2", "s3"],
        left_out={"dropout": "needs the realistic loop"},
        tuned={
            "paper": {
                "a": {
                    "options": {"gain": 2.5},
                    "trials": 6,
                    "dimensions": 3,
                    "seeds": 2,
                    "training_cost": 0.5,
                    "seed_median": 0.6,
                    "seed_min": 0.5,
                    "seed_max": 0.7,
                }
            }
        },
    )
    files = write_report(result)["files"]
    names = {Path(f).name for f in files}
    assert names == {
        "leaderboard.csv",
        "overall.csv",
        "leaderboard.md",
        "heatmap.png",
        "report.md",
        "report.html",
    }
    assert (tmp_path / "heatmap.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    html = (tmp_path / "report.html").read_text()
    assert "data:image/png;base64," in html  # the figure embedded: the page stands alone
    assert "needs the realistic loop" in html and "gain = 2.5" in html
    assert "chattering X after t0 [N/s]" in html and "chattering N after t0 [N m/s]" in html
    # the tuning budget and the spread of the seeds' best values
    assert "6 (3 × 1 × 2)" in html and "0.6 [0.5, 0.7] (2 seeds)" in html
    assert "1 trial(s) per searched option x 2 sampler seed(s)" in html
    lines = (tmp_path / "overall.csv").read_text().splitlines()
    assert lines[0].startswith("controller,cells,median_rank")
    assert lines[1].startswith("a,3,2.0")
    assert len((tmp_path / "leaderboard.csv").read_text().splitlines()) == 1 + 9


def test_the_report_gives_each_vehicles_run_length_on_its_own_time_axis(tmp_path):
    from auvtrack.bench import FULL

    rows = _rows() + [{**r, "vehicle": "cybership2"} for r in _rows()]
    rows = [{**r, "scenario": {"s1": "figure8"}.get(r["scenario"], r["scenario"])} for r in rows]
    result = BenchResult(
        out=tmp_path,
        size=FULL,
        rows=rows,
        controllers=["a", "b", "c"],
        scenarios=["figure8", "s2", "s3"],
    )
    write_report(result)
    text = (tmp_path / "report.md").read_text()
    head = text.split("## Protocol")[0]
    # CyberShip II flies the suite at T = 2: its runs last 180 s, the paper AUV's 90 s
    assert "20 samples of 90 s (paper), 180 s (cybership2)" in head
    # a scenario's description is the paper AUV's: on CyberShip II its scales are said
    figure = "a Gerono figure-8, 12 m half-length, one figure in 90 s"
    assert f"### figure8 on paper: {figure}\n" in text
    assert (
        f"### figure8 on cybership2: {figure} (the paper AUV's; here lengths x 0.3, times x 2)"
        in text
    )
    quick = BenchResult(
        out=tmp_path / "q", size=QUICK, rows=_rows(), controllers=["a", "b", "c"],
        scenarios=["s1", "s2", "s3"],
    )  # fmt: skip
    (tmp_path / "q").mkdir()
    write_report(quick)
    assert "3 samples of 20 s." in (tmp_path / "q" / "report.md").read_text()


def test_the_report_writes_every_tune_override_of_a_vehicle(tmp_path, monkeypatch):
    import dataclasses

    from auvtrack.bench import FULL, VEHICLES

    cs2 = VEHICLES["cybership2"]
    tune = {**cs2.tune, "objective": "q90"}  # a text value beside the number
    monkeypatch.setitem(VEHICLES, "cybership2", dataclasses.replace(cs2, tune=tune))
    rows = _rows() + [{**r, "vehicle": "cybership2"} for r in _rows()]
    result = BenchResult(
        out=tmp_path, size=FULL, rows=rows, controllers=["a", "b", "c"],
        scenarios=["s1", "s2", "s3"],
    )  # fmt: skip
    write_report(result)
    text = (tmp_path / "report.md").read_text()
    assert (
        "cybership2 (lengths x 0.3, times x 2, tune.max_command_ratio = 360, "
        "tune.objective = q90)" in text
    )
