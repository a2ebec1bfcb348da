"""What a finished trial recorded: its cost, its parts, its constraints, its verdicts.

A trial's record is one Optuna user attribute, ``"record"``, a mapping written in one
call when the trial is told. Optuna commits every ``set_user_attr`` as its own SQLite
transaction, so a record's 25 keys written one by one cost 25 commits a trial
(``benchmarks/bench_tune_storage.py``: 254 ms a trial key by key against 72 ms in one
call, on this 2-core machine at load 3-5). Studies written by an older auvtrack
hold the same keys as separate attributes: :func:`record_of` reads both.
"""

from __future__ import annotations

__all__ = ["RECORD", "record_of", "set_record"]

RECORD = "record"
"""The user attribute holding a trial's record."""


def record_of(trial) -> dict:
    """The record of ``trial`` (a FrozenTrial or a live Trial): the keys of its
    ``"record"`` attribute, and any key an older auvtrack stored as an attribute of its
    own (``"error"`` of a failed point among them)."""
    attrs = trial.user_attrs
    flat = {k: v for k, v in attrs.items() if k != RECORD}
    return {**flat, **attrs.get(RECORD, {})}


def set_record(trial, record: dict) -> None:
    """Store ``record`` as the trial's record, in one storage call."""
    trial.set_user_attr(RECORD, dict(record))
