"""A trial's record: one Optuna user attribute written in one call, read back with the
attributes an older auvtrack stored one by one."""

import math

import pytest

optuna = pytest.importorskip("optuna")

from auvtrack.campaign.tuning.record import RECORD, record_of, set_record  # noqa: E402


@pytest.fixture
def study(tmp_path):
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna.create_study(storage=f"sqlite:///{tmp_path / 'study.db'}")


def test_a_record_is_one_attribute_and_reads_back_whole(study):
    trial = study.ask()
    record = {"cost": 1.5, "constraints": [-1.0, 0.5], "feasible": False, "iae_x_mean": math.nan}
    set_record(trial, record)
    study.tell(trial, 1.5)
    done = study.trials[0]
    assert list(done.user_attrs) == [RECORD]
    got = record_of(done)
    assert got["cost"] == 1.5 and got["constraints"] == [-1.0, 0.5] and got["feasible"] is False
    assert math.isnan(got["iae_x_mean"])


def test_an_older_study_keyed_attribute_by_attribute_still_reads(study):
    trial = study.ask()
    trial.set_user_attr("cost", 2.0)
    trial.set_user_attr("constraints", [0.0])
    study.tell(trial, 2.0)
    assert record_of(study.trials[0]) == {"cost": 2.0, "constraints": [0.0]}


def test_the_record_wins_over_a_flat_attribute_and_both_are_kept(study):
    trial = study.ask()
    trial.set_user_attr("error", "stale: its process ended during the trial")
    set_record(trial, {"cost": 3.0})
    study.tell(trial, 3.0)
    got = record_of(study.trials[0])
    assert got == {"error": "stale: its process ended during the trial", "cost": 3.0}
