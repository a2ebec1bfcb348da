"""The files of a study: ``best.toml``, ``trials.csv``, ``history.png``, ``importance.png``,
and for a two-objective study ``pareto.csv`` and ``pareto.png``."""

from __future__ import annotations

import copy
import math
from pathlib import Path

from ...config import parse_config, resolved_toml
from ...plots import save
from ..log import atomic_write
from ..report import write_csv
from ..spec import CampaignSpec
from .constraints import best_feasible, feasible, trial_cost_of
from .figures import history_figure, importance_figure, importances, pareto_figure
from .record import record_of

__all__ = ["best_config", "pareto_front", "write_study"]


def best_config(spec: CampaignSpec, controller: str, kind: str, options: dict) -> dict:
    """The run config of the tuned controller (the campaign's base plus [controller])."""
    cfg = copy.deepcopy(spec.base)
    cfg["controller"] = {"kind": kind, **options}
    return cfg


def pareto_front(study) -> list:
    """The feasible finished trials of a two-objective study that no other feasible trial
    dominates (no worse in both objectives, better in one), by the first objective."""
    done = [
        t
        for t in study.trials
        if t.state.name == "COMPLETE" and feasible(t) and t.values is not None
    ]
    front = [
        t
        for t in done
        if not any(
            all(a <= b for a, b in zip(o.values, t.values, strict=True))
            and any(a < b for a, b in zip(o.values, t.values, strict=True))
            for o in done
        )
    ]
    return sorted(front, key=lambda t: (t.values[0], t.number))


def write_study(
    study, out: Path, spec: CampaignSpec, controller: str, kind: str, space: dict, *, best=None
) -> list[Path]:
    """best.toml (of the ``best`` trial, by default the feasible trial of least cost; none
    when no trial is feasible, and a best.toml of an earlier run of the folder is removed),
    trials.csv, the history and importance figures, and a two-objective study's front."""
    files = []
    complete = [t for t in study.trials if t.state.name == "COMPLETE"]
    best = best if best is not None else best_feasible(study)
    if best is not None:
        options = {**spec.controllers[controller][1], **best.params}
        cfg = parse_config(best_config(spec, controller, kind, options))
        header = (
            f"# auvtrack tune: best feasible of {len(complete)} trials for {controller}, "
            f"cost {trial_cost_of(best):.6g} (trial {best.number}; tracking "
            f"{record_of(best).get('tracking', math.nan):.6g}, effort "
            f"{record_of(best).get('effort', math.nan):.6g})\n"
        )
        files.append(atomic_write(out / "best.toml", header + resolved_toml(cfg)))
    else:
        (out / "best.toml").unlink(missing_ok=True)
    rows = []
    for t in study.trials:
        record = record_of(t)
        rows.append(
            {
                "trial": t.number,
                "state": t.state.name,
                "cost": record.get("cost", t.value if len(study.directions) == 1 else None)
                if t.state.name == "COMPLETE"
                else math.nan,
                **{f"param_{k}": v for k, v in t.params.items()},
                **{k: v for k, v in record.items() if k != "constraints"},
            }
        )
    columns = list(dict.fromkeys(k for r in rows for k in r))  # a failed trial has fewer
    files.append(write_csv(out / "trials.csv", rows, columns))
    if complete:
        files.append(save(history_figure(study, controller), out / "history.png"))
        imp = importances(study)
        if imp:
            files.append(save(importance_figure(imp, controller), out / "importance.png"))
    if len(study.directions) == 2 and complete:
        front = pareto_front(study)
        files.append(
            write_csv(
                out / "pareto.csv",
                [
                    {
                        "trial": t.number,
                        "iae_sum": t.values[0],
                        "energy": t.values[1],
                        "cost": trial_cost_of(t),
                        **{f"param_{k}": v for k, v in t.params.items()},
                    }
                    for t in front
                ],
            )
        )
        files.append(save(pareto_figure(study, front, controller), out / "pareto.png"))
    return files
