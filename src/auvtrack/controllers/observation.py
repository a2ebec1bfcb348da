"""The tracking observation of :class:`~auvtrack.envs.TrackingEnv`, without Gymnasium.

One function computes it for the environment and for a trained policy running
as a controller (:class:`~auvtrack.controllers.policy.PolicyController`), so a
policy sees in ``simulate()`` exactly what it saw while learning. It lives with the
controllers (below the environments, which re-export it from
:mod:`auvtrack.envs.observation`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["OBS_NAMES", "tracking_features", "tracking_observation"]

OBS_NAMES = ("ex_b", "ey_b", "epsi", "eu", "ev", "er", "u", "v", "r", "u_d", "v_d", "r_d")
"""Names of the 12 observation entries, in order (see :class:`TrackingEnv`)."""


def _wrap(a: float) -> float:
    """Angle [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def tracking_features(eta, nu, ref):
    """Body-frame errors: (e_b (3,), e_dot_b (3,), nu_d (3,)).

    ``e_b = [R^T (p - p_d), wrap(psi - psi_d)]``, ``e_dot_b = nu - nu_d`` and
    ``nu_d = R^T eta_d_dot`` with R = R(psi) of eq. (1); ``ref`` is (9,)
    ``[eta_d, eta_d_dot, eta_d_ddot]``.
    """
    c, s = math.cos(eta[2]), math.sin(eta[2])
    ex, ey = eta[0] - ref[0], eta[1] - ref[1]
    e_b = np.array([c * ex + s * ey, -s * ex + c * ey, _wrap(eta[2] - ref[2])])
    nu_d = np.array([c * ref[3] + s * ref[4], -s * ref[3] + c * ref[4], ref[5]])
    return e_b, np.asarray(nu, dtype=np.float64) - nu_d, nu_d


def tracking_observation(eta, nu, ref) -> np.ndarray:
    """The 12 entries of :data:`OBS_NAMES` as float32; non-finite entries become 0."""
    e_b, e_dot, nu_d = tracking_features(eta, nu, ref)
    obs = np.concatenate([e_b, e_dot, np.asarray(nu, dtype=np.float64), nu_d]).astype(np.float32)
    return np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0)
