"""Tracking metrics of a :class:`~auvtrack.sim.Result`.

All integrals use the trapezoidal rule on the result's time grid, from ``t0``
to the end of the run. Channels are x [m], y [m], psi [rad].

:func:`summary` is the flat record the CLI, the sweeps and the paper study
write (``metrics.json``, ``metrics.csv``, ``cases.csv``); :data:`UNITS` and
:data:`DESCRIPTIONS` give the unit and meaning of each of its keys, for the
writers' headers and sidecars.
"""

from __future__ import annotations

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
    return units, text


UNITS, DESCRIPTIONS = _describe()
"""Unit (``"m s"``, ``"rad^2 s"``, ``"1"`` for a fraction, ``"-"`` for a mixed quantity) and
one-line description of every key of :func:`summary`, in its order."""


def summary(res, t0: float = 10.0) -> dict:
    """Every metric of this module as a flat dict of floats (keys like ``iae_x``).

    Every key is always there (same columns for every run); metrics from ``t0``
    are NaN when the run ends before ``t0`` or leaves fewer than two samples after it
    (a run that diverged just after ``t0``), and all metrics are NaN for a run
    with fewer than two samples. :data:`UNITS` and :data:`DESCRIPTIONS` explain
    every key (``energy`` is :func:`control_energy` from 0, ``z_final`` the last
    sample of :func:`comprehensive_error`).
    """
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
    return out
