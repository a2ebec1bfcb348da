"""Desired trajectories eta_d(t) with analytic first and second derivatives."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ReferenceSample:
    """A reference evaluated on a time grid; each array has shape (n, 3)."""

    eta_d: np.ndarray
    eta_d_dot: np.ndarray
    eta_d_ddot: np.ndarray

    def stacked(self) -> np.ndarray:
        """Shape (n, 9): ``[eta_d, eta_d_dot, eta_d_ddot]``, the layout of the compiled loop."""
        out = np.empty((self.eta_d.shape[0], 9))
        out[:, 0:3] = self.eta_d
        out[:, 3:6] = self.eta_d_dot
        out[:, 6:9] = self.eta_d_ddot
        return out


class Reference:
    """Base class: subclasses implement :meth:`evaluate` on an array of times."""

    name = "reference"

    def evaluate(self, t) -> ReferenceSample:  # pragma: no cover - interface
        """Return eta_d, its first and second derivative at times ``t`` [s]."""
        raise NotImplementedError

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Evaluate at one time; returns three arrays of shape (3,)."""
        r = self.evaluate(np.array([float(t)]))
        return r.eta_d[0], r.eta_d_dot[0], r.eta_d_ddot[0]
