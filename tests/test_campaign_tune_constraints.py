"""Constrained robust tuning (issue 16 §3): constraints, objective, budget, seeds, held out."""

import csv
import json
import math

import pytest
from tune_data import LOOSE_TUNE as LOOSE

from auvtrack import ConfigError
from auvtrack.campaign import TRAINING, build_cases
from auvtrack.campaign.tune import parse_tune, trial_cost, tune
from auvtrack.campaign.tuning.constraints import conditions_broken, trial_constraints
from auvtrack.campaign.tuning.files import pareto_front
from auvtrack.campaign.tuning.optimiser import apply_profile, study_spec
from auvtrack.campaign.tuning.record import record_of
from auvtrack.campaign.tuning.seeds import seed_spread
from auvtrack.config import check_conditions, load_config, read_toml


def _row(**kw):
    row = {
        "status": "ok",
        "failed": False,
        "iae_sum": 1.0,
        "energy": 10.0,
        "saturated_x": 0.0,
        "saturated_y": 0.0,
        "saturated_psi": 0.0,
        "command_peak_ratio": 0.5,
        "command_variation_x": 8.0,
        "command_variation_y": 8.0,
        "command_variation_psi": 0.5,
        "command_variation_t0_x": 8.0,
        "command_variation_t0_y": 8.0,
        "command_variation_t0_psi": 0.5,
    }
    row.update(kw)
    return row


def test_a_high_gain_trial_is_infeasible_whatever_its_cost():
    s = parse_tune({})
    lim = [[80.0, 80.0, 5.0]] * 2
    calm, unmeasured = trial_constraints([_row(), _row()], lim, s)
    assert unmeasured == [] and all(v <= 0 for v in calm.values())
    # the tuned proposed gains: command 1870 x tau_max, chattering, 99 % saturated
    wild = _row(
        iae_sum=0.004,
        command_peak_ratio=1871.1,
        saturated_y=0.99,
        command_variation_t0_x=4537.0,
    )
    values, _ = trial_constraints([_row(), wild], lim, s)
    assert values["command_peak"] == pytest.approx(1871.1 - 20.0)
    assert values["saturated"] == pytest.approx(0.99 - 0.2)
    assert values["command_variation"] == pytest.approx(4537.0 / 80 - 5.0)
    # the chattering bound reads the scored window (after t0): a command that varies in the
    # initial transient only (whole run 600 N/s = 7.5 tau_max/s) is within it
    transient = _row(command_variation_x=600.0, command_variation_t0_x=40.0)
    values, _ = trial_constraints([transient], lim[:1], s)
    assert values["command_variation"] == pytest.approx(40.0 / 80 - 5.0)
    # one failed sample, and a broken stability condition, each infeasible on its own
    values, _ = trial_constraints([_row(), _row(failed=True)], lim, s, conditions=2)
    assert values["failed"] == 1.0 and values["conditions"] == 2.0
    assert trial_cost([_row(), wild], s) < trial_cost([_row(), _row()], s)  # cheaper, yet out
    # a metric the accumulator does not carry is said unmeasured, the others still apply
    bare = {k: v for k, v in wild.items() if not k.startswith("command_")}
    values, unmeasured = trial_constraints([bare], lim[:1], s)
    assert unmeasured == ["command_peak", "command_variation"]
    assert values["saturated"] > 0
    # NaN: measured but not measurable (the run ended early) is broken
    values, _ = trial_constraints([_row(saturated_x=math.nan)], lim[:1], s)
    assert values["saturated"] > 1e100


def test_objective_mean_or_quantile_and_keys_validated_by_name():
    rows = [_row(iae_sum=float(v), energy=0.0) for v in (1, 2, 3, 4, 10)]
    assert trial_cost(rows, parse_tune({})) == pytest.approx(4.0)
    assert trial_cost(rows, parse_tune({"tune": {"objective": "q50"}})) == pytest.approx(3.0)
    assert trial_cost(rows, parse_tune({"tune": {"objective": "q90"}})) == pytest.approx(7.6)
    for bad, msg in (
        ({"objective": "median"}, r"^tune\.objective: expected \"mean\" or \"qNN\""),
        ({"objective": "q100"}, r"^tune\.objective"),
        ({"profile": "fast"}, r"^tune\.profile: expected one of 'ideal', 'realistic', 'basin'"),
        ({"max_command_ratio": 0}, r"^tune\.max_command_ratio: expected a positive number"),
        ({"max_saturated_time": 1.5}, r"^tune\.max_saturated_time: a fraction"),
        ({"trials_per_dimension": 0}, r"^tune\.trials_per_dimension: expected a positive"),
        ({"seeds": 1.5}, r"^tune\.seeds: expected a positive integer"),
    ):
        with pytest.raises(ConfigError, match=msg):
            parse_tune({"tune": bad})
    with pytest.raises(ConfigError, match=r"^--patience: expected a positive integer"):
        parse_tune({}, patience=0)
    s = parse_tune({})
    assert (s.profile, s.max_command_ratio, s.max_saturated_time) == ("realistic", 20.0, 0.2)


def test_trials_per_dimension_sets_the_budget_and_holdout_is_disjoint(tmp_path):
    res = tune(
        LOOSE,
        "pid",
        None,
        tmp_path,
        workers=1,
        trials_per_dimension=1,
        holdout=True,
        holdout_samples=2,
    )
    b = res["budget"]
    assert (b["dimensions"], b["trials"], b["target"], b["per_dimension"]) == (3, 3, 3, 1.0)
    assert b["stopped"] == "budget" and res["status"] == "ok"
    attrs = record_of(res["best_trial"])  # the accumulator measures every constraint
    assert attrs["unmeasured"] == "" and 0 < attrs["command_peak_ratio"] < math.inf
    assert res["parts"]["tracking"] + res["parts"]["effort"] == pytest.approx(res["best_value"])
    # held out: fresh samples of the evaluation stream, none of them a training draw
    train = {c.values["mass_scale"] for c in build_cases(res["spec"], stream=TRAINING)[:2]}
    held = res["holdout"]["campaign"].rows
    assert len(held) == 2 and not train & {r["mass_scale"] for r in held}
    table = list(csv.DictReader((tmp_path / "holdout" / "holdout.csv").open()))
    assert [r["set"] for r in table] == ["training (in-sample)", "held out"]
    assert [int(r["samples"]) for r in table] == [2, 2]
    assert int(table[1]["failed"]) == sum(bool(r["failed"]) for r in held)
    # patience 1: the study stops one trial after its best, before the 10 asked
    res = tune(LOOSE, "pid", 10, tmp_path / "p", workers=1, patience=1)
    best = res["best_trial"].number
    assert res["budget"]["stopped"] == "patience" and res["budget"]["trials"] == best + 2


def test_seeds_report_the_spread_of_the_best_value(tmp_path):
    res = tune(LOOSE, "pid", 2, tmp_path, workers=1, seeds=2)
    per = [r["best_value"] for r in res["per_seed"]]
    sp = res["seeds"]
    assert [r["seed"] for r in sp["rows"]] == [0, 1]
    assert (sp["min"], sp["max"], sp["median"]) == pytest.approx((min(per), max(per), sum(per) / 2))
    assert res["best_value"] == min(per)
    for s in (0, 1):
        assert res["per_seed"][s]["study"].study_name == f"auvtrack-pid-seed{s}"
        assert (tmp_path / f"seed{s}" / "study.db").exists()
    assert (tmp_path / "best.toml").read_text() == (
        tmp_path / f"seed{per.index(min(per))}" / "best.toml"
    ).read_text()
    assert seed_spread([1.0, math.nan, 3.0]) == {
        "median": 2.0,
        "min": 1.0,
        "max": 3.0,
        "feasible": 2,
    }


def test_pareto_study_writes_its_feasible_front(tmp_path):
    res = tune(LOOSE, "pid", 4, tmp_path, workers=1, pareto=True)
    front = pareto_front(res["study"])
    # least cost = IAE + w x energy of a feasible trial: a weighted sum, so on the front
    assert res["best_trial"].number in {t.number for t in front}
    rows = list(csv.DictReader((tmp_path / "pareto.csv").open()))
    pts = [(float(r["iae_sum"]), float(r["energy"])) for r in rows]
    for a in pts:  # no point of the front dominates another
        assert not any(b != a and b[0] <= a[0] and b[1] <= a[1] for b in pts)
    assert (tmp_path / "pareto.png").exists()


@pytest.mark.slow
def test_the_best_of_a_proposed_study_passes_auvtrack_check(tmp_path):
    data = {
        "simulation": {"duration": 30.0},
        "metrics": {"t0": 10.0},
        "campaign": {"controllers": ["proposed"]},
        "tune": {"samples": 2, "profile": "ideal"},
        "uncertainty": {"mass_scale": {"dist": "uniform", "low": 0.9, "high": 1.1}},
    }
    res = tune(data, "proposed", 10, tmp_path, workers=1)
    assert res["status"] == "ok"
    cfg = load_config(tmp_path / "best.toml")
    assert all(r["passed"] for r in check_conditions(cfg))
    for t in res["study"].trials:
        if t.state.name == "COMPLETE" and record_of(t)["conditions_broken"]:
            assert record_of(t)["constraint_conditions"] > 0 and not record_of(t)["feasible"]
    assert record_of(res["best_trial"])["feasible"]
    # ESO gains against eq. (15) (beta1 beta2 > beta3): refused by the conditions
    text = read_toml(tmp_path / "best.toml")
    assert conditions_broken(text) == []
    text["controller"]["eso_beta3"] = [1e6, 1e6, 1e6]
    assert "eso_eq15" in conditions_broken(text)


def test_cli_says_when_no_trial_is_feasible_and_writes_no_best(tmp_path, capsys):
    from auvtrack.cli import main

    cfg = tmp_path / "c.toml"  # 2 s from the paper's start: saturated throughout
    cfg.write_text(
        '[simulation]\nduration = 2.0\n[metrics]\nt0 = 0.5\n[campaign]\ncontrollers = ["pid"]\n'
        '[tune]\nsamples = 1\nprofile = "ideal"\n'
    )
    out = tmp_path / "o"
    assert main(["tune", str(cfg), "-c", "pid", "--trials-per-dim", "1", "--out", str(out)]) == 1
    captured = capsys.readouterr()
    assert "budget: 3 trials for 3 searched options (1 per dimension" in captured.out
    assert "pid: no feasible trial among 3 (constraints broken: " in captured.err
    assert "saturated in 3" in captured.err
    assert not (out / "best.toml").exists() and (out / "trials.csv").exists()


def test_the_loop_profile_of_tune_is_written_into_the_trials_config(tmp_path):
    data = {**LOOSE, "tune": {k: v for k, v in LOOSE["tune"].items() if k != "profile"}}
    assert study_spec(data, "pid", None, profile="realistic").base["loop"]["profile"] == (
        "realistic"
    )
    with pytest.raises(ConfigError, match=r"^tune\.profile: 'ideal' but loop\.profile is"):
        apply_profile({"loop": {"profile": "realistic"}}, "ideal")
    res = tune(data, "pid", 1, tmp_path, workers=1)  # [tune] profile defaults to realistic
    assert res["settings"].profile == "realistic"
    assert load_config(tmp_path / "best.toml").loop.profile == "realistic"
    # a file that sets [loop] profile and no [tune] profile keeps its own
    ideal = {**data, "loop": {"profile": "ideal"}}
    res = tune(ideal, "pid", 1, tmp_path / "own", workers=1)
    assert res["spec"].base["loop"]["profile"] == "ideal"
    # and the study records and reports the profile its trials ran under, not the default
    assert res["settings"].profile == "ideal"
    assert json.loads((tmp_path / "own" / "tune.json").read_text())["tune"]["profile"] == "ideal"
