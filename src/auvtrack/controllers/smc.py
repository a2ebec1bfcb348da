"""Boundary-layer sliding-mode control with the nominal model (a context baseline).

Sliding-mode control of a marine craft in the style of Fossen (2021), *Handbook of
Marine Craft Hydrodynamics and Motion Control*, 2nd ed., the sliding-mode sections of
the advanced motion control chapter (Fossen's Python Vehicle Simulator implements the
integral variant, ``lib/control.py: integralSMC``, citing eq. 16.479), and Slotine and
Li (1991), *Applied Nonlinear Control*, ch. 7 (boundary layer). Here per inertial
channel on the transformed model (eq. 7 of the paper), eta' = omega,
omega' = f(xi) + delta_m with delta_m = R(psi) M^-1 tau (eq. 6):

    e = eta - eta_d (yaw wrapped),   e' = R(psi) nu - eta_d'
    s = Lambda e + e'                                   sliding variable (eq. 4's filter error)
    delta_m = eta_d'' - Lambda e' - f_nom - K s - eta sat(s / phi)
    tau = M_nom R(psi)^T delta_m

with the nominal f_nom = R_dot(psi) nu - R(psi) M_nom^-1 (C(nu) nu + D(nu) nu), the
part of f a model-based controller knows (the baselines' ``known_dynamics``); the
disturbance d is unknown. The first three terms are the equivalent control, which
makes s' = 0 on the nominal model; K s + eta sat(s/phi) is the reaching law, and
sat(z) = min(max(z, -1), 1) replaces sign(s) by a boundary layer of width phi to
avoid chattering. With the exact model and d = 0,

    s' = -K s - eta sat(s / phi),

so inside the layer (|s| <= phi) s decays at the rate K + eta / phi, outside it
s' = -K s -+ eta until |s| = phi; on s = 0 the error obeys e' = -Lambda e. A bounded
unknown part |Delta f| < eta is rejected down to the layer.

Defaults (equal-bandwidth rule of the other baselines: position gain 7.2, velocity
gain 6, the proposed controller's K_s Lambda and K_s): inside the layer the error
obeys e'' + (Lambda + K_eff) e' + Lambda K_eff e = 0 with K_eff = K + eta / phi, so
Lambda + K_eff = 6 and Lambda K_eff = 7.2, i.e. Lambda = 3 - sqrt(1.8) = 1.6584 1/s (the
sliding dynamics, the slower pole) and K_eff = 3 + sqrt(1.8) = 4.3416 1/s (reaching).
The closed-loop poles -1.66 and -4.34 are those of the PID's PD part. eta = 0.5 m/s^2
(rad/s^2 for yaw) bounds the paper AUV's |M^-1 d| on its run (below 0.3), phi = 0.5
m/s, so eta / phi = 1 1/s and K = 3.3416 1/s.

Inside the layer this law is, term for term, the nominal backstepping law with the
same bandwidth (backstepping.py: 1 + gamma1 gamma2 = Lambda K_eff = 7.2,
gamma1 + gamma2 = Lambda + K_eff = 6): both give e'' = -7.2 e - 6 e' + Delta f. The two
differ only while |s| > phi, where the switching term is capped at eta; on the paper's
run, where s leaves the layer only during the first seconds, their IAE from 10 s agree
to four digits (the report's table of every metric).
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
from .identifier import (
    MODEL_INERTIA,
    NOMINAL,
    NominalModel,
    command_from_delta_m,
    known_dynamics,
)
from .options import SAMPLE_TIME, TAU_MAX, Entry, Option, Options

SURFACE_GAIN = 3.0 - math.sqrt(1.8)  # Lambda: slower root of z^2 - 6 z + 7.2
REACHING_RATE = 3.0 + math.sqrt(1.8)  # K + eta / phi: the faster root
SWITCHING_GAIN = 0.5
BOUNDARY_LAYER = 0.5

OPTIONS = Options(
    Option(
        "surface_gain",
        SURFACE_GAIN,
        kind="vector",
        unit="1/s",
        symbol="Lambda",
        equation="eq. (4)",
        doc="sliding surface s = Lambda e + e', diagonal; on s = 0 the error decays at this rate",
        gt=0.0,
        le=1.0e3,
        search=(0.17, 16.6),
    ),
    Option(
        "feedback_gain",
        REACHING_RATE - SWITCHING_GAIN / BOUNDARY_LAYER,
        kind="vector",
        unit="1/s",
        symbol="K",
        doc="linear reaching gain; K + eta / phi is the decay rate of s inside the boundary layer",
        ge=0.0,
        le=1.0e4,
        search=(0.33, 33.4),
    ),
    Option(
        "switching_gain",
        SWITCHING_GAIN,
        kind="vector",
        unit="m/s^2, m/s^2, rad/s^2",
        symbol="eta",
        doc="switching gain, a bound on the unknown part of f it rejects",
        ge=0.0,
        le=1.0e4,
        search=(0.05, 5.0),
    ),
    Option(
        "boundary_layer",
        BOUNDARY_LAYER,
        kind="vector",
        unit="m/s, m/s, rad/s",
        symbol="phi",
        doc="boundary-layer width: sat(s/phi) replaces sign(s)",
        ge=1.0e-4,
        le=1.0e3,
        search=(0.05, 5.0),
    ),
    Option(
        "nominal_coriolis_damping",
        True,
        equation="eq. (1)",
        doc="include the nominal "
        "C(nu) nu + D(nu) nu in f_nom (false: only the kinematic term R_dot nu)",
    ),
    NOMINAL,
    MODEL_INERTIA,
    replace(
        TAU_MAX,
        doc="actuator limits; accepted for a uniform interface, the law has "
        "no saturation compensation",
    ),
    SAMPLE_TIME,
)

PARAMS = OPTIONS.layout(
    "surface_gain",
    "feedback_gain",
    "switching_gain",
    "boundary_layer",
    "nominal_coriolis_damping",
    Entry(
        "nominal_vehicle",
        N_VEHICLE_PARAMS,
        lambda c: c.nominal_vehicle(),
        "nominal vehicle (M_nom, C, D), vehicles.dynamics.pack layout",
    ),
)
P_LAMBDA = PARAMS.offset("surface_gain")  # (3) Lambda
P_K = PARAMS.offset("feedback_gain")  # (3) K
P_ETA = PARAMS.offset("switching_gain")  # (3) eta
P_PHI = PARAMS.offset("boundary_layer")  # (3) phi
P_MODEL = PARAMS.offset("nominal_coriolis_damping")  # 1: C nu + D nu in f_nom
P_VP = PARAMS.offset("nominal_vehicle")  # (N_VEHICLE_PARAMS) nominal vehicle


@njit(cache=True)
def smc_step(p, x, t, dt, eta_m, nu_m, ref, tau_cmd, diag):
    """One sample of the boundary-layer SMC; see :class:`SMCController`. Stateless.

    Writes SMCController.diagnostics: s at 0..2, f_hat = f_nom at 3..5, delta_m at 6..8.
    """
    psi = eta_m[2]
    cp = math.cos(psi)
    sp = math.sin(psi)
    fk = np.empty(3)
    # f_nom of eq. (6)/(7): R_dot nu - R M_nom^-1 (C nu + D nu), d left out
    known_dynamics(p, P_VP, True, p[P_MODEL] > 0.5, psi, nu_m, fk)
    om0, om1, om2 = inertial_velocity(cp, sp, nu_m)  # omega = R(psi) nu, eq. (6)
    errors = tracking_error(eta_m, ref, om0, om1, om2)
    for k in range(3):
        e = errors[k]
        ed = errors[3 + k]
        lam = p[P_LAMBDA + k]
        s = lam * e + ed  # sliding variable, eq. (4)
        z = s / p[P_PHI + k]
        sat = min(max(z, -1.0), 1.0)  # boundary layer instead of sign(s)
        # equivalent control (s' = 0 on the nominal model) plus the reaching law
        diag[6 + k] = ref[6 + k] - lam * ed - fk[k] - p[P_K + k] * s - p[P_ETA + k] * sat
        diag[k] = s
        diag[3 + k] = fk[k]
    command_from_delta_m(p, P_VP, cp, sp, diag, tau_cmd)  # tau = M_nom R^T delta_m


class SMCController(NominalModel, Stateless, Controller):
    """Boundary-layer sliding-mode control on s = Lambda e + e' with the nominal model.

    delta_m = eta_d'' - Lambda e' - f_nom - K s - eta sat(s / phi),
    tau = M_nom R^T(psi) delta_m; see :mod:`auvtrack.controllers.smc` for the
    derivation and the defaults (equal-bandwidth rule: Lambda = 1.6584 1/s,
    K + eta / phi = 4.3416 1/s). The options are declared once in ``OPTIONS``.
    """

    name = "smc"
    label = "SMC"
    color = "tab:gray"
    description = (
        "Classical baseline (not in the paper): boundary-layer sliding-mode control "
        "(Fossen 2021; Slotine and Li 1991) on the filter error s = Λe + ė, with the "
        "equivalent control from the nominal M, C(ν), D(ν) and the reaching law "
        "−K s − η sat(s/φ); gains by the equal-bandwidth rule (Λ = 1.66, K + η/φ = 4.34)."
    )
    kernel = smc_step
    diagnostics = (("s", 3), ("f_hat", 3), ("delta_m", 3))
    options = OPTIONS
    params = PARAMS
