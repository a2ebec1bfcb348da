"""Model-based backstepping with the nominal model (a context baseline).

Classical two-step backstepping (Krstic, Kanellakopoulos and Kokotovic 1995; the
vessel form of Fossen, "Handbook of Marine Craft Hydrodynamics and Motion
Control", 2011, ch. 13) on the transformed model (eq. 7), with f(xi) replaced by
its nominal value from M, C(nu), D(nu) of the paper's AUV; d is not known.
It is B-ORL (borl.py) without networks and identifier, with an exact model.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .._numerics import wrap_angle
from .._validation import scalar, vector
from ..vehicles.dynamics import N_VEHICLE_PARAMS
from .base import Controller
from .borl import DEFAULT_GAMMA1, DEFAULT_GAMMA2
from .identifier import PAPER_INERTIA, known_dynamics, nominal_vehicle_params

P_G1 = 0            # gamma1
P_G2 = 1            # gamma2
P_M = 2             # (3) diag M_nom
P_MINV = 5          # (3) 1 / diag M_nom
P_VP = 8            # (N_VEHICLE_PARAMS) nominal vehicle, vehicles.dynamics.pack layout
N_PARAMS = P_VP + N_VEHICLE_PARAMS


@njit(cache=True)
def backstepping_step(p, x, t, dt, eta_m, nu_m, ref, tau_cmd, diag):
    """One sample of model-based backstepping; see :class:`BacksteppingController`.

    Stateless: ``x`` is not used.
    """
    g1 = p[P_G1]
    g2 = p[P_G2]
    psi = eta_m[2]
    cp = math.cos(psi)
    sp = math.sin(psi)
    fk = np.empty(3)
    # nominal f(xi) of eq. (6)/(7): R_dot nu - R M^-1 (C nu + D nu), d left out
    known_dynamics(p, P_VP, P_MINV, True, True, psi, nu_m, fk)
    om0 = cp * nu_m[0] - sp * nu_m[1]
    om1 = sp * nu_m[0] + cp * nu_m[1]
    om2 = nu_m[2]
    for k in range(3):
        om = om0 if k == 0 else (om1 if k == 1 else om2)
        z1 = eta_m[k] - ref[k]                       # z1 = eta - eta_d
        if k == 2:
            z1 = wrap_angle(z1)
        zd1 = om - ref[3 + k]                        # z1' = omega - eta_d'
        alpha = ref[3 + k] - g1 * z1                 # virtual control, step 1
        z2 = om - alpha                              # step 2 error
        alpha_dot = ref[6 + k] - g1 * zd1            # exact: alpha depends on known signals
        # delta_m = alpha' - z1 - gamma2 z2 - f_nominal, so z2' = -z1 - gamma2 z2 (+ d term)
        diag[12 + k] = alpha_dot - z1 - g2 * z2 - fk[k]
        diag[k] = z2                                 # = e' + gamma1 e, filter-like error
        diag[3 + k] = fk[k]
    # delta = M_nom R^T delta_m (inverse of eq. 6's delta_m = R M^-1 delta)
    tau_cmd[0] = p[P_M] * (cp * diag[12] + sp * diag[13])
    tau_cmd[1] = p[P_M + 1] * (-sp * diag[12] + cp * diag[13])
    tau_cmd[2] = p[P_M + 2] * diag[14]
    for i in range(6, 12):
        diag[i] = np.nan
    for i in range(15, 19):
        diag[i] = np.nan


class BacksteppingController(Controller):
    """Model-based backstepping with the nominal M, C(nu), D(nu) (d unknown).

    z1 = eta - eta_d, alpha = eta_d' - gamma1 z1, z2 = R nu - alpha,
    delta_m = alpha' - z1 - gamma2 z2 - f_nom(xi), delta = M_nom R^T delta_m with
    f_nom = R_dot nu - R M_nom^-1 (C(nu) nu + D(nu) nu) (eq. 6 without d) and
    alpha' = eta_d'' - gamma1 (R nu - eta_d') computed exactly. With the exact model
    the closed loop is z1' = -gamma1 z1 + z2, z2' = -z1 - gamma2 z2 - R M^-1 d, i.e.
    e'' = -(1 + gamma1 gamma2) e - (gamma1 + gamma2) e' + disturbance.

    Parameters
    ----------
    virtual_gain, feedback_gain : float
        gamma1, gamma2 [1/s]. Default 1.3267 and 4.6733: gamma1 + gamma2 = 6 and
        1 + gamma1 gamma2 = 7.2, the equal-bandwidth rule of DESIGN.md §4 (same as B-ORL).
    nominal_inertia : (3,)
        diag(M_nom) [kg, kg, kg m^2]; also sets C(nu). Default the paper AUV's
        (25.8, 24.6612, 2.76) (Section 4). D(nu) is always the paper AUV's.
    tau_max : (3,)
        Actuator limits [N, N, N m]; accepted for a uniform interface, the law has no
        saturation compensation.
    sample_time : float
        Controller period [s] used by :meth:`step` when ``dt`` is not given.
    """

    name = "backstepping"
    kernel = backstepping_step

    def __init__(self, *, virtual_gain=DEFAULT_GAMMA1, feedback_gain=DEFAULT_GAMMA2,
                 nominal_inertia=PAPER_INERTIA, tau_max=(80.0, 80.0, 5.0), sample_time=0.001):
        super().__init__(sample_time=sample_time)
        self.virtual_gain = scalar("virtual_gain", virtual_gain, positive=True)
        self.feedback_gain = scalar("feedback_gain", feedback_gain, positive=True)
        self.nominal_inertia = vector("nominal_inertia", nominal_inertia, 3, positive=True)
        self.tau_max = vector("tau_max", tau_max, 3, positive=True)

    def params_vector(self) -> np.ndarray:
        p = np.zeros(N_PARAMS)
        p[P_G1] = self.virtual_gain
        p[P_G2] = self.feedback_gain
        p[P_M:P_M + 3] = self.nominal_inertia
        p[P_MINV:P_MINV + 3] = 1.0 / self.nominal_inertia
        p[P_VP:] = nominal_vehicle_params(self.nominal_inertia)
        return p

    def state_layout(self) -> dict:
        return {}

    def initial_state(self, eta, nu) -> np.ndarray:
        """No internal state: a single unused entry (numba needs a typed array)."""
        return np.zeros(1)

    def settings(self) -> dict:
        return {"virtual_gain": self.virtual_gain, "feedback_gain": self.feedback_gain,
                "nominal_inertia": self.nominal_inertia.tolist(),
                "tau_max": self.tau_max.tolist(), "sample_time": self.sample_time}
