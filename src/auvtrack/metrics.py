"""Tracking metrics of a :class:`~auvtrack.sim.Result`.

All integrals use the trapezoidal rule on the result's time grid, from ``t0``
to the end of the run. Channels are x [m], y [m], psi [rad].

:func:`summary` is the flat record the CLI, the sweeps and the paper study
write (``metrics.json``, ``metrics.csv``, ``cases.csv``); :data:`UNITS` and
:data:`DESCRIPTIONS` give the unit and meaning of each of its keys, for the
writers' headers and sidecars.

:func:`verdict` says whether a run did the job: ``status`` only says it finished
("ok") or diverged, so a run that finished with the sway channel saturated all
the time and metres of error is "ok"; its verdict names the rule it broke. The
rules (:class:`FailureRule`) are the ones a campaign counts failures by, defined
here once so that every run's metrics carry them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._validation import ConfigError


def _window(res, t0: float):
    t0 = float(t0)
    if not np.isfinite(t0) or t0 < 0:
        raise ConfigError(f"t0: must be finite and non-negative, got {t0}")
    mask = res.t >= t0 - 1e-12
    if mask.sum() < 2:
        raise ConfigError(
            f"t0: {t0} s leaves fewer than two samples (run ends at {res.t[-1]:.3f} s)"
        )
    return res.t[mask], mask


def _integral(t, y):
    return np.trapezoid(y, t, axis=0)


def iae(res, t0: float = 10.0) -> np.ndarray:
    """Eq. (48): integral of |eta_e| from t0 to the end, per channel; (3,) [m s, m s, rad s]."""
    t, m = _window(res, t0)
    return _integral(t, np.abs(res.eta_e[m]))


def ise(res, t0: float = 10.0) -> np.ndarray:
    """Integral of eta_e^2 per channel; (3,) [m^2 s, m^2 s, rad^2 s]."""
    t, m = _window(res, t0)
    return _integral(t, res.eta_e[m] ** 2)


def itae(res, t0: float = 10.0) -> np.ndarray:
    """Integral of t |eta_e| per channel; (3,) [m s^2, m s^2, rad s^2]."""
    t, m = _window(res, t0)
    return _integral(t, t[:, None] * np.abs(res.eta_e[m]))


def rms(res, t0: float = 10.0) -> np.ndarray:
    """Root mean square of eta_e per channel over [t0, end]; (3,) [m, m, rad]."""
    t, m = _window(res, t0)
    return np.sqrt(_integral(t, res.eta_e[m] ** 2) / (t[-1] - t[0]))


def peak(res, t0: float = 10.0) -> np.ndarray:
    """max |eta_e| per channel over [t0, end]; (3,) [m, m, rad]."""
    _, m = _window(res, t0)
    return np.max(np.abs(res.eta_e[m]), axis=0)


def comprehensive_error(res) -> np.ndarray:
    """Fig. 5: z = ||[eta_ex, eta_ey, eta_ez]|| at every sample; (n,).

    The Euclidean norm of the tracking error of eq. (3), metres and radians
    added as numbers, as the paper's Figs. 5 and 11 do; ``z_final`` of
    :func:`summary` is its last sample.
    """
    return np.linalg.norm(res.eta_e, axis=1)


def control_energy(res, t0: float = 0.0) -> float:
    """Control energy: integral of tau^T tau of the applied input over [t0, end].

    tau is the saturated input of eq. (2) that reaches the vehicle (not the
    command), tau^T tau = tau_X^2 + tau_Y^2 + tau_N^2 [N^2 s], the yaw moment's
    (N m)^2 added as a number. The paper prints no energy measure; this is the
    usual quadratic one, and the ``energy`` of :func:`summary` (from t = 0).
    """
    t, m = _window(res, t0)
    return float(_integral(t, np.sum(res.tau[m] ** 2, axis=1)))


def saturation_fraction(res, t0: float = 0.0, *, tol: float = 1e-9) -> np.ndarray:
    """Fraction of samples in [t0, end] where each channel's command exceeds its limit; (3,)."""
    _, m = _window(res, t0)
    # eq. (2)'s output: the applied input, unless actuator dynamics lag behind it
    tau_sat = res.environment.get("tau_sat", res.tau) if res.environment else res.tau
    return np.mean(np.abs(res.tau_cmd[m] - tau_sat[m]) > tol, axis=0)


MAX_PEAK_ERROR = 2.0
"""[m] Default :attr:`FailureRule.max_peak_error`: half the paper reference's 4 m amplitude."""
MAX_FINAL_ERROR = 1.0
"""Default :attr:`FailureRule.max_final_error` (z(T), m and rad mixed as in Fig. 5)."""
MAX_SATURATED = 0.5
"""Default :attr:`FailureRule.max_saturated`: half the run."""
TRACKED = "tracked"
"""The verdict of a run that finished within every rule."""
_FORCE_NAMES = {"x": "surge", "y": "sway", "psi": "yaw"}


@dataclass(frozen=True)
class FailureRule:
    """When a finished run counts as a failure to track (its :func:`verdict`).

    Parameters
    ----------
    max_peak_error : float
        [m] Largest |x| or |y| tracking error after ``t0`` (metrics ``peak_x``,
        ``peak_y``). Default :data:`MAX_PEAK_ERROR`, 2 m: half the reference's 4 m
        amplitude.
    max_final_error : float
        Final comprehensive error z(T) = ||eta_e(T)|| (Fig. 5, metric ``z_final``;
        m and rad mixed as in the paper). Default :data:`MAX_FINAL_ERROR`, 1.
    max_saturated : float
        Fraction of the run in which any one channel's command exceeds its limit
        (metrics ``saturated_*``). Default :data:`MAX_SATURATED`, 0.5.
    """

    max_peak_error: float = MAX_PEAK_ERROR
    max_final_error: float = MAX_FINAL_ERROR
    max_saturated: float = MAX_SATURATED

    def describe(self) -> str:
        return (
            f"diverged, or peak x/y error after t0 > {self.max_peak_error:g} m, or final "
            f"error z(T) > {self.max_final_error:g}, or a channel saturated for more than "
            f"{100 * self.max_saturated:g} % of the run"
        )

    def broken(self, row: dict) -> list[tuple[str, str]]:
        """Every rule a finished run's metrics ``row`` breaks, as ``(name, why)``.

        The order is the verdict's: saturation first (the cause of the error that
        usually comes with it), then the peak error, then the final error. Names are
        "saturated", "peak error" and "final error"; a metric that is NaN (a run that
        ends before ``t0``) breaks its rule. A row whose ``status`` is not "ok" breaks
        no rule here: its status is its verdict.
        """
        out = []
        sats = {c: _f(row.get(f"saturated_{c}")) for c in ("x", "y", "psi")}
        worst = max(sats, key=lambda c: -math.inf if math.isnan(sats[c]) else sats[c])
        sat = sats[worst]
        if any(math.isnan(v) for v in sats.values()):
            out.append(("saturated", "saturated: not measured (fewer than two samples)"))
        elif sat > self.max_saturated:
            out.append(
                (
                    "saturated",
                    f"saturated: {_FORCE_NAMES[worst]} {100 * sat:.3g} % > "
                    f"{100 * self.max_saturated:g} %",
                )
            )
        px, py = _f(row.get("peak_x")), _f(row.get("peak_y"))
        if math.isnan(px) or math.isnan(py):
            out.append(("peak error", "error: no peak error after t0 (the run ends before it)"))
        else:
            ch, peak_ = ("y", py) if py > px else ("x", px)
            if not math.isfinite(peak_) or peak_ > self.max_peak_error:
                out.append(
                    (
                        "peak error",
                        f"error: peak {ch} error {peak_:.3g} m > {self.max_peak_error:g} m",
                    )
                )
        z = _f(row.get("z_final"))
        if not math.isfinite(z) or z > self.max_final_error:
            out.append(
                ("final error", f"error: final error z(T) {z:.3g} > {self.max_final_error:g}")
            )
        return out

    def verdict(self, row: dict) -> str:
        """See :func:`verdict`."""
        status = row.get("status")
        if status != "ok":
            return str(status or "error")
        broken = self.broken(row)
        return broken[0][1] if broken else TRACKED


def _f(v) -> float:
    return math.nan if v is None else float(v)


def verdict(
    row: dict,
    *,
    max_peak_error: float = MAX_PEAK_ERROR,
    max_final_error: float = MAX_FINAL_ERROR,
    max_saturated: float = MAX_SATURATED,
) -> str:
    """Did the run of the metrics ``row`` (a :func:`summary`, a sweep row) track?

    Returns :data:`TRACKED` ("tracked") for a finished run within every rule of
    :class:`FailureRule` (the thresholds, keyword arguments here); otherwise the
    status of a run that did not finish ("diverged", "error"), or the first rule
    broken, by name with its numbers: ``"saturated: sway 100 % > 50 %"``,
    ``"error: peak y error 8.2 m > 2 m"``, ``"error: final error z(T) 1.3 > 1"``.
    """
    rule = FailureRule(max_peak_error, max_final_error, max_saturated)
    return rule.verdict(row)


_AXES = (("x", "m"), ("y", "m"), ("psi", "rad"))
_FORCES = {"x": "surge force X", "y": "sway force Y", "psi": "yaw moment N"}


def _describe() -> tuple[dict, dict]:
    units = {"status": "", "t_stop": "s", "t0": "s"}
    text = {
        "status": '"ok" or "diverged"',
        "t_stop": "time the run stopped (the duration when ok)",
        "t0": "start of the windowed metrics (iae, ise, itae, rms, peak)",
    }
    windowed = (
        ("iae", "{u} s", "eq. (48) IAE: integral of |eta_e| from t0"),
        ("ise", "{u}^2 s", "integral of eta_e^2 from t0"),
        ("itae", "{u} s^2", "integral of t |eta_e| from t0"),
        ("rms", "{u}", "root mean square of eta_e from t0"),
        ("peak", "{u}", "max |eta_e| from t0"),
        ("iae0", "{u} s", "eq. (48) IAE from t = 0 (transient included)"),
    )
    for name, unit, what in windowed:
        for ch, u in _AXES:
            units[f"{name}_{ch}"] = unit.format(u=u)
            text[f"{name}_{ch}"] = f"{what}, {ch} channel"
    units["energy"] = "N^2 s"
    text["energy"] = (
        "control energy: integral of tau^T tau of the applied (saturated) input "
        "from t = 0; the yaw moment's (N m)^2 added as a number"
    )
    for ch, _ in _AXES:
        units[f"saturated_{ch}"] = "1"
        text[f"saturated_{ch}"] = (
            f"fraction of samples where the {_FORCES[ch]} command "
            f"exceeds its limit (eq. 2), from t = 0"
        )
    units["z_final"] = "-"
    text["z_final"] = (
        "comprehensive error z = ||eta_e|| (Fig. 5) at the last sample, metres and radians combined"
    )
    units["verdict"] = ""
    text["verdict"] = (
        '"tracked", or why not: "diverged" or the first failure rule broken, e.g. '
        '"saturated: sway 100 % > 50 %" (saturated_*, peak_x/peak_y, z_final)'
    )
    return units, text


UNITS, DESCRIPTIONS = _describe()
"""Unit (``"m s"``, ``"rad^2 s"``, ``"1"`` for a fraction, ``"-"`` for a mixed quantity) and
one-line description of every key of :func:`summary`, in its order."""


def summary(
    res,
    t0: float = 10.0,
    *,
    max_peak_error: float = MAX_PEAK_ERROR,
    max_final_error: float = MAX_FINAL_ERROR,
    max_saturated: float = MAX_SATURATED,
) -> dict:
    """Every metric of this module as a flat dict of floats (keys like ``iae_x``).

    Every key is always there (same columns for every run); metrics from ``t0``
    are NaN when the run ends before ``t0`` or leaves fewer than two samples after it
    (a run that diverged just after ``t0``), and all metrics are NaN for a run
    with fewer than two samples. :data:`UNITS` and :data:`DESCRIPTIONS` explain
    every key (``energy`` is :func:`control_energy` from 0, ``z_final`` the last
    sample of :func:`comprehensive_error`). The last key, ``verdict``, is
    :func:`verdict` of the others with the thresholds given (keyword arguments,
    defaults those of :class:`FailureRule`).
    """
    rule = FailureRule(max_peak_error, max_final_error, max_saturated)
    out = {"status": res.status, "t_stop": float(res.t_stop), "t0": float(t0)}
    windowed = (("iae", iae), ("ise", ise), ("itae", itae), ("rms", rms), ("peak", peak))
    for name, _ in windowed + (("iae0", None),):
        for label in ("x", "y", "psi"):
            out[f"{name}_{label}"] = float("nan")
    out["energy"] = float("nan")
    for label in ("x", "y", "psi"):
        out[f"saturated_{label}"] = float("nan")
    out["z_final"] = float("nan")
    if len(res.t) < 2:
        out["verdict"] = rule.verdict(out)
        return out
    if res.t[-1] > t0 and np.count_nonzero(res.t >= t0 - 1e-12) >= 2:
        for name, fn in windowed:
            for label, v in zip(("x", "y", "psi"), fn(res, t0), strict=True):
                out[f"{name}_{label}"] = float(v)
    for label, v in zip(("x", "y", "psi"), iae(res, 0.0), strict=True):
        out[f"iae0_{label}"] = float(v)
    out["energy"] = control_energy(res, 0.0)
    for label, v in zip(("x", "y", "psi"), saturation_fraction(res, 0.0), strict=True):
        out[f"saturated_{label}"] = float(v)
    out["z_final"] = float(comprehensive_error(res)[-1])
    out["verdict"] = rule.verdict(out)
    return out
