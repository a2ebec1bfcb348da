"""The flat metrics record of a run, from the declarations of :mod:`.declared`."""

from __future__ import annotations

import math

import numpy as np

from . import series
from .declared import DECLARED, Context
from .options import SETTLING_BAND_RAD
from .rules import MAX_FINAL_ERROR, MAX_PEAK_ERROR, MAX_SATURATED, FailureRule


def flags(row: dict, rule: FailureRule) -> dict:
    """The failure flags of :data:`~.declared.FLAGS` of a metrics row (1.0 or 0.0):
    ``flag_diverged`` when its status is not "ok", ``flag_never_settled`` when a
    ``settling_time_*`` is NaN, ``flag_saturated`` when ``rule``'s saturated rule breaks
    (:meth:`FailureRule.saturated_beyond`, the rule :func:`~.rules.verdict` names first)."""
    settle = [row.get(f"settling_time_{c}") for c in ("x", "y", "psi")]
    return {
        "flag_diverged": float(row.get("status") != "ok"),
        "flag_never_settled": float(any(v is None or math.isnan(float(v)) for v in settle)),
        "flag_saturated": float(rule.saturated_beyond(row)),
    }


def finish_row(row: dict, rule: FailureRule | None = None) -> dict:
    """``row`` with its failure flags and, last, its ``verdict`` under ``rule`` (default
    thresholds): what :func:`summary`, a batch row and a sweep row end with."""
    rule = FailureRule() if rule is None else rule
    row.update(flags(row, rule))
    row["verdict"] = rule.verdict(row)
    return row


_DERIVED = ("eta_e", "eta_e_dot", "omega")
"""The series a Result derives on each access and several metrics read."""


class _Memo:
    """A Result whose derived series (:data:`_DERIVED`) are computed on first access and
    then shared, read-only, by every metric of one :func:`summary` (``eta_e`` alone was
    read 18 times: 0.28 s of a 90,001-sample run's summary)."""

    def __init__(self, res):
        self._res = res
        self._memo: dict = {}

    def __getattr__(self, name: str):
        if name not in _DERIVED:
            return getattr(self._res, name)
        if name not in self._memo:
            a = getattr(self._res, name)
            a.setflags(write=False)  # shared: a metric that wrote into it would change others
            self._memo[name] = a
        return self._memo[name]


def summary(
    res,
    t0: float = 10.0,
    *,
    max_peak_error: float = MAX_PEAK_ERROR,
    max_final_error: float = MAX_FINAL_ERROR,
    max_saturated: float = MAX_SATURATED,
    settling_band=None,
    rule: FailureRule | None = None,
) -> dict:
    """Every declared metric of a Result as a flat dict of floats (keys like ``iae_x``).

    Every key is always there (same columns for every run); metrics from ``t0``
    are NaN when the run ends before ``t0`` or leaves fewer than two samples after it
    (a run that diverged just after ``t0``), and all metrics are NaN for a run
    with fewer than two samples. :data:`~.declared.UNITS` and
    :data:`~.declared.DESCRIPTIONS` explain every key. The failure flags and, last,
    ``verdict`` (:func:`~.rules.verdict`) follow, under the thresholds given (keyword
    arguments, or a whole ``rule``; defaults those of :class:`FailureRule`, the
    ``[metrics]`` defaults). ``settling_band`` (3,) [m, m, rad], default
    :data:`~.options.SETTLING_BAND_RAD`.
    """
    if rule is None:
        rule = FailureRule(max_peak_error, max_final_error, max_saturated)
    band = SETTLING_BAND_RAD if settling_band is None else np.asarray(settling_band, float)
    out = {"status": res.status, "t_stop": float(res.t_stop), "t0": float(t0)}
    for m in DECLARED:
        for k in m.keys:
            out[k] = float("nan")
    if len(res.t) >= 2:
        res = _Memo(res)
        ctx = Context(float(t0), band, series.tau_max_of(res), series.control_period_of(res))
        windowed = res.t[-1] > t0 and np.count_nonzero(res.t >= t0 - 1e-12) >= 2
        for m in DECLARED:
            if m.window == "t0" and not windowed:
                continue
            v = m.compute(res, ctx)
            for k, x in zip(m.keys, np.atleast_1d(v).tolist(), strict=True):
                out[k] = float(x)
    return finish_row(out, rule)
