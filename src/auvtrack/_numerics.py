"""Small compiled helpers shared by controllers, observers and the loop.

Every helper is ``inline="always"`` and works on scalars, so a kernel that uses
it compiles to the same arithmetic as if it had written the expression itself.
``c`` and ``s`` are cos(psi) and sin(psi), computed once per sample by the caller.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def wrap_angle(a):
    """Wrap an angle [rad] to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def rotate(c, s, a0, a1):
    """Planar part of R(psi) a (eq. 1): body frame to inertial frame; returns (x, y)."""
    return c * a0 - s * a1, s * a0 + c * a1


@njit(cache=True, inline="always")
def rotate_back(c, s, a0, a1):
    """Planar part of R(psi)^T a: inertial frame to body frame; returns (X, Y)."""
    return c * a0 + s * a1, -s * a0 + c * a1


@njit(cache=True, inline="always")
def inertial_velocity(c, s, nu):
    """omega = R(psi) nu (eq. 6), the inertial velocity of the body velocity ``nu`` (3,)."""
    w0, w1 = rotate(c, s, nu[0], nu[1])
    return w0, w1, nu[2]


@njit(cache=True, inline="always")
def tracking_error(eta, ref, w0, w1, w2):
    """eq. (3): the inertial tracking error and its derivative.

    ``eta`` (3,) the measured pose, ``ref`` (9,) ``[eta_d, eta_d', eta_d'']``,
    ``(w0, w1, w2)`` the inertial velocity omega (eq. 6, R(psi) nu or an observer's
    estimate). Returns ``(e0, e1, e2, ed0, ed1, ed2)``: e = eta - eta_d with the yaw error
    wrapped (docs/design.md §2) and e' = omega - eta_d'.
    """
    return (
        eta[0] - ref[0],
        eta[1] - ref[1],
        wrap_angle(eta[2] - ref[2]),
        w0 - ref[3],
        w1 - ref[4],
        w2 - ref[5],
    )


@njit(cache=True, inline="always")
def body_to_inertial(psi, vb, out):
    """out = R(psi) vb (eq. 1); ``vb`` and ``out`` have shape (3,) and may not alias."""
    out[0], out[1], out[2] = inertial_velocity(math.cos(psi), math.sin(psi), vb)


@njit(cache=True, inline="always")
def nominal_force(m, off, c, s, a0, a1, a2):
    """diag(m[off:off + 3]) R(psi)^T a: the force that gives the inertial acceleration
    ``a`` under the model delta_m = R M^-1 delta of eq. (6), inverted (eq. 37); (X, Y, N)."""
    b0, b1 = rotate_back(c, s, a0, a1)
    return m[off] * b0, m[off + 1] * b1, m[off + 2] * a2


@njit(cache=True, inline="always")
def saturation_excess(tau, limits, off):
    """sat(tau) - tau for the limits ``limits[off:off + 3]`` (eq. 2): what the actuators
    will cut from the command ``tau`` (3,); zero in a channel that does not saturate."""
    e0 = min(max(tau[0], -limits[off]), limits[off]) - tau[0]
    e1 = min(max(tau[1], -limits[off + 1]), limits[off + 1]) - tau[1]
    e2 = min(max(tau[2], -limits[off + 2]), limits[off + 2]) - tau[2]
    return e0, e1, e2
