"""Every controller tuned equally, then evaluated on held-out samples.

Each controller gets the same trial budget, cost and training samples
(:func:`~.optimiser.tune`); the tuned controllers then meet in one campaign on the
evaluation stream (:data:`~auvtrack.campaign.draws.EVALUATION`), which no trial has
seen, with its report.
"""

from __future__ import annotations

import copy
from pathlib import Path

from ...controllers import CONTROLLERS
from ..log import atomic_write
from ..report import write_csv, write_outputs
from ..runner import Engine, run_campaign
from ..spec import parse_campaign
from .optimiser import tune

__all__ = ["tune_all"]


def tune_all(
    data: dict,
    trials: int,
    out,
    *,
    workers: int | None = None,
    resume: bool = False,
    samples: int | None = None,
    duration: float | None = None,
    eval_samples: int | None = None,
    controllers=None,
    progress=None,
) -> dict:
    """Tune every registered controller (or ``controllers``) with the same trial budget,
    cost and training samples, then evaluate each tuned controller on held-out samples.

    Writes ``DIR/<controller>/`` per study, ``DIR/tuned.csv``/``.md`` (best options and
    training cost) and ``DIR/evaluation/`` (a campaign of the tuned controllers on the
    evaluation stream, which no trial has seen).
    """
    labels = list(controllers or CONTROLLERS)
    out = Path(out)
    camp = dict(data.get("campaign", {}))
    tuned, rows = {}, []
    with Engine(workers) as eng:
        for j, label in enumerate(labels):
            step = (
                (lambda k, n, j=j: progress(j * trials + k, len(labels) * trials))
                if progress is not None
                else None
            )
            res = tune(
                data,
                label,
                trials,
                out / label,
                resume=resume,
                samples=samples,
                duration=duration,
                engine=eng,
                progress=step,
            )
            tuned[label] = res
            st = res["study"]
            rows.append(
                {
                    "controller": label,
                    "kind": res["kind"],
                    "trials": len(st.trials),
                    "best_trial": st.best_trial.number,
                    "training_cost": st.best_value,
                    "training_samples": res["settings"].samples,
                    **{f"param_{k}": v for k, v in res["best"].items()},
                }
            )
        write_csv(out / "tuned.csv", rows)
        eval_data = copy.deepcopy(data)
        eval_data.pop("tune", None)
        eval_data.pop("controller", None)
        eval_data["campaign"] = {
            **camp,
            "controllers": labels,
            "reference": camp.get("reference") if camp.get("reference") in labels else labels[0],
            "options": {lab: {"kind": tuned[lab]["kind"], **tuned[lab]["best"]} for lab in labels},
        }
        spec = parse_campaign(eval_data, samples=eval_samples, duration=duration)
        ev_out = out / "evaluation"
        ev_out.mkdir(parents=True, exist_ok=True)
        result = run_campaign(spec, ev_out, resume=resume, engine=eng)
    intro = [
        ("h2", "How each controller was tuned"),
        (
            "p",
            f"Every controller: Optuna TPE, {trials} trials, the same cost (mean over "
            f"{rows[0]['training_samples']} training samples of IAE x + y + ψ + "
            f"{tuned[labels[0]]['settings'].effort_weight:g} × energy; a diverged run "
            f"costs {tuned[labels[0]]['settings'].divergence_penalty:g}) and the same "
            f"training samples, drawn from a stream no evaluation sample comes from. "
            f"Trial 0 of each study is the controller's default options.",
        ),
        (
            "table",
            ["controller", "trials", "best training cost", "best options"],
            [
                [
                    r["controller"],
                    str(r["trials"]),
                    f"{r['training_cost']:.4g}",
                    _options_text(tuned[r["controller"]]["best"]),
                ]
                for r in rows
            ],
        ),
    ]
    report = write_outputs(
        result, ev_out, title="Each controller tuned equally: held-out evaluation", intro=intro
    )
    md = "\n".join(
        ["| controller | trials | best training cost | best options |", "|---|---|---|---|"]
        + [
            f"| {r['controller']} | {r['trials']} | {r['training_cost']:.4g} | "
            + _options_text(tuned[r["controller"]]["best"])
            + " |"
            for r in rows
        ]
    )
    atomic_write(out / "tuned.md", md + "\n")
    return {"tuned": tuned, "rows": rows, "evaluation": result, "report": report}


def _options_text(best: dict) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in best.items())
