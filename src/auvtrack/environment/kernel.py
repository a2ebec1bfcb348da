"""The forced plant kernel: a base plant (calm water or a current) plus waves, a disturbance
series and actuator dynamics, in the (load, rates, project) form of :mod:`auvtrack.sim.integrators`.

Layout, on top of the base kernel's:

* state: the base state (``[eta, nu]``, or ``[eta, nu, V_c]`` in a current), then the
  three applied inputs tau_a (the actuator states of
  :class:`auvtrack.actuators.ActuatorDynamics`), from index ``nb``;
* parameters: the base's vector padded to ``E0`` (the vehicle's and the current's
  blocks), then the environment block ``pp[E0:E0 + N_ENV_PARAMS]`` below;
* inputs: the base's row (one column, the current's noise), then
  ``[zeta, X_d, Y_d, N_d]`` from ``W0``: the wave elevation [m] and the disturbance
  series [N, N, N m] sampled at the step's midpoint t + h / 2 and held over the step
  (the midpoint rule integrates them to second order).

The vehicle sees the applied input plus the environment force (tau_env enters
eq. (1) beside tau)::

    tau_env = [K_X cos(b) zeta, K_Y sin(b) zeta, K_N sin(2 b) zeta] + F_d(psi),  b = beta_w - psi

with F_d the series, rotated by R(psi)^T when it is given in the inertial frame; the
heading of every RK4 stage enters both terms. A channel without actuator dynamics
(1/T = 0 in the block) passes the saturated command straight through, as eq. (2)
alone; the others follow ``T tau_a' = sat(tau_cmd) - tau_a`` with the rate clipped.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..actuators import lag_rate
from ..vehicles.dynamics import CALM_WATER_KERNEL, N_VEHICLE_PARAMS
from .current import CURRENT_KERNEL, N_CURRENT_PARAMS, current_projection

# --- the environment block of the plant parameters -----------------------------
E0 = N_VEHICLE_PARAMS + N_CURRENT_PARAMS  # after the vehicle's and the current's blocks
E_GAIN = E0  # K_X [N/m], K_Y [N/m], K_N [N m/m]
E_DIR = E0 + 3  # cos(beta_w), sin(beta_w)
E_INERTIAL = E0 + 5  # 1.0 when the disturbance series is in the inertial frame
E_INVT = E0 + 6  # 1/T per channel; 0 = no actuator dynamics (eq. (2) alone)
E_RATE = E0 + 9  # rate limit R per channel, inf = none
E_FORCING = E0 + 12  # 1.0 when waves or a disturbance series act (else tau_env = 0)
N_ENV_PARAMS = 13
W0 = 1  # first environment column of an input row (after the current's)
N_INPUTS = 4  # zeta, X_d, Y_d, N_d


@njit(cache=True, inline="always")
def environment_force(pp, w, psi):
    """tau_env(psi, w) in the body frame [N, N, N m] (module docstring)."""
    c = math.cos(psi)
    s = math.sin(psi)
    cb = pp[E_DIR] * c + pp[E_DIR + 1] * s  # cos(beta_w - psi)
    sb = pp[E_DIR + 1] * c - pp[E_DIR] * s  # sin(beta_w - psi)
    zeta = w[W0]
    fx, fy = w[W0 + 1], w[W0 + 2]
    if pp[E_INERTIAL] != 0.0:
        fx, fy = c * w[W0 + 1] + s * w[W0 + 2], -s * w[W0 + 1] + c * w[W0 + 2]  # R(psi)^T
    return (
        pp[E_GAIN] * cb * zeta + fx,
        pp[E_GAIN + 1] * sb * zeta + fy,
        pp[E_GAIN + 2] * 2.0 * sb * cb * zeta + w[W0 + 3],
    )


@njit(cache=True, inline="always")
def applied(pp, i, command, state):
    """The input channel i acts with: the actuator state, or the command when it has none."""
    return command if pp[E_INVT + i] == 0.0 else state


# --- templates, copied per base kernel (the base's functions and NB bound as globals) ---


def _unbound(*args):  # pragma: no cover - placeholder, rebound per copy
    """Stands for the base kernel's load or rates until ``_forced`` binds them in a copy."""
    raise RuntimeError("template")


base_load = base_rates = _unbound


NB = 6


def _load_template(x):
    """The base state, then the three actuator states."""
    return base_load(x) + (x[NB], x[NB + 1], x[NB + 2])


def _rates_template(pp, w, t, s, tau):
    """The base rates with tau_a + tau_env as the input, then the actuators' rates."""
    e0, e1, e2 = 0.0, 0.0, 0.0
    if pp[E_FORCING] != 0.0:  # actuators alone: no force, skip its trigonometry
        e0, e1, e2 = environment_force(pp, w, s[2])
    a0, a1, a2 = s[NB], s[NB + 1], s[NB + 2]
    u = (
        applied(pp, 0, tau[0], a0) + e0,
        applied(pp, 1, tau[1], a1) + e1,
        applied(pp, 2, tau[2], a2) + e2,
    )
    return base_rates(pp, w, t, s, u) + (
        lag_rate(pp[E_INVT], pp[E_RATE], tau[0], a0),
        lag_rate(pp[E_INVT + 1], pp[E_RATE + 1], tau[1], a1),
        lag_rate(pp[E_INVT + 2], pp[E_RATE + 2], tau[2], a2),
    )


@njit(cache=True, inline="always")
def _keep(pp, s):
    """Projection of the forced calm-water plant: nothing is bounded."""
    return s


@njit(cache=True, inline="always")
def _current_then_keep(pp, s):
    """Projection of the forced plant in a current: the current's bounds, actuators as they are."""
    return current_projection(pp, s) + (s[7], s[8], s[9])


def _forced(base, nb: int, project, label: str):
    from ..sim.integrators import named_copy  # here: sim imports this package

    load, rates, _ = base
    bind = {"base_load": load, "base_rates": rates, "NB": nb}
    f_load = named_copy(_load_template, f"forced_load_{label}", bind)
    f_rates = named_copy(_rates_template, f"forced_rates_{label}", bind)
    return (f_load, f_rates, project)


_FORCED: dict = {}


def forced_kernel(base_kernel):
    """(kernel, nb) of the forced plant over ``base_kernel`` (calm water: state 9; a
    current: state 10), built once."""
    if base_kernel is CALM_WATER_KERNEL:
        key, nb, project = "calm", 6, _keep
    elif base_kernel is CURRENT_KERNEL:
        key, nb, project = "current", 7, _current_then_keep
    else:
        raise ValueError("a forced kernel exists over calm water and over a current only")
    if key not in _FORCED:
        _FORCED[key] = (_forced(base_kernel, nb, project, key), nb)
    return _FORCED[key]


def forces_along(pp: np.ndarray, w: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """tau_env (n, 3) for input rows ``w`` (n, W0 + N_INPUTS) and headings ``psi`` (n,).

    The formula of :func:`environment_force` in numpy, for recording and plotting.
    """
    c, s = np.cos(psi), np.sin(psi)
    cb = pp[E_DIR] * c + pp[E_DIR + 1] * s
    sb = pp[E_DIR + 1] * c - pp[E_DIR] * s
    zeta = w[:, W0]
    fx, fy = w[:, W0 + 1], w[:, W0 + 2]
    if pp[E_INERTIAL] != 0.0:
        fx, fy = c * w[:, W0 + 1] + s * w[:, W0 + 2], -s * w[:, W0 + 1] + c * w[:, W0 + 2]
    return np.stack(
        [
            pp[E_GAIN] * cb * zeta + fx,
            pp[E_GAIN + 1] * sb * zeta + fy,
            pp[E_GAIN + 2] * 2.0 * sb * cb * zeta + w[:, W0 + 3],
        ],
        axis=-1,
    )
