"""Extended state observer of eq. (10) for the transformed model (7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._numerics import wrap_angle
from .._validation import vector


@njit(cache=True, inline="always")
def eso_update(xh, eta_m, u_m, beta, dt):
    """Advance the ESO state ``xh`` (9,) = [x1_hat, x2_hat, x3_hat] by one Euler step.

    eq. (10): eta_tilde = x1 - x1_hat; x1_hat' = x2_hat + b1 eta_tilde;
    x2_hat' = x3_hat + b2 eta_tilde + delta_m; x3_hat' = b3 eta_tilde.
    ``beta`` (9,) holds the diagonals of beta1, beta2, beta3; ``u_m`` is delta_m (3,)
    held over the interval. The yaw innovation is wrapped to [-pi, pi).
    """
    for i in range(3):
        e = eta_m[i] - xh[i]
        if i == 2:
            e = wrap_angle(e)
        d1 = xh[3 + i] + beta[i] * e
        d2 = xh[6 + i] + beta[3 + i] * e + u_m[i]
        d3 = beta[6 + i] * e
        xh[i] += dt * d1
        xh[3 + i] += dt * d2
        xh[6 + i] += dt * d3


def error_matrix(beta1, beta2, beta3) -> np.ndarray:
    """A(e) of eq. (12), shape (9, 9), for diagonal gains given as (3,) arrays."""
    eye = np.eye(3)
    zero = np.zeros((3, 3))
    return np.block(
        [[-np.diag(beta1), eye, zero], [-np.diag(beta2), zero, eye], [-np.diag(beta3), zero, zero]]
    )


@dataclass
class ExtendedStateObserver:
    """Third-order ESO of eq. (10), usable on its own.

    Estimates position x1 = eta, transformed velocity x2 = omega = R(psi) nu and the
    lumped unknown dynamics x3 = f(xi) of eq. (7) from position measurements and the
    intermediate input delta_m.

    Parameters
    ----------
    beta1, beta2, beta3 : array_like, shape (3,) or scalar
        Diagonals of the gain matrices [1/s, 1/s^2, 1/s^3]. Paper: 6, 8, 16.
    """

    # given as a scalar or (3,); __post_init__ stores the (3,) float array
    beta1: float | np.ndarray = 6.0
    beta2: float | np.ndarray = 8.0
    beta3: float | np.ndarray = 16.0

    def __post_init__(self):
        self.beta1 = vector("eso_beta1", self.beta1, 3, positive=True)
        self.beta2 = vector("eso_beta2", self.beta2, 3, positive=True)
        self.beta3 = vector("eso_beta3", self.beta3, 3, positive=True)
        self.state = np.zeros(9)

    @property
    def gains(self) -> np.ndarray:
        """(9,) packed diagonals, the layout of :func:`eso_update`."""
        return np.concatenate([self.beta1, self.beta2, self.beta3])

    def reset(self, eta, omega=None) -> None:
        """Start at x1_hat = eta, x2_hat = omega (or 0), x3_hat = 0."""
        self.state = np.zeros(9)
        self.state[0:3] = np.asarray(eta, dtype=np.float64)
        if omega is not None:
            self.state[3:6] = np.asarray(omega, dtype=np.float64)

    def step(self, eta_measured, delta_m, dt: float) -> np.ndarray:
        """Advance by ``dt`` [s]; returns the new state (9,)."""
        eso_update(
            self.state,
            np.asarray(eta_measured, dtype=np.float64),
            np.asarray(delta_m, dtype=np.float64),
            self.gains,
            float(dt),
        )
        return self.state

    @property
    def position(self) -> np.ndarray:
        """eta_hat = x1_hat (3,)."""
        return self.state[0:3]

    @property
    def velocity(self) -> np.ndarray:
        """omega_hat = x2_hat (3,), inertial-frame velocity."""
        return self.state[3:6]

    @property
    def disturbance(self) -> np.ndarray:
        """f_hat = x3_hat (3,), estimate of f(xi) in eq. (7)."""
        return self.state[6:9]

    def condition_eq15(self) -> bool:
        """Eq. (15): beta1 beta2 > beta3, channel by channel."""
        return bool(np.all(self.beta1 * self.beta2 > self.beta3))

    def is_hurwitz(self) -> bool:
        """Whether A(e) of eq. (12) has all eigenvalues in the open left half plane."""
        return bool(
            np.all(np.linalg.eigvals(error_matrix(self.beta1, self.beta2, self.beta3)).real < 0)
        )
