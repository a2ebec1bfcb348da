"""``[tune]``: the training samples, the objective and its weights, the constraints, the budget.

The cost of one training sample is

    c_i  = IAE_x + IAE_y + IAE_psi + effort_weight * energy      (run finished ok)
    c_i  = divergence_penalty                                     (run diverged)

with IAE of eq. (48) from ``metrics.t0`` and energy = integral of ||tau||^2 dt
(metric ``energy``); the cost of a trial is the ``objective`` over its samples:
their mean (``"mean"``) or a quantile (``"q90"``: the 90th percentile, a cost that
a few bad plants cannot hide behind many good ones). ``divergence_penalty`` = 1000
is far above any finished run's cost (IAE sums of a few m s); it must be positive,
since a diverged run costing 0 would be the best trial.

The effort term's share is measured, not guessed (this docstring once said 5-10 %).
On the best feasible trial of ``auvtrack tune CONFIG --controller C --trials 20``
(the paper scenario, 30 s, t0 = 10 s, 2 training samples with mass x0.9-1.1, ideal
loop, default constraints; config and table in docs/campaigns-and-tuning.md, "Cost
parts"), ``effort_weight`` x energy is 2.4 % of the proposed controller's cost
(tracking 0.622, effort 0.0152), 18 % of B-ORL's (0.130, 0.0287) and 5.9 % of PID's
(0.278, 0.0175). Without the peak-command and chattering constraints the same studies
chose gains whose effort was 69-72 % of their cost: unconstrained, the tuner buys
the last factor of IAE with command. The tables report both parts (``tracking`` and
``effort``) so that a ranking by cost is never mistaken for a ranking by IAE.

A trial is infeasible (Optuna's constraints, :mod:`.constraints`) when, on any of
its training samples, the peak command exceeds ``max_command_ratio`` x tau_max,
a channel is saturated for more than ``max_saturated_time`` of the run, a channel's
command varies by more than ``max_command_variation`` x tau_max per second after t0, the
run fails (not "ok", or its verdict is not "tracked"), or the controller's own
stability conditions fail (the proposed controller: ``auvtrack check``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..._validation import ConfigError
from ...measurement import PROFILES as MEASUREMENT_PROFILES
from ..spec import check_samples

__all__ = [
    "PROFILES",
    "TUNE_KEYS",
    "TuneSettings",
    "objective_value",
    "parse_tune",
    "sample_costs",
    "trial_cost",
]

PROFILES = MEASUREMENT_PROFILES
"""The loop profiles a study can be run under (``[loop] profile`` of the run config)."""

TUNE_KEYS = (
    "samples",
    "effort_weight",
    "divergence_penalty",
    "seed",
    "objective",
    "profile",
    "max_command_ratio",
    "max_saturated_time",
    "max_command_variation",
    "trials_per_dimension",
    "patience",
    "seeds",
    "holdout_samples",
)


@dataclass(frozen=True)
class TuneSettings:
    """``[tune]``: training samples, objective, cost weights, constraints, budget, seeds.

    Parameters
    ----------
    samples : int
        Training samples per trial (drawn from ``[uncertainty]`` on the training stream).
    effort_weight : float
        [1/(N^2 s) * (m s)] Weight of the control energy in a sample's cost.
    divergence_penalty : float
        Cost of a sample whose run did not finish.
    seed : int
        The sampler's seed (the draws use ``[campaign] seed``).
    objective : str
        ``"mean"`` or ``"qNN"`` (NN in 1..99): the NN-th percentile of the samples' costs.
    profile : str
        The loop profile the trials run under, written into each trial's config as
        ``[loop] profile`` (when the config has a ``[loop]`` section). Default
        "realistic": a gain that wins only on a lag-free, noise-free 1 kHz loop is not
        a gain to fly.
    max_command_ratio : float
        Peak |tau_cmd_i| / tau_max_i allowed (metric ``command_peak_ratio``). Default
        20, twice the most any of the six controllers' paper gains ask on Table 1's
        scenario (measured: proposed 5.0, SMC 8.1, PID 9.9, backstepping 10.1, all in the
        initial transient from the offset start; the command beyond the limit is clipped,
        eq. 2): it keeps a controller that saturates in its transient and refuses one
        that asks hundreds or thousands of times its limit (the unconstrained tuned
        proposed controller asked 1870x in surge; unconstrained trials measured 193x,
        1563x, 50694x) and works only through the clipping.
    max_saturated_time : float
        Fraction of the run any one channel may be saturated (``saturated_*``).
        Default 0.2, below the failure rule's 0.5: a tuned controller should track
        mostly inside its limits, saturating in the initial transient only.
    max_command_variation : float
        [1/s] Total variation of each channel's command per second over the scored
        window t >= t0 (the IAE's, eq. 48), relative to its tau_max
        (``command_variation_t0_*`` / tau_max; :mod:`.constraints` says why the initial
        transient is left out). Default 5, half of what the realistic profile's thruster
        can follow (its rate limit tau_max / 0.1 s = 10 tau_max per second). Measured
        over the whole run (an upper bound of the windowed value) with the paper gains on
        the paper path (12 samples, +-20 % model error, medians of the worst channel):
        ideal loop 0.14-0.37 (B-ORL 1.4); realistic loop, whose 5 Hz noisy pose the
        command follows, proposed 3.1, PID, backstepping and SMC 4.7-4.8, L-ORL 14.8 and
        B-ORL 25 (both failing every sample); the chattering unconstrained tuned gains 57.
        A bound of 2 made every paper-gain controller infeasible under the default
        realistic profile.
    trials_per_dimension : int or None
        Budget as trials per searched option (trials = N x dimensions), so that a
        19-dimensional space gets as much search per dimension as a 2-dimensional one.
    patience : int or None
        Stop after this many finished trials without a better feasible one.
    seeds : int
        Studies per controller, sampler seeds ``seed .. seed + seeds - 1``.
    holdout_samples : int
        Fresh samples (the evaluation stream) the best options are evaluated on.
    """

    samples: int = 8
    effort_weight: float = 1e-6
    divergence_penalty: float = 1000.0
    seed: int = 0
    objective: str = "mean"
    profile: str = "realistic"
    max_command_ratio: float = 20.0
    max_saturated_time: float = 0.2
    max_command_variation: float = 5.0
    trials_per_dimension: int | None = None
    patience: int | None = None
    seeds: int = 1
    holdout_samples: int = 20

    @property
    def quantile(self) -> float | None:
        """The objective's quantile in (0, 1), or None for the mean."""
        return None if self.objective == "mean" else int(self.objective[1:]) / 100


_NUMBERS = (
    # name, integer, positive (not only non-negative), may be None
    ("samples", True, True, False),
    ("effort_weight", False, False, False),
    ("divergence_penalty", False, True, False),
    ("seed", True, False, False),
    ("max_command_ratio", False, True, False),
    ("max_saturated_time", False, False, False),
    ("max_command_variation", False, True, False),
    ("trials_per_dimension", True, True, True),
    ("patience", True, True, True),
    ("seeds", True, True, False),
    ("holdout_samples", True, False, False),
)


def parse_tune(data: dict, *, samples: int | None = None, **overrides) -> TuneSettings:
    """Validate ``[tune]``: ``samples`` is overridden by the CLI's --samples, and any other
    key by a keyword argument that is not None (the CLI's options, named after the key)."""
    table = dict(data.get("tune", {}) or {})
    for key in table:
        if key not in TUNE_KEYS:
            raise ConfigError(f"tune.{key}: unknown key; allowed: {', '.join(TUNE_KEYS)}")
    given = {k: v for k, v in overrides.items() if v is not None}
    for key in given:
        if key not in TUNE_KEYS:
            raise TypeError(f"parse_tune: unknown override {key!r}")
    table.update(given)
    if samples is not None:
        table["samples"] = samples
        given["samples"] = samples
    out = TuneSettings(**table)
    for name, integer, positive, nullable in _NUMBERS:
        v = getattr(out, name)
        if v is None and nullable:
            continue
        where = f"--{name.replace('_', '-')}" if name in given else f"tune.{name}"
        if (
            isinstance(v, bool)
            or not isinstance(v, int if integer else (int, float))
            or not math.isfinite(v)
            or v < 0
            or (v == 0 and positive)
        ):
            if name == "divergence_penalty" and _number(v) and v == 0:
                raise ConfigError(
                    f"{where}: must be positive: a diverged run that costs 0 would beat "
                    f"every run that finished, got {v!r}"
                )
            what = (
                ("positive " if positive else "non-negative ")
                + ("integer" if integer else "number")
                + (" (or absent)" if nullable else "")
            )
            raise ConfigError(f"{where}: expected a {what}, got {v!r}")
    if out.max_saturated_time > 1:
        raise ConfigError(
            f"tune.max_saturated_time: a fraction of the run in [0, 1], got "
            f"{out.max_saturated_time!r}"
        )
    _check_objective(out.objective)
    if out.profile not in PROFILES:
        raise ConfigError(
            f"tune.profile: expected one of {', '.join(map(repr, PROFILES))}, got {out.profile!r}"
        )
    check_samples("--samples" if samples is not None else "tune.samples", out.samples)
    if out.holdout_samples:
        check_samples("tune.holdout_samples", out.holdout_samples)
    return out


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _check_objective(objective) -> None:
    ok = isinstance(objective, str) and (
        objective == "mean"
        or (
            len(objective) in (2, 3)
            and objective[0] == "q"
            and objective[1:].isdigit()
            and 1 <= int(objective[1:]) <= 99
        )
    )
    if not ok:
        raise ConfigError(
            f'tune.objective: expected "mean" or "qNN" (a percentile, e.g. "q90"), '
            f"got {objective!r}"
        )


def sample_costs(rows: list[dict], settings: TuneSettings) -> list[float]:
    """The cost c_i of each training sample's row (see the module docstring)."""
    costs = []
    for r in rows:
        if r["status"] != "ok" or not math.isfinite(r["iae_sum"]):
            costs.append(settings.divergence_penalty)
        else:
            costs.append(r["iae_sum"] + settings.effort_weight * r["energy"])
    return costs


def objective_value(values: list[float], settings: TuneSettings) -> float:
    """The objective of per-sample values: their mean, or the stated quantile (linear
    interpolation between samples, numpy's default)."""
    q = settings.quantile
    if q is None:
        return float(sum(values) / len(values))
    return float(np.quantile(np.asarray(values, dtype=float), q))


def trial_cost(rows: list[dict], settings: TuneSettings) -> float:
    """The cost of one trial from its runs' metric rows: the objective of their costs."""
    return objective_value(sample_costs(rows, settings), settings)
