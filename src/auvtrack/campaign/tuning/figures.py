"""The figures of a study: its optimisation history and its parameter importances."""

from __future__ import annotations

import numpy as np

from ...plots import subplots

__all__ = ["history_figure", "importance_figure", "importances"]


def importances(study) -> dict:
    """Parameter importances by Optuna's PED-ANOVA evaluator (no scikit-learn needed, unlike
    its fANOVA default): how much each parameter separates the best 10 % of trials from
    the rest. {} when undefined (fewer than two finished trials, no parameters)."""
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if len(complete) < 2 or not complete[0].params:
        return {}
    try:
        return optuna.importance.get_param_importances(
            study, evaluator=optuna.importance.PedAnovaImportanceEvaluator()
        )
    except (RuntimeError, ValueError, ZeroDivisionError):
        return {}


def history_figure(study, controller: str):
    """Cost of every trial and the best so far."""
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

    fig, ax = subplots(figsize=(7.5, 4.2))
    tr = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    x = np.array([t.number for t in tr])
    y = np.array([t.value for t in tr])
    ax.scatter(x, y, s=12, color="tab:blue", label="trial")
    ax.step(x, np.minimum.accumulate(y), where="post", color="tab:red", label="best so far")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("cost")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(f"Optimisation history: {controller}")
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.13, top=0.9)
    return fig


def importance_figure(imp: dict, controller: str):
    """Horizontal bars of the parameter importances."""
    fig, ax = subplots(figsize=(7.0, 0.5 * len(imp) + 1.5))
    names = list(imp)[::-1]
    ax.barh(names, [imp[n] for n in names], color="tab:blue")
    ax.set_xlabel("importance (PED-ANOVA)")
    ax.set_title(f"Parameter importance: {controller}")
    ax.grid(alpha=0.3, axis="x")
    fig.subplots_adjust(left=0.3, right=0.97, bottom=0.6 / (0.5 * len(imp) + 1.5) + 0.1, top=0.85)
    return fig
