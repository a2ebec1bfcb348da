"""The metrics of a :class:`~auvtrack.sim.Result` as numpy functions of its series.

All integrals use the trapezoidal rule on the result's time grid. Channels are x [m],
y [m], psi [rad]. Each function here is what a declaration of :mod:`.declared` computes
from a Result; the compiled loop sums the same quantities in
:mod:`auvtrack.sim.accumulate`.
"""

from __future__ import annotations

import numpy as np

from .._validation import ConfigError

_TOL_SAT = 1e-9  # |tau_cmd - tau_sat| above it: the command is beyond its limit
_STILL = 1e-18  # |v_d|^2 [m^2/s^2] at or below it: the reference does not move (track_errors)


def _window(res, t0: float):
    t0 = float(t0)
    if not np.isfinite(t0) or t0 < 0:
        raise ConfigError(f"t0: must be finite and non-negative, got {t0}")
    mask = res.t >= t0 - 1e-12
    if mask.sum() < 2:
        raise ConfigError(
            f"t0: {t0} s leaves fewer than two samples (run ends at {res.t[-1]:.3f} s)"
        )
    # on a sorted grid the window is the tail: a slice selects the same samples as the
    # mask without copying every series it indexes
    k0 = int(np.argmax(mask))
    rows = slice(k0, None) if mask[k0:].all() else mask
    return res.t[rows], rows


def _at(a: np.ndarray, rows) -> np.ndarray:
    """``a[rows]`` of the window's ``rows``, C-ordered like the copy a boolean mask makes
    (a view when it already is): the sums below then add in the same order whatever the
    layout of the Result's arrays."""
    return np.ascontiguousarray(a[rows])


def _column_sums(y: np.ndarray) -> np.ndarray:
    """``y.sum(axis=0)`` of a (n, k) array, the same bits, faster.

    numpy adds the rows of a C-ordered (n, k) array one after another (sample order, not
    pairwise: the summed axis is not the contiguous one), in an inner loop of k elements
    per row. A running sum along each contiguous column adds in that same order, about
    four times faster for k = 3. Any other array is summed by numpy as before.
    """
    if y.ndim != 2 or not y.flags.c_contiguous or y.shape[0] == 0:
        return y.sum(axis=0)
    return np.cumsum(np.ascontiguousarray(y.T), axis=1)[:, -1]


def _column_max(y: np.ndarray) -> np.ndarray:
    """``np.max(y, axis=0)`` of a (n, k) array over contiguous columns (a maximum does
    not depend on the order; NaN propagates as in numpy's)."""
    if y.ndim != 2 or y.shape[0] == 0:
        return np.max(y, axis=0)
    return np.max(np.ascontiguousarray(y.T), axis=1)


def _integral(t, y):
    """np.trapezoid(y, t, axis=0), the same bits: for a C-ordered (n, k) ``y`` the same
    products, d (y[i+1] + y[i]) / 2, each column summed in sample order as numpy sums the
    rows (see :func:`_column_sums`), computed on contiguous columns in place: two
    temporary arrays instead of five."""
    y = np.asarray(y)
    if y.ndim != 2 or not y.flags.c_contiguous or y.shape[0] < 2:
        return np.trapezoid(y, t, axis=0)
    cols = np.ascontiguousarray(y.T)
    v = cols[:, 1:] + cols[:, :-1]
    v *= np.diff(t)
    v /= 2.0
    return np.cumsum(v, axis=1, out=v)[:, -1].copy()


def iae(res, t0: float = 10.0) -> np.ndarray:
    """Eq. (48): integral of |eta_e| from t0 to the end, per channel; (3,) [m s, m s, rad s]."""
    t, m = _window(res, t0)
    return _integral(t, np.abs(_at(res.eta_e, m)))


def ise(res, t0: float = 10.0) -> np.ndarray:
    """Integral of eta_e^2 per channel; (3,) [m^2 s, m^2 s, rad^2 s]."""
    t, m = _window(res, t0)
    return _integral(t, _at(res.eta_e, m) ** 2)


def itae(res, t0: float = 10.0) -> np.ndarray:
    """Integral of t |eta_e| per channel; (3,) [m s^2, m s^2, rad s^2]."""
    t, m = _window(res, t0)
    return _integral(t, t[:, None] * np.abs(_at(res.eta_e, m)))


def rms(res, t0: float = 10.0, ise_t0: np.ndarray | None = None) -> np.ndarray:
    """Root mean square of eta_e per channel over [t0, end]; (3,) [m, m, rad].

    ``ise_t0``: :func:`ise` of ``res`` from ``t0`` when the caller has it (the summary
    computes it once for both)."""
    t, m = _window(res, t0)
    sq = _integral(t, _at(res.eta_e, m) ** 2) if ise_t0 is None else ise_t0
    return np.sqrt(sq / (t[-1] - t[0]))


def peak(res, t0: float = 10.0) -> np.ndarray:
    """max |eta_e| per channel over [t0, end]; (3,) [m, m, rad]."""
    _, m = _window(res, t0)
    return _column_max(np.abs(_at(res.eta_e, m)))


def track_errors(res) -> np.ndarray:
    """Along-track and cross-track errors at every sample; (n, 2) [m, m].

    The position error eta - eta_d in the path-tangential frame at the reference point
    (Fossen 2021 ch. 12, [s, e] = R(pi_p)^T (p - p_d)), with pi_p the direction of the
    reference's velocity atan2(y_d', x_d') (the reference heading psi_d where it does not
    move): along-track s > 0 ahead of the reference, cross-track e > 0 to the left of its
    direction of travel. For a path follower (``kind = "los"``) that keeps up with the
    reference, e is its distance from the path; one that lags shows the lag in s.
    """
    v = res.eta_d_dot[:, :2]
    moving = v[:, 0] ** 2 + v[:, 1] ** 2 > _STILL
    pi_p = np.where(moving, np.arctan2(v[:, 1], v[:, 0]), res.eta_d[:, 2])
    c, s = np.cos(pi_p), np.sin(pi_p)
    e = res.eta_e
    return np.column_stack([c * e[:, 0] + s * e[:, 1], -s * e[:, 0] + c * e[:, 1]])


def _track(res, errors):
    return track_errors(res) if errors is None else errors


def track_iae(res, t0: float = 10.0, errors: np.ndarray | None = None) -> np.ndarray:
    """Integral of |along-track| and |cross-track| error from t0; (2,) [m s, m s].

    ``errors``: :func:`track_errors` of ``res`` when the caller has them already
    (:func:`~.summary.summary` computes them once for its six track metrics)."""
    t, m = _window(res, t0)
    return _integral(t, np.abs(_at(_track(res, errors), m)))


def track_rms(res, t0: float = 10.0, errors: np.ndarray | None = None) -> np.ndarray:
    """Root mean square of the along-track and cross-track errors over [t0, end]; (2,) [m].
    ``errors`` as for :func:`track_iae`."""
    t, m = _window(res, t0)
    return np.sqrt(_integral(t, _at(_track(res, errors), m) ** 2) / (t[-1] - t[0]))


def track_peak(res, t0: float = 10.0, errors: np.ndarray | None = None) -> np.ndarray:
    """max |along-track| and |cross-track| error over [t0, end]; (2,) [m]. ``errors`` as
    for :func:`track_iae`."""
    _, m = _window(res, t0)
    return _column_max(np.abs(_at(_track(res, errors), m)))


def comprehensive_error(res) -> np.ndarray:
    """Fig. 5: z = ||[eta_ex, eta_ey, eta_ez]|| at every sample; (n,).

    The Euclidean norm of the tracking error of eq. (3), metres and radians
    added as numbers, as the paper's Figs. 5 and 11 do; ``z_final`` of
    :func:`summary` is its last sample.
    """
    return np.linalg.norm(res.eta_e, axis=1)


def control_energy(res, t0: float = 0.0) -> float:
    """Control energy: integral of tau^T tau of the applied input over [t0, end].

    tau is ``res.tau``, the input that reaches the vehicle (not the command): the
    saturated command of eq. (2), the actuator states on a plant with actuator
    dynamics, B f of the thruster forces on one with thrusters. tau^T tau = tau_X^2 +
    tau_Y^2 + tau_N^2 [N^2 s], the yaw moment's (N m)^2 added as a number. The paper
    prints no energy measure; this is the usual quadratic one, and the ``energy`` of
    :func:`summary` (from t = 0) and of the compiled loop's running sum
    (:mod:`auvtrack.sim.accumulate`), which reads the same applied input.
    """
    t, m = _window(res, t0)
    return float(_integral(t, np.sum(_at(res.tau, m) ** 2, axis=1)))


def saturation_fraction(res, t0: float = 0.0, *, tol: float = _TOL_SAT) -> np.ndarray:
    """Fraction of samples in [t0, end] where each channel's command exceeds its limit; (3,)."""
    _, m = _window(res, t0)
    # eq. (2)'s output: the applied input, unless actuator dynamics lag behind it
    tau_sat = res.environment.get("tau_sat", res.tau) if res.environment else res.tau
    beyond = np.abs(_at(res.tau_cmd, m) - _at(tau_sat, m)) > tol
    # the mean of 0/1 samples: an exact count over the number of samples, as np.mean's
    return np.count_nonzero(beyond, axis=0) / beyond.shape[0]


def _settled_from(res, band) -> np.ndarray:
    """Per channel the first sample index after which |eta_e| <= band to the end; (3,) int,
    -1 where the last sample is outside the band (never settled)."""
    inside = np.abs(res.eta_e) <= np.asarray(band, dtype=np.float64)
    out = np.full(3, -1)
    for i in range(3):
        if inside[-1, i]:
            outside = np.flatnonzero(~inside[:, i])
            out[i] = outside[-1] + 1 if outside.size else 0
    return out


def settling_time(res, band) -> np.ndarray:
    """Per channel the first time after which |eta_e| stays within ``band`` to the end;
    (3,) [s], NaN for a channel that ends outside its band (never settled).

    ``band`` (3,) [m, m, rad]: the settling band of x, y, psi. The time is a sample's: the
    first sample of the last run of samples within the band (t = 0 when every sample is).
    """
    k = _settled_from(res, band)
    return np.array([res.t[j] if j >= 0 else np.nan for j in k])


def overshoot(res) -> np.ndarray:
    """Per channel the largest error of opposite sign to the initial one, over the whole
    run, relative to the initial error: max(0, max_t(-sign(e(0)) e(t))) / |e(0)|; (3,) [1].

    A step response from e(0) that never crosses zero has overshoot 0; a second-order one
    with damping zeta has exp(-pi zeta / sqrt(1 - zeta^2)). NaN where e(0) = 0 (no step).
    """
    e = res.eta_e
    e0 = e[0]
    out = np.full(3, np.nan)
    for i in range(3):
        if e0[i] != 0.0:
            opposite = -np.sign(e0[i]) * e[:, i]
            out[i] = max(0.0, float(np.max(opposite))) / abs(e0[i])
    return out


def settled_rms(res, band) -> np.ndarray:
    """Per channel the RMS of eta_e from the :func:`settling_time` to the end; (3,) [m, m,
    rad], NaN where never settled or settled at the last sample (no interval to average)."""
    k = _settled_from(res, band)
    out = np.full(3, np.nan)
    for i, j in enumerate(k):
        if 0 <= j < len(res.t) - 1:
            t = res.t[j:]
            out[i] = np.sqrt(_integral(t, res.eta_e[j:, i] ** 2) / (t[-1] - t[0]))
    return out


def settled_peak(res, band) -> np.ndarray:
    """Per channel max |eta_e| from the :func:`settling_time` to the end (at most the band);
    (3,) [m, m, rad], NaN where never settled."""
    k = _settled_from(res, band)
    return np.array(
        [np.max(np.abs(res.eta_e[j:, i])) if j >= 0 else np.nan for i, j in enumerate(k)]
    )


def tau_max_of(res) -> np.ndarray:
    """The input limits tau_max (3,) [N, N, N m] a run was saturated by (its settings);
    NaN when the settings do not say."""
    tm = (res.settings or {}).get("tau_max") or ()
    return np.asarray(tm, dtype=np.float64) if len(tm) == 3 else np.full(3, np.nan)


def control_period_of(res) -> float:
    """The controller's sample period [s] from a run's settings (its ``sample_time``), or
    0 when they do not say (each recorded interval is then one sample)."""
    ctrl = (res.settings or {}).get("controller") or {}
    v = ctrl.get("sample_time")
    return float(v) if v is not None else 0.0


def command_peak_ratio(res, tau_max=None) -> float:
    """max over channels and samples of |tau_cmd_i| / tau_max_i [1]: 1 = the command reaches
    its limit, 100 = it asks for a hundred times what the thrusters give. Non-finite commands
    (the last row of a stopped run) are skipped; NaN when ``tau_max`` is unknown."""
    tm = tau_max_of(res) if tau_max is None else np.asarray(tau_max, dtype=np.float64)
    if np.any(np.isnan(tm)):
        return float("nan")
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.abs(res.tau_cmd) / tm
    r = np.where(np.isfinite(r), r, 0.0)
    return float(np.max(r))


def _command_steps(res):
    d = np.abs(np.diff(res.tau_cmd, axis=0))
    return np.where(np.isfinite(d), d, 0.0)  # a step to or from a NaN row is not a change


def command_variation(res, t0: float | None = None) -> np.ndarray:
    """Total variation of the command per second, per channel: sum_k |tau_cmd(k+1) -
    tau_cmd(k)| / duration; (3,) [N/s, N/s, N m/s]. Chattering: a command that switches
    between +-A at f Hz scores 4 A f. Steps to or from a non-finite row are skipped.

    ``t0`` [s]: over the samples with t >= t0 only (the window of the IAE, eq. 48), per
    second of that window, so that the initial transient does not count; default the
    whole run. On the record's samples: with ``record_every > 1`` the changes between
    records are summed (a lower bound of the loop's, which sees every step)."""
    if t0 is None:
        span = res.t[-1] - res.t[0]
        return _column_sums(_command_steps(res)) / span
    t, mask = _window(res, t0)
    d = np.abs(np.diff(_at(res.tau_cmd, mask), axis=0))
    return _column_sums(np.where(np.isfinite(d), d, 0.0)) / (t[-1] - t[0])


def command_rate_peak(res, control_period=None) -> np.ndarray:
    """Per channel the largest |d tau_cmd / dt| between controller samples; (3,) [N/s,
    N/s, N m/s]. The command is held between samples, so a change over a record interval
    dt is divided by max(dt, control period): the rate from one controller sample to the
    next. ``control_period`` [s], default the run's controller ``sample_time``."""
    tc = control_period_of(res) if control_period is None else float(control_period)
    dt = np.maximum(np.diff(res.t), tc)
    return _column_max(_command_steps(res) / dt[:, None])
