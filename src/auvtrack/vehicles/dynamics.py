"""Compiled 3-DOF dynamics of a diagonal-inertia vehicle (eq. 1).

The parameter vector ``vp`` packs everything a vehicle of this family needs, so
one compiled kernel serves every vehicle: a new vehicle is new data, not new
code. Layout (see :func:`pack`):

``vp[0:3]``
    m11, m22, m33: diagonal of the inertia matrix M [kg, kg, kg m^2].
``vp[3:66]``
    damping coefficients ``Dc[i, j, b]`` (3 x 3 x 7, C order): entry D_ij of
    D(nu) is ``sum_b Dc[i, j, b] * basis_b`` with the damping basis
    ``[1, |u|, |v|, |r|, u^2, v^2, r^2]``.
``vp[66:105]``
    disturbance coefficients ``dc[i, b]`` (3 x 13): d_i(nu) is
    ``sum_b dc[i, b] * basis_b`` with the disturbance basis
    ``[1, u, v, r, u^2, v^2, r^2, u^3, v^3, r^3, sin u, sin v, sin r]``.
``vp[105:114]``
    1.0 where the damping entry D_ij has a non-zero coefficient, else 0.0
    (derived by :func:`pack`; lets the kernel skip empty entries).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

N_DAMPING_BASIS = 7
N_DISTURBANCE_BASIS = 13
DAMPING_BASIS = ("1", "|u|", "|v|", "|r|", "u^2", "v^2", "r^2")
DISTURBANCE_BASIS = ("1", "u", "v", "r", "u^2", "v^2", "r^2", "u^3", "v^3", "r^3",
                     "sin u", "sin v", "sin r")
_D0 = 3
_DIST0 = _D0 + 9 * N_DAMPING_BASIS
_MASK0 = _DIST0 + 3 * N_DISTURBANCE_BASIS
N_VEHICLE_PARAMS = _MASK0 + 9


def pack(mass, damping, disturbance) -> np.ndarray:
    """Pack (3,), (3, 3, 7) and (3, 13) arrays into the kernel's parameter vector."""
    vp = np.zeros(N_VEHICLE_PARAMS)
    vp[0:3] = mass
    vp[_D0:_DIST0] = np.asarray(damping, dtype=np.float64).reshape(-1)
    vp[_DIST0:_MASK0] = np.asarray(disturbance, dtype=np.float64).reshape(-1)
    vp[_MASK0:] = np.any(np.asarray(damping).reshape(9, N_DAMPING_BASIS) != 0.0, axis=1)
    return vp


@njit(cache=True, inline="always")
def rotation(psi, out):
    """R(psi) of eq. (1): body to inertial rotation about z, written into ``out`` (3, 3)."""
    c = math.cos(psi)
    s = math.sin(psi)
    out[0, 0] = c
    out[0, 1] = -s
    out[0, 2] = 0.0
    out[1, 0] = s
    out[1, 1] = c
    out[1, 2] = 0.0
    out[2, 0] = 0.0
    out[2, 1] = 0.0
    out[2, 2] = 1.0


@njit(cache=True)
def damping_matrix(vp, nu, out):
    """D(nu) of eq. (1) into ``out`` (3, 3) [kg/s, kg m/s, kg m^2/s]."""
    u, v, r = nu[0], nu[1], nu[2]
    b = (1.0, abs(u), abs(v), abs(r), u * u, v * v, r * r)
    for i in range(3):
        for j in range(3):
            acc = 0.0
            base = _D0 + (i * 3 + j) * N_DAMPING_BASIS
            for k in range(N_DAMPING_BASIS):
                acc += vp[base + k] * b[k]
            out[i, j] = acc


@njit(cache=True)
def disturbance(vp, nu, out):
    """Unmodelled dynamics and disturbance d(nu) of eq. (1) into ``out`` (3,) [N, N, N m]."""
    u, v, r = nu[0], nu[1], nu[2]
    b = (1.0, u, v, r, u * u, v * v, r * r, u * u * u, v * v * v, r * r * r,
         math.sin(u), math.sin(v), math.sin(r))
    for i in range(3):
        acc = 0.0
        base = _DIST0 + i * N_DISTURBANCE_BASIS
        for k in range(N_DISTURBANCE_BASIS):
            acc += vp[base + k] * b[k]
        out[i] = acc


@njit(cache=True)
def coriolis_matrix(vp, nu, out):
    """C(nu) of eq. (1) into ``out`` (3, 3); skew-symmetric for diagonal M."""
    m11, m22 = vp[0], vp[1]
    u, v = nu[0], nu[1]
    out[:, :] = 0.0
    out[0, 2] = -m22 * v
    out[1, 2] = m11 * u
    out[2, 0] = m22 * v
    out[2, 1] = -m11 * u


@njit(cache=True, inline="always")
def _row(vp, i, u, v, r, au, av, ar, u2, v2, r2):
    """Row i of D(nu) nu + d(nu), eq. (1)."""
    dnu = 0.0
    for j in range(3):
        if vp[_MASK0 + i * 3 + j] == 0.0:
            continue
        b = _D0 + (i * 3 + j) * N_DAMPING_BASIS
        dij = (vp[b] + vp[b + 1] * au + vp[b + 2] * av + vp[b + 3] * ar
               + vp[b + 4] * u2 + vp[b + 5] * v2 + vp[b + 6] * r2)
        nuj = u if j == 0 else (v if j == 1 else r)
        dnu += dij * nuj
    b = _DIST0 + i * N_DISTURBANCE_BASIS
    di = (vp[b] + vp[b + 1] * u + vp[b + 2] * v + vp[b + 3] * r + vp[b + 4] * u2
          + vp[b + 5] * v2 + vp[b + 6] * r2 + vp[b + 7] * u2 * u + vp[b + 8] * v2 * v
          + vp[b + 9] * r2 * r)
    # the sine terms are rare: skip the transcendental when its coefficient is zero
    if vp[b + 10] != 0.0:
        di += vp[b + 10] * math.sin(u)
    if vp[b + 11] != 0.0:
        di += vp[b + 11] * math.sin(v)
    if vp[b + 12] != 0.0:
        di += vp[b + 12] * math.sin(r)
    return dnu + di


@njit(cache=True)
def rates(vp, psi, u, v, r, t0, t1, t2):
    """Eq. (1) on scalars: returns (x_dot, y_dot, psi_dot, u_dot, v_dot, r_dot).

    ``psi`` is the yaw [rad], (u, v, r) the body velocity, (t0, t1, t2) the applied tau.
    """
    c = math.cos(psi)
    s = math.sin(psi)
    m11, m22, m33 = vp[0], vp[1], vp[2]
    au, av, ar = abs(u), abs(v), abs(r)
    u2, v2, r2 = u * u, v * v, r * r
    # C(nu) nu for diagonal M: [-m22 v r, m11 u r, (m22 - m11) u v], eq. (1)
    du = (t0 + m22 * v * r - _row(vp, 0, u, v, r, au, av, ar, u2, v2, r2)) / m11
    dv = (t1 - m11 * u * r - _row(vp, 1, u, v, r, au, av, ar, u2, v2, r2)) / m22
    dr = (t2 - (m22 - m11) * u * v - _row(vp, 2, u, v, r, au, av, ar, u2, v2, r2)) / m33
    return c * u - s * v, s * u + c * v, r, du, dv, dr


@njit(cache=True)
def derivatives(vp, eta, nu, tau, eta_dot, nu_dot):
    """Right-hand side of eq. (1): eta_dot = R(psi) nu, M nu_dot = tau - C nu - D nu - d.

    Writes ``eta_dot`` [m/s, m/s, rad/s] and ``nu_dot`` [m/s^2, m/s^2, rad/s^2].
    """
    k = rates(vp, eta[2], nu[0], nu[1], nu[2], tau[0], tau[1], tau[2])
    for i in range(3):
        eta_dot[i] = k[i]
        nu_dot[i] = k[3 + i]
