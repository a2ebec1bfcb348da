"""Fixed-step integration of the plant."""

from __future__ import annotations

from numba import njit

from ..vehicles.dynamics import rates


@njit(cache=True, inline="always")
def rk4_step(vp, eta, nu, tau, h):
    """Classical fourth-order Runge-Kutta step of eq. (1) with ``tau`` held (zero-order hold).

    Updates ``eta`` and ``nu`` (3,) in place. Position does not enter eq. (1), so only
    the yaw of the intermediate stages is formed.
    """
    t0, t1, t2 = tau[0], tau[1], tau[2]
    p, u, v, r = eta[2], nu[0], nu[1], nu[2]
    k1 = rates(vp, p, u, v, r, t0, t1, t2)
    k2 = rates(vp, p + 0.5 * h * k1[2], u + 0.5 * h * k1[3], v + 0.5 * h * k1[4],
               r + 0.5 * h * k1[5], t0, t1, t2)
    k3 = rates(vp, p + 0.5 * h * k2[2], u + 0.5 * h * k2[3], v + 0.5 * h * k2[4],
               r + 0.5 * h * k2[5], t0, t1, t2)
    k4 = rates(vp, p + h * k3[2], u + h * k3[3], v + h * k3[4], r + h * k3[5], t0, t1, t2)
    w = h / 6.0
    for i in range(3):
        eta[i] += w * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        nu[i] += w * (k1[3 + i] + 2.0 * k2[3 + i] + 2.0 * k3[3 + i] + k4[3 + i])
