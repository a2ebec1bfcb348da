"""Fixed-step integration of the plant."""

from __future__ import annotations

from numba import njit

from ..vehicles.dynamics import derivatives


@njit(cache=True, inline="always")
def rk4_step(vp, eta, nu, tau, h, work):
    """Classical fourth-order Runge-Kutta step of eq. (1) with ``tau`` held (zero-order hold).

    Updates ``eta`` and ``nu`` (3,) in place; ``work`` is scratch of shape (12, 3).
    """
    k1e, k1n, k2e, k2n = work[0], work[1], work[2], work[3]
    k3e, k3n, k4e, k4n = work[4], work[5], work[6], work[7]
    te, tn = work[8], work[9]
    derivatives(vp, eta, nu, tau, k1e, k1n)
    for i in range(3):
        te[i] = eta[i] + 0.5 * h * k1e[i]
        tn[i] = nu[i] + 0.5 * h * k1n[i]
    derivatives(vp, te, tn, tau, k2e, k2n)
    for i in range(3):
        te[i] = eta[i] + 0.5 * h * k2e[i]
        tn[i] = nu[i] + 0.5 * h * k2n[i]
    derivatives(vp, te, tn, tau, k3e, k3n)
    for i in range(3):
        te[i] = eta[i] + h * k3e[i]
        tn[i] = nu[i] + h * k3n[i]
    derivatives(vp, te, tn, tau, k4e, k4n)
    for i in range(3):
        eta[i] += h / 6.0 * (k1e[i] + 2.0 * k2e[i] + 2.0 * k3e[i] + k4e[i])
        nu[i] += h / 6.0 * (k1n[i] + 2.0 * k2n[i] + 2.0 * k3n[i] + k4n[i])
