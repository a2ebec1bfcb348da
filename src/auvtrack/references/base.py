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
        return np.ascontiguousarray(np.hstack([self.eta_d, self.eta_d_dot, self.eta_d_ddot]))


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


def tangent_heading(xd, yd, xdd, ydd, xddd, yddd):
    """Heading of the path tangent psi = atan2(y', x') and its two derivatives.

    Uses the closed forms psi' = (x'y'' - y'x'') / (x'^2 + y'^2) and its derivative,
    so the reference stays analytic.
    """
    psi = np.arctan2(yd, xd)
    num = xd * ydd - yd * xdd
    den = xd * xd + yd * yd
    psi_dot = num / den
    num_dot = xd * yddd - yd * xddd
    den_dot = 2.0 * (xd * xdd + yd * ydd)
    psi_ddot = (num_dot * den - num * den_dot) / (den * den)
    return psi, psi_dot, psi_ddot
