"""Compiled 3-DOF dynamics of a marine vehicle in the horizontal plane.

The model is eq. (1) of Li, Wang and Ma (2023) generalised to the 3-DOF
maneuvering model of Fossen (2021, ch. 6), SNAME notation::

    eta_dot = R(psi) nu
    M_RB nu_dot + M_A nu_r_dot + C_RB(nu) nu + C_A(nu_r) nu_r
        + D(nu_r) nu_r + d(nu_r) = tau + tau_cf(nu_r)

with nu_r = nu - nu_c the velocity relative to the water (nu_c = 0 in calm
water, then nu_r = nu and C_RB(nu) + C_A(nu) = C(nu) of the total M), and

* M = M_RB + M_A, symmetric positive definite, off-diagonals allowed;
  M_RB = [[m, 0, 0], [0, m, m x_g], [0, m x_g, I_z]] (I_z about the body origin);
* C(nu) nu of any symmetric 3 x 3 inertia block A: with a = A nu,
  C_A(nu) = [[0, 0, -a_2], [0, 0, a_1], [a_2, -a_1, 0]]; for M_RB this is the
  rigid-body C_RB(nu) nu = [-m v r - m x_g r^2, m u r, m x_g u r];
* D(nu): every entry D_ij is linear in the damping basis
  ``[1, |u|, |v|, |r|, u^2, v^2, r^2]`` (linear damping, the |.|. and .^3 terms of
  CyberShip II, the paper's d_ij);
* d(nu): the paper's bounded disturbance, linear in the basis
  ``[1, u, v, r, u^2, v^2, r^2, u^3, v^3, r^3, sin u, sin v, sin r]``;
* tau_cf: strip-theory cross-flow drag in sway and yaw (Fossen 2021, the
  ``crossFlowDrag`` of his Python Vehicle Simulator), off unless given.

The parameter vector ``vp`` packs one vehicle (see :func:`pack`), so one compiled
kernel serves every vehicle: a new vehicle is new data, not new code. Layout:

``vp[V_M:V_M + 9]``        M = M_RB + M_A, row major [kg, kg m, kg m^2]
``vp[V_MINV:V_MINV + 9]``  M^-1, row major
``vp[V_DIAG]``             1.0 when M is diagonal: then nu_dot_i = b_i / m_ii, the
                           arithmetic of eq. (1) exactly (bit for bit the paper's)
``vp[V_MA:V_MA + 9]``      M_A, row major
``vp[V_RB:V_RB + 3]``      m [kg], m x_g [kg m], I_z [kg m^2]
``vp[V_D:V_D + 63]``       damping coefficients ``Dc[i, j, b]`` (3 x 3 x 7, C order)
``vp[V_DMASK:V_DMASK + 9]`` per D_ij the bit mask of its non-zero basis coefficients
                           (bit b for basis entry b; 0 = an empty entry, skipped)
``vp[V_DIST:V_DIST + 39]`` disturbance coefficients ``dc[i, b]`` (3 x 13)
``vp[V_CF:V_CF + 4]``      cross-flow drag: k = rho T C_d dx / 2 [kg/m^2] (0 = off),
                           first strip station x_0 = -L/2 [m], strip width dx [m],
                           number of strips n (n + 1 stations)
``vp[V_DON]``              the bit mask of d's non-zero coefficients, bit 13 i + b for
                           dc[i, b] (0 = no disturbance; its rows are skipped)
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator

N_DAMPING_BASIS = 7
N_DISTURBANCE_BASIS = 13
DAMPING_BASIS = ("1", "|u|", "|v|", "|r|", "u^2", "v^2", "r^2")
DISTURBANCE_BASIS = (
    "1",
    "u",
    "v",
    "r",
    "u^2",
    "v^2",
    "r^2",
    "u^3",
    "v^3",
    "r^3",
    "sin u",
    "sin v",
    "sin r",
)
V_M = 0
V_MINV = 9
V_DIAG = 18
V_MA = 19
V_RB = 28
V_D = 31
V_DMASK = V_D + 9 * N_DAMPING_BASIS
V_DIST = V_DMASK + 9
V_CF = V_DIST + 3 * N_DISTURBANCE_BASIS
V_DON = V_CF + 4
N_VEHICLE_PARAMS = V_DON + 1


def term_masks(coefficients) -> np.ndarray:
    """Per row of ``coefficients`` (m, k), k <= 52: sum of 2^b over its non-zero entries b.

    Exact as a float64 (an integer below 2^53); the kernels skip a term whose bit is clear.
    """
    nonzero = np.asarray(coefficients) != 0.0
    return (nonzero * 2.0 ** np.arange(nonzero.shape[1])).sum(axis=1)


def pack(inertia, added_mass, rigid_body, damping, disturbance, crossflow=None) -> np.ndarray:
    """Pack one vehicle into the kernel's parameter vector (layout in the module docstring).

    Parameters
    ----------
    inertia : (3, 3)
        M = M_RB + M_A [kg, kg m, kg m^2], symmetric positive definite (checked by
        :class:`~auvtrack.vehicles.Vehicle`).
    added_mass : (3, 3)
        M_A.
    rigid_body : (3,)
        m [kg], x_g [m], I_z [kg m^2].
    damping : (3, 3, 7)
    disturbance : (3, 13)
    crossflow : (4,), optional
        k [kg/m^2], x_0 [m], dx [m], n; None or k = 0 switches the term off.
    """
    m_tot = np.asarray(inertia, dtype=np.float64).reshape(3, 3)
    vp = np.zeros(N_VEHICLE_PARAMS)
    vp[V_M : V_M + 9] = m_tot.reshape(-1)
    diagonal = bool(np.all(m_tot[~np.eye(3, dtype=bool)] == 0.0))
    # a diagonal M is inverted entry by entry so that 1/m_ii is exact, as in eq. (1)
    minv = np.diag(1.0 / np.diag(m_tot)) if diagonal else np.linalg.inv(m_tot)
    vp[V_MINV : V_MINV + 9] = minv.reshape(-1)
    vp[V_DIAG] = 1.0 if diagonal else 0.0
    vp[V_MA : V_MA + 9] = np.asarray(added_mass, dtype=np.float64).reshape(-1)
    m, x_g, i_z = (float(c) for c in rigid_body)
    vp[V_RB : V_RB + 3] = (m, m * x_g, i_z)
    dmp = np.asarray(damping, dtype=np.float64)
    vp[V_D:V_DMASK] = dmp.reshape(-1)
    vp[V_DMASK:V_DIST] = term_masks(dmp.reshape(9, N_DAMPING_BASIS))
    vp[V_DIST:V_CF] = np.asarray(disturbance, dtype=np.float64).reshape(-1)
    vp[V_DON] = term_masks(vp[V_DIST:V_CF].reshape(1, -1))[0]
    if crossflow is not None:
        vp[V_CF : V_CF + 4] = crossflow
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


@njit(cache=True, inline="always")
def coriolis_times(vp, off, u, v, r, diagonal):
    """C(nu) nu of the 3 x 3 inertia block ``vp[off:off + 9]`` (Fossen 2021, ch. 6).

    With a = A nu: C(nu) nu = [-a_2 r, a_1 r, a_2 u - a_1 v]. The yaw entry is written
    (A22 - A11) u v + A21 u^2 - A12 v^2 + (A23 u - A13 v) r. ``diagonal`` (A is diagonal)
    skips the products of the zero entries: the same numbers, the paper's
    [-m22 v r, m11 u r, (m22 - m11) u v] of eq. (1) to the last bit either way.
    """
    if diagonal:
        return -(vp[off + 4] * v * r), vp[off] * u * r, (vp[off + 4] - vp[off]) * u * v
    a1 = vp[off] * u + vp[off + 1] * v + vp[off + 2] * r
    a2 = vp[off + 3] * u + vp[off + 4] * v + vp[off + 5] * r
    c2 = (vp[off + 4] - vp[off]) * u * v + (
        vp[off + 3] * u * u - vp[off + 1] * v * v + (vp[off + 5] * u - vp[off + 2] * v) * r
    )
    return -(a2 * r), a1 * r, c2


@njit(cache=True, inline="always")
def rigid_body_coriolis_times(vp, u, v, r):
    """C_RB(nu) nu = [-m v r - m x_g r^2, m u r, m x_g u r] (Fossen 2021, ch. 6).

    The linear-velocity independent form: exactly zero when r = 0.
    """
    m, mxg = vp[V_RB], vp[V_RB + 1]
    return -(m * v + mxg * r) * r, m * u * r, mxg * u * r


@njit(cache=True, inline="always")
def hydro_row(vp, o, i, u, v, r, au, av, ar, u2, v2, r2):
    """Row i of D(nu) nu + d(nu) of eq. (1), at the velocity (u, v, r) relative to the water,
    of the vehicle packed at ``vp[o:]``.

    Each sum starts from the constant coefficient and adds the other terms in basis order,
    skipping those whose coefficient is zero (their bit in the masks of :func:`pack` is
    clear): for finite velocities the same number as the full sum, since adding the
    product 0 x changes nothing, but without its multiply-add on the chain of dependent
    additions that the RK4 stages wait for. The test is on an integer mask, not on the
    coefficient, so that the compiler keeps it a branch (always predicted: the masks are
    constant) instead of evaluating the term and selecting.
    """
    dnu = 0.0
    for j in range(3):
        m = int(vp[o + V_DMASK + i * 3 + j])
        if m == 0:
            continue
        b = o + V_D + (i * 3 + j) * N_DAMPING_BASIS
        dij = vp[b]
        if m & 2:
            dij += vp[b + 1] * au
        if m & 4:
            dij += vp[b + 2] * av
        if m & 8:
            dij += vp[b + 3] * ar
        if m & 16:
            dij += vp[b + 4] * u2
        if m & 32:
            dij += vp[b + 5] * v2
        if m & 64:
            dij += vp[b + 6] * r2
        nuj = u if j == 0 else (v if j == 1 else r)
        dnu += dij * nuj
    if vp[o + V_DON] == 0.0:  # no disturbance (a nominal model, most presets)
        return dnu
    m = (int(vp[o + V_DON]) >> (N_DISTURBANCE_BASIS * i)) & ((1 << N_DISTURBANCE_BASIS) - 1)
    if m == 0:
        return dnu
    b = o + V_DIST + i * N_DISTURBANCE_BASIS
    di = vp[b]
    if m & 2:
        di += vp[b + 1] * u
    if m & 4:
        di += vp[b + 2] * v
    if m & 8:
        di += vp[b + 3] * r
    if m & 16:
        di += vp[b + 4] * u2
    if m & 32:
        di += vp[b + 5] * v2
    if m & 64:
        di += vp[b + 6] * r2
    if m & 128:
        di += vp[b + 7] * u2 * u
    if m & 256:
        di += vp[b + 8] * v2 * v
    if m & 512:
        di += vp[b + 9] * r2 * r
    # the sine terms are rare: skip the transcendental when its coefficient is zero
    if m & 1024:
        di += vp[b + 10] * math.sin(u)
    if m & 2048:
        di += vp[b + 11] * math.sin(v)
    if m & 4096:
        di += vp[b + 12] * math.sin(r)
    return dnu + di


@njit(cache=True, inline="always")
def crossflow_drag(vp, o, v, r):
    """Strip-theory cross-flow drag (Y, N) [N, N m] at relative sway v and yaw rate r.

    Y = -k sum_i |v + x_i r| (v + x_i r), N = -k sum_i x_i |v + x_i r| (v + x_i r) over
    the n + 1 stations x_i = -L/2 + i dx, k = rho T C_d dx / 2: the quadrature of
    Fossen's ``crossFlowDrag`` (PythonVehicleSimulator, lib/gnc.py).
    """
    k = vp[o + V_CF]
    x = vp[o + V_CF + 1]
    dx = vp[o + V_CF + 2]
    n = int(vp[o + V_CF + 3])
    y_sum = 0.0
    n_sum = 0.0
    for _ in range(n + 1):
        w = v + x * r
        q = abs(w) * w
        y_sum += q
        n_sum += x * q
        x += dx
    return -k * y_sum, -k * n_sum


@njit(cache=True, inline="always")
def solve_inertia(vp, b0, b1, b2):
    """nu_dot = M^-1 b; b_i / m_ii when M is diagonal (the paper's arithmetic)."""
    if vp[V_DIAG] != 0.0:
        return b0 / vp[V_M], b1 / vp[V_M + 4], b2 / vp[V_M + 8]
    mi = V_MINV
    return (
        vp[mi] * b0 + vp[mi + 1] * b1 + vp[mi + 2] * b2,
        vp[mi + 3] * b0 + vp[mi + 4] * b1 + vp[mi + 5] * b2,
        vp[mi + 6] * b0 + vp[mi + 7] * b1 + vp[mi + 8] * b2,
    )


@njit(cache=True, inline="always")
def calm_forces(vp, o, u, v, r, t0, t1, t2):
    """b = tau - C(nu) nu - D(nu) nu - d(nu) + tau_cf(nu) in calm water (nu_r = nu), eq. (1),
    of the vehicle packed at ``vp[o:]`` (an offset, not a slice: no view per call)."""
    au, av, ar = abs(u), abs(v), abs(r)
    u2, v2, r2 = u * u, v * v, r * r
    c0, c1, c2 = coriolis_times(vp, o + V_M, u, v, r, vp[o + V_DIAG] != 0.0)
    b0 = t0 - c0 - hydro_row(vp, o, 0, u, v, r, au, av, ar, u2, v2, r2)
    b1 = t1 - c1 - hydro_row(vp, o, 1, u, v, r, au, av, ar, u2, v2, r2)
    b2 = t2 - c2 - hydro_row(vp, o, 2, u, v, r, au, av, ar, u2, v2, r2)
    if vp[o + V_CF] != 0.0:
        y_cf, n_cf = crossflow_drag(vp, o, v, r)
        b1 += y_cf
        b2 += n_cf
    return b0, b1, b2


@njit(cache=True)
def rates(vp, psi, u, v, r, t0, t1, t2):
    """Eq. (1) in calm water on scalars: returns (x_dot, y_dot, psi_dot, u_dot, v_dot, r_dot).

    ``psi`` is the yaw [rad], (u, v, r) the body velocity, (t0, t1, t2) the applied tau.
    """
    c = math.cos(psi)
    s = math.sin(psi)
    b0, b1, b2 = calm_forces(vp, 0, u, v, r, t0, t1, t2)
    du, dv, dr = solve_inertia(vp, b0, b1, b2)
    return c * u - s * v, s * u + c * v, r, du, dv, dr


# --- evaluation of single terms, for inspection and tests ----------------------


@njit(cache=True)
def damping_matrix(vp, nu, out):
    """D(nu) into ``out`` (3, 3) [kg/s, kg m/s, kg m^2/s]."""
    u, v, r = nu[0], nu[1], nu[2]
    b = (1.0, abs(u), abs(v), abs(r), u * u, v * v, r * r)
    for i in range(3):
        for j in range(3):
            acc = 0.0
            base = V_D + (i * 3 + j) * N_DAMPING_BASIS
            for k in range(N_DAMPING_BASIS):
                acc += vp[base + k] * b[k]
            out[i, j] = acc


@njit(cache=True)
def disturbance(vp, nu, out):
    """Unmodelled dynamics and disturbance d(nu) of eq. (1) into ``out`` (3,) [N, N, N m]."""
    u, v, r = nu[0], nu[1], nu[2]
    b = (
        1.0,
        u,
        v,
        r,
        u * u,
        v * v,
        r * r,
        u * u * u,
        v * v * v,
        r * r * r,
        math.sin(u),
        math.sin(v),
        math.sin(r),
    )
    for i in range(3):
        acc = 0.0
        base = V_DIST + i * N_DISTURBANCE_BASIS
        for k in range(N_DISTURBANCE_BASIS):
            acc += vp[base + k] * b[k]
        out[i] = acc


@njit(cache=True)
def coriolis_matrix(vp, off, nu, out):
    """C(nu) of the inertia block at ``vp[off:off + 9]`` into ``out`` (3, 3); skew-symmetric."""
    u, v, r = nu[0], nu[1], nu[2]
    a1 = vp[off] * u + vp[off + 1] * v + vp[off + 2] * r
    a2 = vp[off + 3] * u + vp[off + 4] * v + vp[off + 5] * r
    out[:, :] = 0.0
    out[0, 2] = -a2
    out[1, 2] = a1
    out[2, 0] = a2
    out[2, 1] = -a1


@njit(cache=True)
def crossflow_force(vp, nu, out):
    """tau_cf(nu) into ``out`` (3,) [N, N, N m]; zero when the vehicle has no cross-flow term."""
    out[0] = 0.0
    out[1] = 0.0
    out[2] = 0.0
    if vp[V_CF] != 0.0:
        out[1], out[2] = crossflow_drag(vp, 0, nu[1], nu[2])


@njit(cache=True)
def derivatives(vp, eta, nu, tau, eta_dot, nu_dot):
    """Right-hand side in calm water: eta_dot = R(psi) nu,
    M nu_dot = tau - C nu - D nu - d + tau_cf.

    Writes ``eta_dot`` [m/s, m/s, rad/s] and ``nu_dot`` [m/s^2, m/s^2, rad/s^2].
    """
    k = rates(vp, eta[2], nu[0], nu[1], nu[2], tau[0], tau[1], tau[2])
    for i in range(3):
        eta_dot[i] = k[i]
        nu_dot[i] = k[3 + i]


# --- the vehicle alone as a plant kernel (calm water), see sim.integrators ------


@njit(cache=True, inline="always")
def load_vehicle_state(x):
    """Plant-kernel load: the state [x, y, psi, u, v, r] as a tuple."""
    return (x[0], x[1], x[2], x[3], x[4], x[5])


@njit(cache=True, inline="always")
def calm_water_rates(pp, w, t, s, tau):
    """Plant-kernel rates of the vehicle in calm water: s = [eta, nu], ds = eq. (1).

    ``pp`` is the packed vehicle (:func:`pack`); ``w`` and ``t`` are not used.
    """
    return rates(pp, s[2], s[3], s[4], s[5], tau[0], tau[1], tau[2])


@njit(cache=True, inline="always")
def no_projection(pp, s):
    """Plant-kernel projection of a plant without bounded states: s unchanged."""
    return s


CALM_WATER_KERNEL = (load_vehicle_state, calm_water_rates, no_projection)
"""The plant kernel (load, rates, project) of the vehicle alone in calm water."""


@njit(cache=True, inline="always")
def current_forces(vp, u, v, r, uc, vc, t0, t1, t2):
    """b = M nu_dot in a current (Fossen 2021, §6.7 and §8.3), nu_c = [uc, vc, 0] in the body frame.

    M_RB nu_dot + M_A nu_r_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + d(nu_r)
    = tau + tau_cf(nu_r) with nu_r = nu - nu_c, so M nu_dot = b with
    b = tau - C_RB(nu) nu - C_A(nu_r) nu_r - D(nu_r) nu_r - d(nu_r) + tau_cf(nu_r)
    + M_A nu_c_dot. The current is irrotational and slowly varying: in the body frame it
    turns with the vehicle, nu_c_dot = [r v_c, -r u_c, 0] (its own rate of change is
    neglected, as in Fossen's simulators). With nu = nu_c and r = 0 every term is zero:
    the vehicle drifts with the water.
    """
    ur = u - uc
    vr = v - vc
    aur, avr, ar = abs(ur), abs(vr), abs(r)
    ur2, vr2, r2 = ur * ur, vr * vr, r * r
    g0, g1, g2 = rigid_body_coriolis_times(vp, u, v, r)
    c0, c1, c2 = coriolis_times(vp, V_MA, ur, vr, r, False)
    # M_A nu_c_dot, nu_c_dot = [r v_c, -r u_c, 0]
    ncd0 = r * vc
    ncd1 = -r * uc
    a = V_MA
    m0 = vp[a] * ncd0 + vp[a + 1] * ncd1
    m1 = vp[a + 3] * ncd0 + vp[a + 4] * ncd1
    m2 = vp[a + 6] * ncd0 + vp[a + 7] * ncd1
    b0 = t0 - g0 - c0 - hydro_row(vp, 0, 0, ur, vr, r, aur, avr, ar, ur2, vr2, r2) + m0
    b1 = t1 - g1 - c1 - hydro_row(vp, 0, 1, ur, vr, r, aur, avr, ar, ur2, vr2, r2) + m1
    b2 = t2 - g2 - c2 - hydro_row(vp, 0, 2, ur, vr, r, aur, avr, ar, ur2, vr2, r2) + m2
    if vp[V_CF] != 0.0:
        y_cf, n_cf = crossflow_drag(vp, 0, vr, r)
        b1 += y_cf
        b2 += n_cf
    return b0, b1, b2
