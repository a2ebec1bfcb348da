"""The files of a study: ``best.toml``, ``trials.csv``, ``history.png``, ``importance.png``."""

from __future__ import annotations

import copy
import math
from pathlib import Path

from ...config import parse_config, resolved_toml
from ...plots import save
from ..log import atomic_write
from ..report import write_csv
from ..spec import CampaignSpec
from .figures import history_figure, importance_figure, importances

__all__ = ["best_config", "write_study"]


def best_config(spec: CampaignSpec, controller: str, kind: str, options: dict) -> dict:
    """The run config of the tuned controller (the campaign's base plus [controller])."""
    cfg = copy.deepcopy(spec.base)
    cfg["controller"] = {"kind": kind, **options}
    return cfg


def write_study(
    study, out: Path, spec: CampaignSpec, controller: str, kind: str, space: dict
) -> list[Path]:
    """best.toml, trials.csv and the history and importance figures."""
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

    files = []
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if complete:
        best = {**spec.controllers[controller][1], **study.best_params}
        cfg = parse_config(best_config(spec, controller, kind, best))
        header = (
            f"# auvtrack tune: best of {len(complete)} trials for {controller}, cost "
            f"{study.best_value:.6g} (trial {study.best_trial.number})\n"
        )
        files.append(atomic_write(out / "best.toml", header + resolved_toml(cfg)))
    rows = []
    for t in study.trials:
        rows.append(
            {
                "trial": t.number,
                "state": t.state.name,
                "cost": t.value if t.value is not None else math.nan,
                **{f"param_{k}": v for k, v in t.params.items()},
                **{k: v for k, v in t.user_attrs.items()},
            }
        )
    files.append(write_csv(out / "trials.csv", rows))
    if complete:
        files.append(save(history_figure(study, controller), out / "history.png"))
        imp = importances(study)
        if imp:
            files.append(save(importance_figure(imp, controller), out / "importance.png"))
    return files
