"""Classical PID on the inertial-frame error, with anti-windup (a context baseline)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .._numerics import wrap_angle
from .._validation import choice, scalar, vector
from .base import Controller
from .identifier import PAPER_INERTIA

P_KP = 0            # (3) proportional gains [N/m, N/m, N m/rad]
P_KI = 3            # (3) integral gains [N/(m s), ...]
P_KD = 6            # (3) derivative gains [N s/m, ...]
P_TT = 9            # back-calculation tracking time T_t [s]
P_TAUMAX = 10       # (3) limits the controller assumes, eq. (2)
P_AW = 13           # 0 none, 1 back-calculation, 2 conditional integration
P_LAMBDA = 14       # (3) kp / kd, the filter-like error e' + Lambda e reported as "s"
N_PARAMS = 17

AW_MODES = {"none": 0, "back-calculation": 1, "conditional": 2}


@njit(cache=True)
def pid_step(p, x, t, dt, eta_m, nu_m, ref, tau_cmd, diag):
    """One sample of the PID law; see :class:`PIDController`. State: integral term I (3,)."""
    psi = eta_m[2]
    cp = math.cos(psi)
    sp = math.sin(psi)
    # eq. (3), (6): inertial error and its derivative from the measured velocity
    e0 = eta_m[0] - ref[0]
    e1 = eta_m[1] - ref[1]
    e2 = wrap_angle(eta_m[2] - ref[2])
    d0 = cp * nu_m[0] - sp * nu_m[1] - ref[3]
    d1 = sp * nu_m[0] + cp * nu_m[1] - ref[4]
    d2 = nu_m[2] - ref[5]
    # u = -Kp e - Kd e' + I, inertial frame [N, N, N m]
    u0 = -p[P_KP] * e0 - p[P_KD] * d0 + x[0]
    u1 = -p[P_KP + 1] * e1 - p[P_KD + 1] * d1 + x[1]
    u2 = -p[P_KP + 2] * e2 - p[P_KD + 2] * d2 + x[2]
    # body-frame force tau = R^T(psi) u (eq. 1)
    tau_cmd[0] = cp * u0 + sp * u1
    tau_cmd[1] = -sp * u0 + cp * u1
    tau_cmd[2] = u2
    # eq. (2): the excess the actuators will cut, back in the inertial frame
    b0 = min(max(tau_cmd[0], -p[P_TAUMAX]), p[P_TAUMAX]) - tau_cmd[0]
    b1 = min(max(tau_cmd[1], -p[P_TAUMAX + 1]), p[P_TAUMAX + 1]) - tau_cmd[1]
    b2 = min(max(tau_cmd[2], -p[P_TAUMAX + 2]), p[P_TAUMAX + 2]) - tau_cmd[2]
    x0 = cp * b0 - sp * b1
    x1 = sp * b0 + cp * b1
    x2 = b2

    diag[0] = d0 + p[P_LAMBDA] * e0
    diag[1] = d1 + p[P_LAMBDA + 1] * e1
    diag[2] = d2 + p[P_LAMBDA + 2] * e2
    for i in range(3, 19):   # no observer, estimate, networks or intermediate control
        diag[i] = np.nan

    mode = int(p[P_AW])
    es = (e0, e1, e2)
    xs = (x0, x1, x2)
    for i in range(3):
        rate = -p[P_KI + i] * es[i]          # I' = -Ki e
        if mode == 1:
            # back-calculation (Astrom and Hagglund): I' = -Ki e + (u_sat - u) / T_t
            rate += xs[i] / p[P_TT]
        elif mode == 2:
            # conditional integration: hold I while saturated and integrating would deepen
            # it, i.e. push u against the excess R (sat(tau) - tau) the actuators cut
            if abs(xs[i]) > 1e-12 and rate * xs[i] < 0.0:
                rate = 0.0
        x[i] += dt * rate


class PIDController(Controller):
    """PID on the inertial-frame tracking error, body-frame force through R^T(psi).

    u = -K_p e - K_d e' - K_i int e (inertial frame, yaw error wrapped), with e' from the
    measured velocity R(psi) nu (no differentiation, as the proposed controller uses
    it), and tau = R^T(psi) u. No feedforward and no model terms.

    Gains (equal-bandwidth rule of DESIGN.md §4): the PD part gives, per channel of
    the double integrator m e'' = u, e'' = -(k_p e + k_d e') with k_p = 7.2 1/s^2 and
    k_d = 6 1/s, the linear part of the proposed K_s s term (K_s Lambda = 7.2, K_s = 6);
    the force gains are these times the nominal inertia (m11 for x, m22 for y, m33
    for yaw) -- the only model number a PID tuner needs. The integral gain
    k_i = 2 1/s^3 is this library's choice: s^3 + 6 s^2 + 7.2 s + 2 has the PD poles
    moved from (-4.34, -1.66) to (-4.50, -1.10) plus a slow integral pole at -0.41 1/s.

    Anti-windup (default back-calculation, Astrom and Hagglund): the integral term I
    follows I' = -K_i e + (u_sat - u) / T_t, where u_sat - u is the part of the command
    the saturation of eq. (2) cuts (evaluated in the body frame with ``tau_max`` and
    rotated back), T_t = sqrt(T_i T_d) with T_i = k_p / k_i and T_d = k_d / k_p.
    "conditional" holds I while the channel saturates and I' would push it further;
    "none" integrates always.

    Parameters
    ----------
    proportional_gain, derivative_gain, integral_gain : float or (3,)
        k_p [1/s^2], k_d [1/s], k_i [1/s^3], per inertial channel (x, y, psi), scaled by
        ``nominal_inertia``. Default 7.2, 6 (DESIGN.md §4) and 2 (see above).
    anti_windup : {"back-calculation", "conditional", "none"}
        Default "back-calculation".
    tracking_time : float, optional
        T_t [s] of back-calculation. Default None: sqrt(T_i T_d) (Astrom and Hagglund's
        rule of thumb): T_i = k_p/k_i = 3.6 s, T_d = k_d/k_p = 0.83 s, so 1.73 s with the
        default gains.
    nominal_inertia : (3,)
        [kg, kg, kg m^2] scaling the gains to forces. Default the paper AUV's
        (25.8, 24.6612, 2.76) (DESIGN.md §4).
    tau_max : (3,)
        Limits the anti-windup assumes [N, N, N m]. Default (80, 80, 5) (eq. 2, Section 4).
    sample_time : float
        Controller period [s] used by :meth:`step` when ``dt`` is not given.
    """

    name = "pid"
    kernel = pid_step

    def __init__(self, *, proportional_gain=7.2, derivative_gain=6.0, integral_gain=2.0,
                 anti_windup="back-calculation", tracking_time=None,
                 nominal_inertia=PAPER_INERTIA, tau_max=(80.0, 80.0, 5.0), sample_time=0.001):
        super().__init__(sample_time=sample_time)
        self.proportional_gain = vector("proportional_gain", proportional_gain, 3,
                                        positive=True)
        self.derivative_gain = vector("derivative_gain", derivative_gain, 3, positive=True)
        self.integral_gain = vector("integral_gain", integral_gain, 3, nonnegative=True)
        self.anti_windup = choice("anti_windup", anti_windup, set(AW_MODES))
        if tracking_time is None:
            ki = np.where(self.integral_gain > 0, self.integral_gain, np.inf)
            ti = self.proportional_gain / ki
            td = self.derivative_gain / self.proportional_gain
            tt = float(np.min(np.sqrt(ti * td)))
            self.tracking_time = tt if math.isfinite(tt) and tt > 0 else 1.0
            self._tracking_time_option = None
        else:
            self.tracking_time = scalar("tracking_time", tracking_time, positive=True)
            self._tracking_time_option = self.tracking_time
        self.nominal_inertia = vector("nominal_inertia", nominal_inertia, 3, positive=True)
        self.tau_max = vector("tau_max", tau_max, 3, positive=True)

    def params_vector(self) -> np.ndarray:
        p = np.zeros(N_PARAMS)
        p[P_KP:P_KP + 3] = self.nominal_inertia * self.proportional_gain
        p[P_KI:P_KI + 3] = self.nominal_inertia * self.integral_gain
        p[P_KD:P_KD + 3] = self.nominal_inertia * self.derivative_gain
        p[P_TT] = self.tracking_time
        p[P_TAUMAX:P_TAUMAX + 3] = self.tau_max
        p[P_AW] = AW_MODES[self.anti_windup]
        p[P_LAMBDA:P_LAMBDA + 3] = self.proportional_gain / self.derivative_gain
        return p

    def state_layout(self) -> dict:
        return {"integral": slice(0, 3)}

    def initial_state(self, eta, nu) -> np.ndarray:
        """The integral term starts at 0."""
        return np.zeros(3)

    def settings(self) -> dict:
        return {
            "proportional_gain": self.proportional_gain.tolist(),
            "derivative_gain": self.derivative_gain.tolist(),
            "integral_gain": self.integral_gain.tolist(), "anti_windup": self.anti_windup,
            "tracking_time": self.tracking_time,
            "nominal_inertia": self.nominal_inertia.tolist(),
            "tau_max": self.tau_max.tolist(), "sample_time": self.sample_time,
        }
