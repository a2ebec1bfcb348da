"""One trial: the training cases run with the suggested options; their rows, cost and parts."""

from __future__ import annotations

import dataclasses
import math

from ..runner import Case, Engine, make_row
from ..spec import CampaignSpec
from .constraints import CONSTRAINT_NAMES, trial_constraints
from .settings import TuneSettings, objective_value, trial_cost

__all__ = ["run_trial", "trial_record", "trial_summary"]


def run_trial(
    engine: Engine, cases: list[Case], train: CampaignSpec, controller: str, kind: str, opts
) -> list[dict]:
    """The campaign rows of ``cases`` (the training samples) run with ``controller`` of
    ``kind`` set to ``opts``, in the order of ``cases``."""
    tspec = dataclasses.replace(train, controllers={controller: (kind, opts)})
    payloads = [
        {
            **c.payload,
            "config": tspec.controller_config(
                controller, {k: v for k, v in c.config.items() if k != "controller"}
            ),
        }
        for c in cases
    ]
    outcomes = dict(engine.run(payloads))  # {case index: outcome}, in finishing order
    return [make_row(c, outcomes[i], tspec) for i, c in enumerate(cases)]


def trial_summary(rows: list[dict], settings: TuneSettings) -> tuple[float, dict]:
    """(cost, record) of a trial's rows: the cost, the runs not ok, the failed
    ones, the mean IAEs and energy over the runs that finished, and the cost's parts:
    ``tracking`` (the objective of the samples' IAE sums, eq. 48 from t0) and ``effort``
    (the objective of effort_weight x energy), over the finished runs."""
    ok = [r for r in rows if r["status"] == "ok"]
    attrs = {"diverged": len(rows) - len(ok), "failed": sum(r["failed"] for r in rows)}
    for m in ("iae_x", "iae_y", "iae_psi", "iae_sum", "iae0_sum"):
        attrs[f"{m}_mean"] = _mean(r[m] for r in ok)
    attrs["energy_mean"] = _mean(r["energy"] for r in ok)
    # the effort columns of the tables (a row of an older log may lack them: NaN then)
    for m in ("command_peak_ratio", "command_variation_sum", "saturated_max"):
        attrs[f"{m}_mean"] = _mean(r[m] for r in ok if m in r)
    fin = [r for r in ok if math.isfinite(r["iae_sum"])]
    attrs["tracking"] = objective_value([r["iae_sum"] for r in fin], settings) if fin else math.nan
    attrs["effort"] = (
        objective_value([settings.effort_weight * r["energy"] for r in fin], settings)
        if fin
        else math.nan
    )
    return trial_cost(rows, settings), attrs


def trial_record(
    rows: list[dict], settings: TuneSettings, tau_max: list, conditions: int = 0
) -> tuple[float, dict]:
    """:func:`trial_summary` plus the constraints (:mod:`.constraints`): each by name
    (``constraint_<name>``), their list in ``constraints`` (Optuna's attribute, feasible
    when every value <= 0), ``feasible``, and the worst sample's ``command_peak_ratio`` and
    ``saturated_max``."""
    cost, attrs = trial_summary(rows, settings)
    values, unmeasured = trial_constraints(rows, tau_max, settings, conditions)
    for name in CONSTRAINT_NAMES:
        attrs[f"constraint_{name}"] = values[name]
    attrs["constraints"] = [values[n] for n in CONSTRAINT_NAMES]
    attrs["feasible"] = all(v <= 0 for v in attrs["constraints"])
    attrs["unmeasured"] = ",".join(unmeasured)
    attrs["saturated_max"] = max(
        (r["saturated_max"] for r in rows if math.isfinite(r["saturated_max"])), default=math.nan
    )
    if "command_peak_ratio" in rows[0]:
        attrs["command_peak_ratio"] = max(
            (r["command_peak_ratio"] for r in rows if math.isfinite(r["command_peak_ratio"])),
            default=math.nan,
        )
    attrs["cost"] = cost
    return cost, attrs


def _mean(values) -> float:
    v = [x for x in values if math.isfinite(x)]
    return sum(v) / len(v) if v else math.nan
