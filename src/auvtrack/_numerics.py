"""Small compiled helpers shared by controllers, observers and the loop."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def wrap_angle(a):
    """Wrap an angle [rad] to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def body_to_inertial(psi, vb, out):
    """out = R(psi) vb (eq. 1); ``vb`` and ``out`` have shape (3,) and may not alias."""
    c = math.cos(psi)
    s = math.sin(psi)
    out[0] = c * vb[0] - s * vb[1]
    out[1] = s * vb[0] + c * vb[1]
    out[2] = vb[2]
