"""Model-based backstepping with the nominal model (a context baseline).

Classical two-step backstepping (Krstic, Kanellakopoulos and Kokotovic 1995; the
vessel form of Fossen, "Handbook of Marine Craft Hydrodynamics and Motion
Control", 2011, ch. 13) on the transformed model (eq. 7), with f(xi) replaced by
its nominal value from M, C(nu), D(nu) of the nominal model (``nominal``: a preset
or the plant itself; by default the paper's AUV); d is not known.
It is B-ORL (borl.py) without networks and identifier, with an exact model.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._numerics import inertial_velocity, tracking_error
from ..vehicles.dynamics import N_VEHICLE_PARAMS
from .base import Controller, Stateless
from .borl import OPTIONS as BORL_OPTIONS
from .identifier import (
    MODEL_INERTIA,
    NOMINAL,
    NominalModel,
    command_from_delta_m,
    known_dynamics,
)
from .options import SAMPLE_TIME, TAU_MAX, Entry, Options

# --- options, declared once (constructor, settings, [controller] schema, docs) ----
OPTIONS = Options(
    replace(BORL_OPTIONS["virtual_gain"], doc="virtual control gain of step 1"),
    replace(BORL_OPTIONS["feedback_gain"], doc="control gain of step 2"),
    NOMINAL,
    MODEL_INERTIA,
    replace(
        TAU_MAX,
        doc="actuator limits; accepted for a uniform interface, the law has no "
        "saturation compensation",
    ),
    SAMPLE_TIME,
)

# --- parameter vector layout: offsets follow from the declaration -------------
PARAMS = OPTIONS.layout(
    "virtual_gain",
    "feedback_gain",
    Entry(
        "nominal_vehicle",
        N_VEHICLE_PARAMS,
        lambda c: c.nominal_vehicle(),
        "nominal vehicle (M_nom, C, D), vehicles.dynamics.pack layout",
    ),
)
P_G1 = PARAMS.offset("virtual_gain")  # gamma1
P_G2 = PARAMS.offset("feedback_gain")  # gamma2
P_VP = PARAMS.offset("nominal_vehicle")  # (N_VEHICLE_PARAMS) nominal vehicle
N_PARAMS = PARAMS.fixed_size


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
    known_dynamics(p, P_VP, True, True, psi, nu_m, fk)
    om0, om1, om2 = inertial_velocity(cp, sp, nu_m)
    errors = tracking_error(eta_m, ref, om0, om1, om2)
    oms = (om0, om1, om2)
    # BacksteppingController.diagnostics: s = z2 at 0..2, f_hat = f_nominal at 3..5,
    # delta_m at 6..8
    for k in range(3):
        om = oms[k]
        z1 = errors[k]  # z1 = eta - eta_d
        zd1 = errors[3 + k]  # z1' = omega - eta_d'
        alpha = ref[3 + k] - g1 * z1  # virtual control, step 1
        z2 = om - alpha  # step 2 error
        alpha_dot = ref[6 + k] - g1 * zd1  # exact: alpha depends on known signals
        # delta_m = alpha' - z1 - gamma2 z2 - f_nominal, so z2' = -z1 - gamma2 z2 (+ d term)
        diag[6 + k] = alpha_dot - z1 - g2 * z2 - fk[k]
        diag[k] = z2  # = e' + gamma1 e, filter-like error
        diag[3 + k] = fk[k]
    command_from_delta_m(p, P_VP, cp, sp, diag, tau_cmd)  # delta = M_nom R^T delta_m


class BacksteppingController(NominalModel, Stateless, Controller):
    """Model-based backstepping with the nominal M, C(nu), D(nu) (d unknown).

    z1 = eta - eta_d, alpha = eta_d' - gamma1 z1, z2 = R nu - alpha,
    delta_m = alpha' - z1 - gamma2 z2 - f_nom(xi), delta = M_nom R^T delta_m with
    f_nom = R_dot nu - R M_nom^-1 (C(nu) nu + D(nu) nu) (eq. 6 without d, M_nom, C, D of the
    ``nominal`` model, full M_nom allowed) and
    alpha' = eta_d'' - gamma1 (R nu - eta_d') computed exactly. With the exact model
    the closed loop is z1' = -gamma1 z1 + z2, z2' = -z1 - gamma2 z2 - R M^-1 d, i.e.
    e'' = -(1 + gamma1 gamma2) e - (gamma1 + gamma2) e' + disturbance.

    Gains: gamma1 + gamma2 = 6 and 1 + gamma1 gamma2 = 7.2, the equal-bandwidth rule
    (docs/design.md), as B-ORL. The options are declared once in ``OPTIONS``.
    """

    name = "backstepping"
    label = "Backstepping"
    color = "tab:brown"
    description = (
        "Classical baseline (not in the paper): model-based backstepping, same limits and "
        "scenario; gives the RL results context."
    )
    kernel = backstepping_step
    diagnostics = (("s", 3), ("f_hat", 3), ("delta_m", 3))
    options = OPTIONS
    params = PARAMS
