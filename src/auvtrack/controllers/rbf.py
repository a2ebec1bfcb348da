"""Gaussian radial basis functions, the phi(s) of eqs. (24), (28), (29)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._validation import ConfigError, scalar


@njit(cache=True, inline="always")
def rbf_eval(z, centres, width, phi, grad):
    """phi_j = exp(-||z - c_j 1||^2 / width^2) and its gradient.

    ``z`` (n,), ``centres`` (N,) scalar offsets c_j (the centre is c_j [1, ..., 1]),
    writes ``phi`` (N,) and ``grad`` (n, N) = d phi^T / d z, column j the gradient of phi_j.
    """
    n = z.shape[0]
    w2 = width * width
    for j in range(centres.shape[0]):
        d2 = 0.0
        for i in range(n):
            d = z[i] - centres[j]
            d2 += d * d
        pj = math.exp(-d2 / w2)
        phi[j] = pj
        for i in range(n):
            grad[i, j] = -2.0 * (z[i] - centres[j]) / w2 * pj


@dataclass(frozen=True)
class GaussianBasis:
    """``size`` Gaussian RBFs with centres c_j [1, ..., 1], c_j evenly spaced on [low, high].

    The paper gives only the number of neurons (12); the centres and width are
    this library's default (docs/design.md §3).
    """

    size: int = 12
    low: float = -6.0
    high: float = 6.0
    width: float = 2.0

    def __post_init__(self):
        if (
            isinstance(self.size, bool)
            or not isinstance(self.size, (int, np.integer))
            or self.size < 1
        ):
            raise ConfigError(f"n_neurons: expected a positive integer, got {self.size!r}")
        lo = scalar("rbf_low", self.low)
        hi = scalar("rbf_high", self.high)
        scalar("rbf_width", self.width, positive=True)
        if self.size > 1 and hi <= lo:
            raise ConfigError(f"rbf_high: must exceed rbf_low ({lo}), got {hi}")

    @property
    def centres(self) -> np.ndarray:
        """(size,) scalar centre offsets."""
        if self.size == 1:
            return np.array([(self.low + self.high) / 2.0])
        return np.linspace(self.low, self.high, self.size)

    def __call__(self, z) -> tuple[np.ndarray, np.ndarray]:
        """Evaluate at ``z`` (n,): returns phi (N,) and d phi^T / d z (n, N)."""
        z = np.asarray(z, dtype=np.float64)
        phi = np.empty(self.size)
        grad = np.empty((z.shape[0], self.size))
        rbf_eval(z, self.centres, float(self.width), phi, grad)
        return phi, grad
