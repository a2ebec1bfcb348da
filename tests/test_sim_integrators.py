"""The RK4 step of the plant converges with order four on a problem with a known solution."""

import numpy as np

from auvtrack.sim.integrators import rk4_step
from auvtrack.vehicles import Vehicle

M = np.array([20.0, 25.0, 3.0])
D = np.array([2.0, 4.0, 1.5])
U0, R0 = 1.2, 0.3


def _vehicle():
    damping = np.zeros((3, 3, 7))
    for i in range(3):
        damping[i, i, 0] = D[i]
    return Vehicle(mass=M, damping=damping, disturbance=np.zeros((3, 13)), tau_max=[1e3] * 3)


def _final_error(h, T=4.0):
    veh = _vehicle()
    # tau holds u = U0, v = 0, r = R0: surge balances damping, sway balances C(nu) nu
    tau = np.array([D[0] * U0, M[0] * U0 * R0, D[2] * R0])
    eta = np.zeros(3)
    nu = np.array([U0, 0.0, R0])
    for _ in range(int(round(T / h))):
        rk4_step(veh.params, eta, nu, tau, h)
    exact = np.array([U0 / R0 * np.sin(R0 * T), U0 / R0 * (1 - np.cos(R0 * T)), R0 * T])
    return np.abs(eta - exact).max()


def test_rk4_is_fourth_order():
    errors = [_final_error(h) for h in (0.4, 0.2, 0.1)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 1e-5
    np.testing.assert_allclose(orders, 4.0, atol=0.15)


def test_exponential_surge_decay():
    veh = _vehicle()
    eta, nu = np.zeros(3), np.array([2.0, 0.0, 0.0])
    h, T = 0.01, 5.0
    for _ in range(int(T / h)):
        rk4_step(veh.params, eta, nu, np.zeros(3), h)
    k = D[0] / M[0]
    assert nu[0] == np.float64(nu[0])
    np.testing.assert_allclose(nu[0], 2.0 * np.exp(-k * T), rtol=1e-9)
    np.testing.assert_allclose(eta[0], 2.0 / k * (1 - np.exp(-k * T)), rtol=1e-9)
