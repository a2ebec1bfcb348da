"""A vehicle: parameters (data) plus the dynamics of eq. (1)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import ConfigError, vector
from . import dynamics as _dyn


@dataclass(frozen=True)
class Vehicle:
    """3-DOF marine vehicle in the horizontal plane, eq. (1) of Li, Wang and Ma (2023).

    ``M nu_dot + C(nu) nu + D(nu) nu + d(nu) = tau`` and ``eta_dot = R(psi) nu``
    with diagonal inertia M, the Coriolis matrix of the paper, damping entries
    that are linear in a fixed velocity basis and a disturbance d(nu) linear in
    another (see :mod:`auvtrack.vehicles.dynamics`).

    Parameters
    ----------
    mass : array_like, shape (3,)
        m11 [kg], m22 [kg], m33 [kg m^2].
    damping : array_like, shape (3, 3, 7)
        Coefficients of D(nu) over ``[1, |u|, |v|, |r|, u^2, v^2, r^2]``.
    disturbance : array_like, shape (3, 13)
        Coefficients of d(nu) over
        ``[1, u, v, r, u^2, v^2, r^2, u^3, v^3, r^3, sin u, sin v, sin r]``.
    tau_max : array_like, shape (3,)
        Actuator limits of eq. (2): surge force [N], sway force [N], yaw moment [N m].
    name : str
        Label used in reports.
    """

    mass: np.ndarray
    damping: np.ndarray
    disturbance: np.ndarray
    tau_max: np.ndarray
    name: str = "vehicle"
    params: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        mass = vector("vehicle.mass", self.mass, 3, positive=True)
        damping = np.asarray(self.damping, dtype=np.float64)
        if damping.shape != (3, 3, _dyn.N_DAMPING_BASIS):
            raise ConfigError(f"vehicle.damping: expected shape (3, 3, 7), got {damping.shape}")
        disturbance = np.asarray(self.disturbance, dtype=np.float64)
        if disturbance.shape != (3, _dyn.N_DISTURBANCE_BASIS):
            raise ConfigError(
                f"vehicle.disturbance: expected shape (3, 13), got {disturbance.shape}")
        for label, arr in (("vehicle.damping", damping), ("vehicle.disturbance", disturbance)):
            if not np.all(np.isfinite(arr)):
                raise ConfigError(f"{label}: values must be finite")
        tau_max = vector("vehicle.tau_max", self.tau_max, 3, positive=True)
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "damping", damping.copy())
        object.__setattr__(self, "disturbance", disturbance.copy())
        object.__setattr__(self, "tau_max", tau_max)
        object.__setattr__(self, "params", _dyn.pack(mass, damping, disturbance))

    # --- matrices of eq. (1), for inspection and tests -------------------
    def mass_matrix(self) -> np.ndarray:
        """M of eq. (1), shape (3, 3)."""
        return np.diag(self.mass)

    def coriolis(self, nu) -> np.ndarray:
        """C(nu) of eq. (1), shape (3, 3)."""
        out = np.empty((3, 3))
        _dyn.coriolis_matrix(self.params, np.asarray(nu, dtype=np.float64), out)
        return out

    def damping_matrix(self, nu) -> np.ndarray:
        """D(nu) of eq. (1), shape (3, 3)."""
        out = np.empty((3, 3))
        _dyn.damping_matrix(self.params, np.asarray(nu, dtype=np.float64), out)
        return out

    def disturbance_force(self, nu) -> np.ndarray:
        """d(nu) of eq. (1), shape (3,) [N, N, N m]."""
        out = np.empty(3)
        _dyn.disturbance(self.params, np.asarray(nu, dtype=np.float64), out)
        return out

    @staticmethod
    def rotation(psi: float) -> np.ndarray:
        """R(psi) of eq. (1), shape (3, 3)."""
        out = np.empty((3, 3))
        _dyn.rotation(float(psi), out)
        return out

    def derivatives(self, eta, nu, tau) -> tuple[np.ndarray, np.ndarray]:
        """Right-hand side of eq. (1).

        Parameters
        ----------
        eta : array_like, shape (3,)
            ``[x, y, psi]`` [m, m, rad], inertial frame.
        nu : array_like, shape (3,)
            ``[u, v, r]`` [m/s, m/s, rad/s], body frame.
        tau : array_like, shape (3,)
            Applied force and moment [N, N, N m] (already saturated).

        Returns
        -------
        eta_dot, nu_dot : ndarray, shape (3,)
            With the disturbance d(nu) included.
        """
        eta_dot = np.empty(3)
        nu_dot = np.empty(3)
        _dyn.derivatives(self.params, np.asarray(eta, dtype=np.float64),
                         np.asarray(nu, dtype=np.float64),
                         np.asarray(tau, dtype=np.float64), eta_dot, nu_dot)
        return eta_dot, nu_dot
