"""The bench's tuning budget: trials per searched option over several sampler seeds, declared
by the suite's sizes, overridable, and said on the leaderboard."""

import json

import pytest

from auvtrack import ConfigError
from auvtrack.bench import FULL, QUICK, VEHICLES, BenchSize, leaderboard, run_bench
from auvtrack.bench.report import budget_text, cell_table, overall_table
from auvtrack.campaign.tuning.space import search_space


def test_the_sizes_declare_trials_per_option_and_seeds():
    assert (FULL.trials_per_dimension, FULL.seeds, FULL.trials) == (5, 3, None)
    assert (QUICK.trials_per_dimension, QUICK.seeds, QUICK.trials) == (1, 2, None)
    assert "5 trial(s) per searched option x 3 sampler seed(s)" == FULL.describe()
    for kwargs, message in (
        ({}, "give either trials_per_dimension .* not neither"),
        ({"trials": 3, "trials_per_dimension": 1}, "not both"),
        ({"trials_per_dimension": 0}, "--trials-per-dim: expected a positive integer"),
        ({"trials_per_dimension": 1, "seeds": 0}, "--seeds: expected a positive integer"),
        # the suite's two vehicles only (an Otter has no scaled paths): said before any work
        (
            {"trials_per_dimension": 1, "vehicles": ("otter",)},
            r"vehicles: expected some of \['paper', 'cybership2'\], got \['otter'\]",
        ),
        ({"trials_per_dimension": 1, "vehicles": ()}, "vehicles: expected some of"),
    ):
        with pytest.raises(ConfigError, match=message):
            BenchSize("bad", train_samples=1, eval_samples=1, duration=2.0, **kwargs)


def test_each_controller_gets_trials_per_option_times_seeds(tmp_path):
    size = BenchSize(
        "tiny",
        train_samples=1,
        eval_samples=2,
        duration=2.0,
        trials_per_dimension=1,
        seeds=2,
        vehicles=("paper",),
    )
    res = run_bench(
        tmp_path, size=size, controllers=["pid", "backstepping"], scenario_names=["sine"]
    )
    assert res.complete
    dims = {c: len(search_space(c)) for c in ("pid", "backstepping")}
    assert dims == {"pid": 3, "backstepping": 2}  # the budget differs by the space's size
    tuned = json.loads((tmp_path / "tuned.json").read_text())["paper"]
    for c, d in dims.items():
        t = tuned[c]
        assert (t["dimensions"], t["trials_per_dimension"], t["seeds"]) == (d, 1, 2)
        assert t["trials"] == 2 * d  # one study per seed, d trials each
        assert (tmp_path / "tune" / "paper" / c / "seed0" / "study.db").is_file()
        assert (tmp_path / "tune" / "paper" / c / "seed1" / "study.db").is_file()
        assert len(t["seed_best"]) == 2
        if t["training_cost"] is not None:
            assert t["seed_min"] == t["training_cost"] <= t["seed_max"]
    # every row says the budget, and so do the leaderboard and its tables
    assert {(r["controller"], r["tune_trials"], r["tune_seeds"]) for r in res.rows} == {
        ("pid", 6, 2),
        ("backstepping", 4, 2),
    }
    board = leaderboard(res.rows, res.controllers)
    cell = board["cells"][("paper", "sine")]
    header, rows = cell_table(cell)
    col = header.index("tuning trials (options × per option × seeds)")
    by_name = {r[1]: r[col] for r in rows}
    assert by_name == {"PID": "6 (3 × 1 × 2)", "Backstepping": "4 (2 × 1 × 2)"}
    header, rows = overall_table(board["overall"])
    assert sorted(r[header.index("tuning trials")] for r in rows) == ["4", "6"]
    assert "1 trial(s) per searched option x 2 sampler seed(s)" in res.size.describe()


def test_budget_text():
    assert budget_text(95, 19, 1) == "95 (19 × 5 × 1)"
    assert budget_text(30, 19, 1) == "30"  # a fixed count: not a multiple of the options
    assert budget_text(None, 3, 1) == "—"


def test_a_vehicles_tune_overrides_reach_its_studies_and_the_size_keeps_its_own():
    from auvtrack.bench.runner import _tune_data
    from auvtrack.campaign.tuning.settings import parse_tune

    for vehicle, ratio in (("paper", 20.0), ("cybership2", 360.0)):
        data = _tune_data(vehicle, "pid", FULL)
        settings = parse_tune(data)
        assert settings.max_command_ratio == ratio
        assert (settings.samples, settings.seed) == (FULL.train_samples, FULL.seed)
        assert data["loop"] == {"profile": VEHICLES[vehicle].profile}
        assert data["simulation"]["duration"] == FULL.duration * VEHICLES[vehicle].time_scale
