"""The best options of a study evaluated on fresh samples, next to their training numbers.

A study's best cost is in-sample: the sampler chose the options that did best on those
very samples. The held-out evaluation runs the best options as a campaign
(:func:`~auvtrack.campaign.run_campaign`) on ``holdout_samples`` samples of the
evaluation stream (:data:`~auvtrack.campaign.draws.EVALUATION`). The training samples
come from the training stream: every draw is its own child of the campaign's
``SeedSequence`` with spawn key ``(stream, sample, quantity)`` (:mod:`..draws`), so the
two sets never share a draw, whatever their sizes. The table ``holdout.csv``/``.md``
gives both sets side by side, with their failures counted.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from ..log import atomic_write
from ..report import write_csv
from ..runner import run_campaign
from .record import record_of
from .settings import objective_value, sample_costs

__all__ = ["HOLDOUT_COLUMNS", "holdout_evaluation", "holdout_rows"]

HOLDOUT_COLUMNS = (
    ("set", "samples"),
    ("samples", "n"),
    ("cost", "cost"),
    ("tracking", "IAE sum (t0)"),
    ("iae0_sum", "IAE sum (0)"),
    ("energy", "energy [N² s]"),
    ("saturated_max", "saturated max"),
    ("failed", "failed"),
    ("diverged", "diverged"),
)


def _mean(values) -> float:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    return sum(v) / len(v) if v else math.nan


def holdout_rows(best_trial, rows: list[dict], settings, training_samples: int) -> list[dict]:
    """The two rows of the table: the best trial's training numbers (its record)
    and the held-out campaign's ``rows``, each with its failures counted."""
    a = record_of(best_trial)
    ok = [r for r in rows if r["status"] == "ok"]
    fin = [r for r in ok if math.isfinite(r["iae_sum"])]
    return [
        {
            "set": "training (in-sample)",
            "samples": training_samples,
            "cost": a.get("cost", math.nan),
            "tracking": a.get("tracking", math.nan),
            "iae0_sum": a.get("iae0_sum_mean", math.nan),
            "energy": a.get("energy_mean", math.nan),
            "saturated_max": a.get("saturated_max", math.nan),
            "failed": a.get("failed", 0),
            "diverged": a.get("diverged", 0),
        },
        {
            "set": "held out",
            "samples": len(rows),
            "cost": objective_value(sample_costs(rows, settings), settings),
            "tracking": objective_value([r["iae_sum"] for r in fin], settings) if fin else math.nan,
            "iae0_sum": _mean(r["iae0_sum"] for r in ok),
            "energy": _mean(r["energy"] for r in ok),
            "saturated_max": max(
                (r["saturated_max"] for r in ok if math.isfinite(r["saturated_max"])),
                default=math.nan,
            ),
            "failed": sum(bool(r["failed"]) for r in rows),
            "diverged": len(rows) - len(ok),
        },
    ]


def holdout_evaluation(res: dict, out, samples: int, *, workers=None, engine=None) -> dict:
    """Run the best options of the study result ``res`` (:func:`~.optimiser.tune`) on
    ``samples`` held-out samples in ``out``; write ``holdout.csv`` and ``holdout.md`` beside
    it. Returns ``{"campaign": CampaignResult, "rows": the table's rows}``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    controller = res["controller"]
    spec = dataclasses.replace(
        res["spec"], controllers={controller: (res["kind"], res["best"])}, samples=samples
    )
    # a new evaluation each time: the best options may have changed since the last one
    result = run_campaign(spec, out / "campaign", workers=workers, engine=engine, resume=False)
    rows = holdout_rows(res["best_trial"], result.rows, res["settings"], res["settings"].samples)
    write_csv(out / "holdout.csv", rows)
    atomic_write(out / "holdout.md", markdown(rows))
    return {"campaign": result, "rows": rows}


def markdown(rows: list[dict]) -> str:
    """The held-out table as Markdown."""
    head = "| " + " | ".join(t for _, t in HOLDOUT_COLUMNS) + " |"
    lines = [head, "|" + "---|" * len(HOLDOUT_COLUMNS)]
    for r in rows:
        cells = [
            f"{r[k]:.4g}" if isinstance(r[k], float) else str(r[k]) for k, _ in HOLDOUT_COLUMNS
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
