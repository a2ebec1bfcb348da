"""One trial: the training cases run with the suggested options; their rows and cost."""

from __future__ import annotations

import dataclasses
import math

from ..runner import Case, Engine, make_row
from ..spec import CampaignSpec
from .settings import TuneSettings, trial_cost

__all__ = ["run_trial", "trial_summary"]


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
    """(cost, user attributes) of a trial's rows: the cost, the runs not ok, the failed
    ones and the mean IAEs and energy over the runs that finished."""
    ok = [r for r in rows if r["status"] == "ok"]
    attrs = {"diverged": len(rows) - len(ok), "failed": sum(r["failed"] for r in rows)}
    for m in ("iae_x", "iae_y", "iae_psi", "iae_sum"):
        attrs[f"{m}_mean"] = _mean(r[m] for r in ok)
    attrs["energy_mean"] = _mean(r["energy"] for r in ok)
    return trial_cost(rows, settings), attrs


def _mean(values) -> float:
    v = [x for x in values if math.isfinite(x)]
    return sum(v) / len(v) if v else math.nan
