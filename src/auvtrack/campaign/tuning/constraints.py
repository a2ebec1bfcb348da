"""The hard constraints of a trial: what makes its options infeasible, whatever their cost.

Each constraint is one number, feasible when <= 0 (Optuna's convention for a sampler's
``constraints_func``, stored as ``"constraints"`` in the trial's record, :mod:`.record`), taken
over the worst of the trial's training samples, since a gain that breaks the vehicle
on one plant of the uncertainty is not a gain to fly:

- ``command_peak``: max over samples of ``command_peak_ratio`` (max over channels and
  time of |tau_cmd_i| / tau_max_i) minus ``max_command_ratio``;
- ``saturated``: max over samples and channels of ``saturated_*`` minus
  ``max_saturated_time``;
- ``command_variation``: max over samples and channels of ``command_variation_t0_c`` /
  tau_max_c (the command's total variation per second over the scored window t >= t0,
  the IAE's, relative to its limit) minus ``max_command_variation``. The window leaves
  the initial transient out: every controller's command jumps from 0 to its limit when
  it meets the offset start, and over a whole 20 s run (``bench --quick``, half of it
  transient) that alone broke the bound for PID, backstepping and SMC's default gains,
  whose commands after t0 are smooth; chattering is a steady-state property;
- ``failed``: the number of samples whose run did not finish ("diverged", "error") or
  whose verdict is not "tracked" (the campaign's failure rule);
- ``conditions``: the number of the controller's own stability conditions that fail
  (the proposed controller's ESO and Theorem 2, :func:`auvtrack.config.check_conditions`,
  the checks of ``auvtrack check``); 0 for a controller that states none.

A metric a row does not carry (an accumulator without ``command_peak_ratio`` or
``command_variation_t0_*``) leaves its constraint unmeasured: it is listed in
``unmeasured`` and counts as met, so that the other constraints still apply; a metric
present but NaN (a run that ended too early to measure it) counts as broken.
"""

from __future__ import annotations

import math

from ...config import check_conditions, parse_config
from .record import record_of
from .settings import TuneSettings

__all__ = [
    "CHANNELS",
    "CHATTER",
    "best_feasible",
    "CONSTRAINT_NAMES",
    "conditions_broken",
    "feasible",
    "trial_constraints",
    "trial_cost_of",
]

CHANNELS = ("x", "y", "psi")
CHATTER = "command_variation_t0"
"""The metric of the chattering constraint: the command's total variation per second from
t0 (:data:`auvtrack.metrics.DECLARED`)."""
CONSTRAINT_NAMES = ("command_peak", "saturated", "command_variation", "failed", "conditions")


def conditions_broken(config: dict) -> list[str]:
    """The ids of the stability conditions the controller of run ``config`` breaks.

    Only the proposed controller states conditions checkable from its gains
    (:mod:`auvtrack.conditions`); any other kind breaks none.
    """
    cfg = parse_config(config)
    if cfg.controller.kind != "proposed":
        return []
    return [r["id"] for r in check_conditions(cfg) if not r["passed"]]


def _worst(values) -> float:
    """Max of values, NaN (not measured on a sample) counting as +inf."""
    out = -math.inf
    for v in values:
        v = math.nan if v is None else float(v)
        out = math.inf if math.isnan(v) else max(out, v)
    return out


def trial_constraints(
    rows: list[dict],
    tau_max: list,
    settings: TuneSettings,
    conditions: int = 0,
) -> tuple[dict, list[str]]:
    """(constraint name -> value, feasible when <= 0; the unmeasured names) of a trial.

    Parameters
    ----------
    rows : list of dict
        The campaign rows of the trial's training samples.
    tau_max : list of (3,) sequences
        The input limits of each row's case [N, N, N m] (a drawn plant may change them).
    settings : TuneSettings
        The bounds (``max_command_ratio``, ``max_saturated_time``,
        ``max_command_variation``).
    conditions : int
        How many of the controller's stability conditions fail (:func:`conditions_broken`).
    """
    unmeasured = []
    out = {}
    if all("command_peak_ratio" in r for r in rows):
        out["command_peak"] = _worst(r["command_peak_ratio"] for r in rows) - (
            settings.max_command_ratio
        )
    else:
        unmeasured.append("command_peak")
        out["command_peak"] = 0.0
    out["saturated"] = _worst(r.get(f"saturated_{c}") for r in rows for c in CHANNELS) - (
        settings.max_saturated_time
    )
    if all(f"{CHATTER}_{c}" in r for r in rows for c in CHANNELS):
        out["command_variation"] = _worst(
            _ratio(r[f"{CHATTER}_{c}"], lim[k])
            for r, lim in zip(rows, tau_max, strict=True)
            for k, c in enumerate(CHANNELS)
        ) - (settings.max_command_variation)
    else:
        unmeasured.append("command_variation")
        out["command_variation"] = 0.0
    out["failed"] = float(sum(r["status"] != "ok" or bool(r.get("failed")) for r in rows))
    out["conditions"] = float(conditions)
    # Optuna needs finite numbers; a broken-by-NaN constraint stays broken at a large value
    return {k: (v if math.isfinite(v) else 1e300) for k, v in out.items()}, unmeasured


def _ratio(value, limit) -> float:
    value = math.nan if value is None else float(value)
    limit = float(limit)
    if limit <= 0:  # a channel without authority: its command varies only if it is asked to
        return 0.0 if value == 0 else math.inf
    return value / limit


def feasible(trial) -> bool:
    """Whether a finished trial met every constraint (``constraints`` of its record);
    a trial without the attribute (a study of an older auvtrack) counts as feasible."""
    values = record_of(trial).get("constraints")
    return values is None or all(v <= 0 for v in values)


def trial_cost_of(trial) -> float:
    """The scalar cost of a finished trial: its ``cost`` attribute (a Pareto study's trial
    has two objective values), else its value."""
    cost = record_of(trial).get("cost")
    return float(cost if cost is not None else trial.value)


def best_feasible(study):
    """The finished feasible trial of least cost, or None when no trial is feasible."""
    done = [
        t for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE" and feasible(t)
    ]
    return min(done, key=lambda t: (trial_cost_of(t), t.number), default=None)
