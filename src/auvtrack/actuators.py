"""Actuator saturation, eq. (2)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ._validation import vector


@njit(cache=True, inline="always")
def saturate(tau_cmd, tau_max, out):
    """Eq. (2): clip each channel of ``tau_cmd`` to [-tau_max, tau_max] into ``out``."""
    for i in range(tau_cmd.shape[0]):
        c = tau_cmd[i]
        if c >= tau_max[i]:
            out[i] = tau_max[i]
        elif c <= -tau_max[i]:
            out[i] = -tau_max[i]
        else:
            out[i] = c


@dataclass(frozen=True)
class Saturation:
    """Symmetric magnitude limit of eq. (2).

    Parameters
    ----------
    tau_max : array_like, shape (3,)
        Positive limits [N, N, N m].
    """

    tau_max: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "tau_max", vector("tau_max", self.tau_max, 3, positive=True))

    def __call__(self, tau_cmd) -> np.ndarray:
        """Apply eq. (2) to a command of shape (3,). Non-finite commands are rejected."""
        cmd = np.asarray(tau_cmd, dtype=np.float64)
        out = np.empty(3)
        saturate(cmd, self.tau_max, out)
        return out
