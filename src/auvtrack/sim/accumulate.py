"""Tracking metrics summed inside the compiled loop, without keeping the time series.

A case that only needs its metrics (a sweep row) would otherwise record 31 signals at
every step and integrate them afterwards in numpy (:func:`auvtrack.metrics.summary`).
Here the loop adds each step's sample to a small running vector instead: the same
trapezoidal rule on the same samples (every plant step, i.e. ``record_every = 1``), the
same window ``t >= t0`` and the same NaN rules, so :func:`finish` gives the metrics of
``metrics.summary(simulate(scenario), t0)`` to round-off (the sums run in time order,
numpy's ``trapezoid`` sums pairwise).

The running vector ``acc`` (float64, length :data:`N_ACC`) has its inputs ``acc[A_T0] = t0``
and ``acc[A_ACT:A_ACT + 3]`` (where the applied input is read) set by
:func:`new_accumulator`; everything else is the loop's.

The applied input, the one ``energy`` integrates, is what the vehicle gets, as
``Result.tau`` has it: the saturated command ``tau`` of eq. (2), except on a channel with
actuator dynamics, where it is the actuator's state in the plant state vector (the sample
reads it at the index given for that channel), and with thrusters B f, the force of their
states (or the allocated force of one without dynamics): the layout's parameter block is
copied into the running vector and the sample calls the plant kernel's own function
(:func:`auvtrack.thrusters.dynamics.thruster_rates`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._layout import Fields
from .._numerics import wrap_angle
from ..metrics import ACCUMULATED, DECLARED, SETTLING_BAND_RAD
from ..thrusters import MAX_THRUSTERS
from ..thrusters.allocation import PER_THRUSTER, work_size
from ..thrusters.dynamics import thruster_rates

# --- layout of the running vector --------------------------------------------------
PREVIOUS = Fields(("abs_e", 3), ("e2", 3), ("t_abs_e", 3), ("tau2", 1))
"""The previous sample inside the running vector: |e|, e^2, t |e| (3 each), ||tau||^2."""
_COMMON = (
    ("t0", 1),  # start of the windowed metrics [s] (input)
    ("n", 1),  # samples seen
    ("nwin", 1),  # samples seen with t >= t0
    ("tprev", 1),  # time of the previous sample [s]
    ("twin0", 1),  # time of the first sample in the window [s]
    ("tlast", 1),  # time of the last sample [s]
    ("prev", PREVIOUS.size),  # the previous sample (PREVIOUS)
    ("act", 3),  # plant-state index of each channel's applied input, -1: tau (input)
    ("thr", 2),  # thrusters: their number r (0: none) and first plant-state index (input)
    ("thr_params", PER_THRUSTER.size * MAX_THRUSTERS),  # the layout's block (input)
    ("thr_work", work_size(MAX_THRUSTERS)),  # the allocation's work vector
)


def _metric_fields() -> tuple:
    # each declared metric's fields, in the declarations' order, a shared one once
    seen: dict = {}
    for m in DECLARED:
        for name, width in m.acc:
            seen.setdefault(name, width)
    return tuple(seen.items())


ACC = Fields(*_COMMON, *_metric_fields())
"""The running vector ``acc``, field by field: the sample bookkeeping, then the fields of
each declared metric (:attr:`auvtrack.metrics.Metric.acc`): iae, iae0, ise, itae, peak
(running sums and max over the window or the run), energy, sat (samples with
|tau_cmd - tau| > SAT_TOL), elast (e of the last sample), band (the settling band, input),
tin (start of the current run of samples within the band, NaN outside), einit (e of the
first sample), over (running max of -sign(einit) e), s2in and pin (integral of e^2 and max
|e| since tin), taumax (input), cpeak (max |tau_cmd| / tau_max), cprev (the previous
command), cvar (sum of |d tau_cmd|), tfirst (time of the first sample), tc (the control
period, input), crate (max |d tau_cmd| / max(dt, tc)), cvarw (sum of |d tau_cmd| over
the pairs of samples at t >= t0), and per along-track (at) and cross-track (xt) error its
iae, prev (|e| and e^2 of the previous sample), ise and peak."""
A_T0 = ACC.at("t0")
A_N = ACC.at("n")
A_NWIN = ACC.at("nwin")
A_TPREV = ACC.at("tprev")
A_TWIN0 = ACC.at("twin0")
A_TLAST = ACC.at("tlast")
A_PREV = ACC.at("prev")
A_IAE = ACC.at("iae")
A_ISE = ACC.at("ise")
A_ITAE = ACC.at("itae")
A_PEAK = ACC.at("peak")
A_IAE0 = ACC.at("iae0")
A_ENERGY = ACC.at("energy")
A_SAT = ACC.at("sat")
A_ELAST = ACC.at("elast")
A_ACT = ACC.at("act")
A_THR = ACC.at("thr")
A_THR_P = ACC.at("thr_params")
A_THR_W = ACC.at("thr_work")
N_THR_W = work_size(MAX_THRUSTERS)
A_BAND = ACC.at("band")
A_TIN = ACC.at("tin")
A_EINIT = ACC.at("einit")
A_OVER = ACC.at("over")
A_S2IN = ACC.at("s2in")
A_PIN = ACC.at("pin")
A_TAUMAX = ACC.at("taumax")
A_CPEAK = ACC.at("cpeak")
A_CPREV = ACC.at("cprev")
A_CVAR = ACC.at("cvar")
A_CVARW = ACC.at("cvarw")
A_TFIRST = ACC.at("tfirst")
A_TC = ACC.at("tc")
A_CRATE = ACC.at("crate")
# along-track (at) and cross-track (xt) errors: trapezoids of |e| and e^2, max |e|, and the
# previous sample's |e|, e^2
A_AT_IAE = ACC.at("at_iae")
A_AT_PREV = ACC.at("at_prev")
A_AT_ISE = ACC.at("at_ise")
A_AT_PEAK = ACC.at("at_peak")
A_XT_IAE = ACC.at("xt_iae")
A_XT_PREV = ACC.at("xt_prev")
A_XT_ISE = ACC.at("xt_ise")
A_XT_PEAK = ACC.at("xt_peak")
N_ACC = ACC.size
# offsets inside the previous sample
P_ABS = PREVIOUS.at("abs_e")
P_E2 = PREVIOUS.at("e2")
P_TABS = PREVIOUS.at("t_abs_e")
P_TAU2 = PREVIOUS.at("tau2")

SAT_TOL = 1e-9  # as metrics.saturation_fraction
WINDOW_SLACK = 1e-12  # as metrics.series._window: a sample at t0 - 1e-12 is inside

METRICS = ACCUMULATED
"""The metrics :func:`finish` returns, in this order (the columns of a sweep row): the keys
of :data:`auvtrack.metrics.DECLARED`."""
N_METRICS = len(METRICS)
# where each metric's x channel (or its only key) is in the output of finish_into
M_IAE = METRICS.index("iae_x")
M_IAE0 = METRICS.index("iae0_x")
M_ISE = METRICS.index("ise_x")
M_ITAE = METRICS.index("itae_x")
M_RMS = METRICS.index("rms_x")
M_PEAK = METRICS.index("peak_x")
M_ENERGY = METRICS.index("energy")
M_SAT = METRICS.index("saturated_x")
M_Z = METRICS.index("z_final")
M_SETTLE = METRICS.index("settling_time_x")
M_OVER = METRICS.index("overshoot_x")
M_RMS_IN = METRICS.index("rms_settled_x")
M_PEAK_IN = METRICS.index("peak_settled_x")
M_CPEAK = METRICS.index("command_peak_ratio")
M_CVAR = METRICS.index("command_variation_x")
M_CVARW = METRICS.index("command_variation_t0_x")
M_CRATE = METRICS.index("command_rate_peak_x")
M_AT_IAE = METRICS.index("along_track_iae")
M_AT_RMS = METRICS.index("along_track_rms")
M_AT_PEAK = METRICS.index("along_track_peak")
M_XT_IAE = METRICS.index("cross_track_iae")
M_XT_RMS = METRICS.index("cross_track_rms")
M_XT_PEAK = METRICS.index("cross_track_peak")
STILL = 1e-18  # as metrics.series._STILL: |v_d|^2 at or below it, the reference's heading


def new_accumulator(
    t0: float,
    applied_index=(-1, -1, -1),
    *,
    tau_max=(math.nan, math.nan, math.nan),
    band=SETTLING_BAND_RAD,
    control_period: float = 0.0,
    thrusters=None,
) -> np.ndarray:
    """An empty running vector for metrics windowed from ``t0`` [s].

    ``applied_index`` (3,): per channel the index of the applied input in the plant state
    (an actuator state), or -1 where the saturated command acts directly. ``tau_max`` (3,)
    the input limits (``command_peak_ratio``; NaN when unknown), ``band`` (3,) the settling
    band [m, m, rad], ``control_period`` [s] the controller's sample period (the
    ``command_rate_peak`` divides a command step by it; 0: by the step's dt).
    ``thrusters``: ``(block, r, index)`` for a plant with a thruster layout, its parameter
    block as the plant kernel reads it (:meth:`auvtrack.thrusters.ThrusterLayout.params`),
    the number of thrusters and the index of the first thruster state: the applied input
    is then B f of the thrusters (``applied_index`` is not read).
    """
    acc = np.zeros(N_ACC)
    acc[A_T0] = t0
    acc[A_PEAK : A_PEAK + 3] = -np.inf
    acc[A_ACT : A_ACT + 3] = applied_index
    acc[A_BAND : A_BAND + 3] = band
    acc[A_TIN : A_TIN + 3] = math.nan
    acc[A_TAUMAX : A_TAUMAX + 3] = tau_max
    acc[A_CPREV : A_CPREV + 3] = math.nan
    acc[A_TC] = control_period
    acc[A_AT_PEAK] = -np.inf
    acc[A_XT_PEAK] = -np.inf
    if thrusters is not None:
        block, r, index = thrusters
        block = np.asarray(block, dtype=np.float64)
        if not 0 < int(r) <= MAX_THRUSTERS or block.shape != (PER_THRUSTER.size * int(r),):
            raise ValueError(
                f"thrusters: expected 1 to {MAX_THRUSTERS} thrusters and a block of "
                f"{PER_THRUSTER.size} entries each, got r = {r}, block {block.shape}"
            )
        acc[A_THR] = int(r)
        acc[A_THR + 1] = int(index)
        acc[A_THR_P : A_THR_P + block.size] = block
    return acc


@njit(cache=True, inline="always")
def _max_nan(a, b):
    """max(a, b) that keeps a NaN once seen, as numpy's max does."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return a if a >= b else b


@njit(cache=True, inline="always")
def _applied(acc, i, xp, tau):
    """The applied input of channel i: the actuator state, or the saturated command."""
    j = int(acc[A_ACT + i])
    return tau[i] if j < 0 else xp[j]


@njit(cache=True, inline="always")
def _thrust(acc, xp, tau):
    """The force B f the thrusters apply for the held command ``tau`` and their states in
    ``xp``, as the plant kernel computes it (at a stop, NaN tau: NaN unless every thruster
    has dynamics)."""
    work = acc[A_THR_W : A_THR_W + N_THR_W]
    r = int(acc[A_THR])
    nb = int(acc[A_THR + 1])
    return thruster_rates(acc, A_THR_P, r, tau[0], tau[1], tau[2], xp, nb, work)


@njit(cache=True, inline="always")
def _transient(acc, t, first, e0, e1, e2, a0, a1, a2):
    """Settling (the current run of samples within the band, its e^2 integral and max |e|)
    and overshoot (the first error, the largest of opposite sign); before the previous
    sample is overwritten (the e^2 trapezoid reads it)."""
    if first:
        acc[A_EINIT], acc[A_EINIT + 1], acc[A_EINIT + 2] = e0, e1, e2
    d = t - acc[A_TPREV]
    for i in range(3):
        e = e0 if i == 0 else (e1 if i == 1 else e2)
        a = a0 if i == 0 else (a1 if i == 1 else a2)
        ei = acc[A_EINIT + i]
        s = 1.0 if ei > 0.0 else (-1.0 if ei < 0.0 else 0.0)
        acc[A_OVER + i] = _max_nan(acc[A_OVER + i], -s * e) if not first else -s * e
        if a <= acc[A_BAND + i]:
            if math.isnan(acc[A_TIN + i]):  # entered the band: settling restarts here
                acc[A_TIN + i] = t
                acc[A_S2IN + i] = 0.0
                acc[A_PIN + i] = a
            else:
                acc[A_S2IN + i] += d * (acc[A_PREV + P_E2 + i] + e * e) / 2.0
                acc[A_PIN + i] = _max_nan(acc[A_PIN + i], a)
        else:  # outside (or NaN): not settled
            acc[A_TIN + i] = math.nan


@njit(cache=True, inline="always")
def _command(acc, t, first, win, tau_cmd):
    """Peak |tau_cmd| / tau_max, total variation (of the run, and of the window when
    ``win``: this sample and the previous one at t >= t0) and peak rate of the command; a
    step to or from a non-finite command (the last sample of a stopped run) is skipped."""
    if first:
        acc[A_TFIRST] = t
    dt = t - acc[A_TPREV]
    if dt < acc[A_TC]:
        dt = acc[A_TC]  # held between controller samples: a step is one control period's
    for i in range(3):
        c = tau_cmd[i]
        if math.isfinite(c):
            tm = acc[A_TAUMAX + i]
            if math.isnan(tm):
                acc[A_CPEAK] = math.nan  # tau_max unknown
            elif tm > 0.0:  # an unactuated channel (limit 0) has no ratio, as in numpy
                r = abs(c) / tm
                if not math.isnan(acc[A_CPEAK]) and r > acc[A_CPEAK]:
                    acc[A_CPEAK] = r
            cp = acc[A_CPREV + i]
            if not first and math.isfinite(cp):
                step = abs(c - cp)
                acc[A_CVAR + i] += step
                if win:
                    acc[A_CVARW + i] += step
                if step / dt > acc[A_CRATE + i]:
                    acc[A_CRATE + i] = step / dt
        acc[A_CPREV + i] = c


@njit(cache=True, inline="always")
def _track_one(acc, d, windowed, inside, e, iae, prev, ise, peak):
    """One of the along- and cross-track errors: trapezoids of |e| and e^2 over the window,
    its running max there, and this sample as the previous one."""
    a = abs(e)
    if windowed:
        acc[iae] += d * (acc[prev] + a) / 2.0
        acc[ise] += d * (acc[prev + 1] + e * e) / 2.0
    if inside:
        acc[peak] = _max_nan(acc[peak], a)
    acc[prev] = a
    acc[prev + 1] = e * e


@njit(cache=True, inline="always")
def _track(acc, t, inside, ref_k, e0, e1):
    """Along- and cross-track errors (metrics.series.track_errors): the position error in
    the path-tangential frame at the reference point, after the window count is updated
    (a trapezoid needs the previous sample in the window too)."""
    vx = ref_k[3]
    vy = ref_k[4]
    pi_p = math.atan2(vy, vx) if vx * vx + vy * vy > STILL else ref_k[2]
    c = math.cos(pi_p)
    s = math.sin(pi_p)
    d = t - acc[A_TPREV]
    windowed = inside and acc[A_NWIN] > 1.0
    _track_one(acc, d, windowed, inside, c * e0 + s * e1, A_AT_IAE, A_AT_PREV, A_AT_ISE, A_AT_PEAK)
    _track_one(acc, d, windowed, inside, -s * e0 + c * e1, A_XT_IAE, A_XT_PREV, A_XT_ISE, A_XT_PEAK)


@njit(cache=True, inline="always")
def accumulate(acc, t, xp, ref_k, tau_cmd, tau):
    """Add the sample at time ``t`` [s]: plant state ``xp`` (``xp[0:3]`` the pose),
    reference row ``ref_k`` (9,) and commands ``tau_cmd``, ``tau`` (3,), the saturated
    one (NaN at a stop, as the Result's last row)."""
    e0 = xp[0] - ref_k[0]
    e1 = xp[1] - ref_k[1]
    e2 = wrap_angle(xp[2] - ref_k[2])  # eq. (3), yaw wrapped as Result.eta_e
    a0, a1, a2 = abs(e0), abs(e1), abs(e2)
    if acc[A_THR] > 0.0:
        u0, u1, u2 = _thrust(acc, xp, tau)
    else:
        u0, u1, u2 = _applied(acc, 0, xp, tau), _applied(acc, 1, xp, tau), _applied(acc, 2, xp, tau)
    en = u0 * u0 + u1 * u1 + u2 * u2
    first = acc[A_N] == 0.0
    inside = t >= acc[A_T0] - WINDOW_SLACK
    p = A_PREV
    if not first:
        # trapezoid on the interval [t_prev, t], as numpy.trapezoid: d * (y0 + y1) / 2
        d = t - acc[A_TPREV]
        acc[A_IAE0] += d * (acc[p + P_ABS] + a0) / 2.0
        acc[A_IAE0 + 1] += d * (acc[p + P_ABS + 1] + a1) / 2.0
        acc[A_IAE0 + 2] += d * (acc[p + P_ABS + 2] + a2) / 2.0
        acc[A_ENERGY] += d * (acc[p + P_TAU2] + en) / 2.0
        if inside and acc[A_NWIN] > 0.0:
            acc[A_IAE] += d * (acc[p + P_ABS] + a0) / 2.0
            acc[A_IAE + 1] += d * (acc[p + P_ABS + 1] + a1) / 2.0
            acc[A_IAE + 2] += d * (acc[p + P_ABS + 2] + a2) / 2.0
            acc[A_ISE] += d * (acc[p + P_E2] + e0 * e0) / 2.0
            acc[A_ISE + 1] += d * (acc[p + P_E2 + 1] + e1 * e1) / 2.0
            acc[A_ISE + 2] += d * (acc[p + P_E2 + 2] + e2 * e2) / 2.0
            acc[A_ITAE] += d * (acc[p + P_TABS] + t * a0) / 2.0
            acc[A_ITAE + 1] += d * (acc[p + P_TABS + 1] + t * a1) / 2.0
            acc[A_ITAE + 2] += d * (acc[p + P_TABS + 2] + t * a2) / 2.0
    if inside:
        if acc[A_NWIN] == 0.0:
            acc[A_TWIN0] = t
        acc[A_NWIN] += 1.0
        acc[A_PEAK] = _max_nan(acc[A_PEAK], a0)
        acc[A_PEAK + 1] = _max_nan(acc[A_PEAK + 1], a1)
        acc[A_PEAK + 2] = _max_nan(acc[A_PEAK + 2], a2)
    for i in range(3):
        if abs(tau_cmd[i] - tau[i]) > SAT_TOL:  # the command beyond its limit, eq. (2)
            acc[A_SAT + i] += 1.0
    _transient(acc, t, first, e0, e1, e2, a0, a1, a2)
    # the window's pair: this sample inside and the one before it too (NWIN counts this one)
    _command(acc, t, first, inside and acc[A_NWIN] >= 2.0, tau_cmd)
    _track(acc, t, inside, ref_k, e0, e1)
    q = p + P_ABS
    acc[q], acc[q + 1], acc[q + 2] = a0, a1, a2
    q = p + P_E2
    acc[q], acc[q + 1], acc[q + 2] = e0 * e0, e1 * e1, e2 * e2
    q = p + P_TABS
    acc[q], acc[q + 1], acc[q + 2] = t * a0, t * a1, t * a2
    acc[p + P_TAU2] = en
    acc[A_ELAST], acc[A_ELAST + 1], acc[A_ELAST + 2] = e0, e1, e2
    acc[A_N] += 1.0
    acc[A_TPREV] = t
    acc[A_TLAST] = t


@njit(cache=True)
def finish_into(acc, out):
    """The metrics of :data:`METRICS` from a running vector, into ``out`` (N_METRICS,).

    The rules of :func:`auvtrack.metrics.summary`: everything NaN with fewer than two
    samples; the windowed metrics (iae, ise, itae, rms, peak) NaN unless the run goes past
    t0 with at least two samples in the window.
    """
    out[:] = math.nan
    n = acc[A_N]
    if n < 2.0:
        return
    if acc[A_TLAST] > acc[A_T0] and acc[A_NWIN] >= 2.0:
        span = acc[A_TLAST] - acc[A_TWIN0]
        for i in range(3):
            out[M_IAE + i] = acc[A_IAE + i]
            out[M_ISE + i] = acc[A_ISE + i]
            out[M_ITAE + i] = acc[A_ITAE + i]
            out[M_RMS + i] = math.sqrt(acc[A_ISE + i] / span)
            out[M_PEAK + i] = acc[A_PEAK + i]
            out[M_CVARW + i] = acc[A_CVARW + i] / span
        out[M_AT_IAE] = acc[A_AT_IAE]
        out[M_AT_RMS] = math.sqrt(acc[A_AT_ISE] / span)
        out[M_AT_PEAK] = acc[A_AT_PEAK]
        out[M_XT_IAE] = acc[A_XT_IAE]
        out[M_XT_RMS] = math.sqrt(acc[A_XT_ISE] / span)
        out[M_XT_PEAK] = acc[A_XT_PEAK]
    for i in range(3):
        out[M_IAE0 + i] = acc[A_IAE0 + i]
        out[M_SAT + i] = acc[A_SAT + i] / n
    out[M_ENERGY] = acc[A_ENERGY]
    e0, e1, e2 = acc[A_ELAST], acc[A_ELAST + 1], acc[A_ELAST + 2]
    out[M_Z] = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    tlast = acc[A_TLAST]
    span = tlast - acc[A_TFIRST]
    for i in range(3):
        tin = acc[A_TIN + i]
        out[M_SETTLE + i] = tin
        if not math.isnan(tin):
            out[M_PEAK_IN + i] = acc[A_PIN + i]
            if tlast > tin:
                out[M_RMS_IN + i] = math.sqrt(acc[A_S2IN + i] / (tlast - tin))
        ei = acc[A_EINIT + i]
        if ei != 0.0:
            out[M_OVER + i] = max(0.0, acc[A_OVER + i]) / abs(ei)
        out[M_CVAR + i] = acc[A_CVAR + i] / span
        out[M_CRATE + i] = acc[A_CRATE + i]
    out[M_CPEAK] = acc[A_CPEAK]


def finish(acc: np.ndarray) -> dict:
    """The metrics of a running vector as a dict keyed by :data:`METRICS` (floats)."""
    out = np.empty(N_METRICS)
    finish_into(acc, out)
    return dict(zip(METRICS, out.tolist(), strict=True))
