"""Desired trajectories eta_d(t) with analytic first and second derivatives."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

MAX_POSITION = 1e7
"""Largest |x|, |y| of a waypoint or a recorded track [m]: 10 000 km, a quarter of the
Earth's circumference, far past where a flat horizontal plane means anything; chord
lengths and the splines' squares overflow near 1e154 and 1e300."""


@dataclass(frozen=True)
class ReferenceSample:
    """A reference evaluated on a time grid; each array has shape (n, 3)."""

    eta_d: np.ndarray
    eta_d_dot: np.ndarray
    eta_d_ddot: np.ndarray
    _block: np.ndarray | None = field(default=None, repr=False, compare=False)

    @classmethod
    def from_columns(cls, n: int, columns) -> ReferenceSample:
        """Fill the loop's (n, 9) layout column by column (arrays (n,) or scalars) and view it.

        The three arrays are views of one block, which :meth:`stacked` returns without a
        copy: a reference evaluated on a long grid is written once.
        """
        block = np.empty((n, 9))
        for j, col in enumerate(columns):
            block[:, j] = col
        return cls(block[:, 0:3], block[:, 3:6], block[:, 6:9], block)

    @classmethod
    def planar(cls, pos, vel, acc, psi, psi_dot, psi_ddot) -> ReferenceSample:
        """Assemble from a planar point and a heading.

        Parameters
        ----------
        pos, vel, acc : (n, 2)
            x, y [m] and their first [m/s] and second [m/s^2] time derivatives.
        psi, psi_dot, psi_ddot : (n,)
            Heading [rad] and its derivatives [rad/s, rad/s^2].
        """
        return cls(
            np.column_stack([pos, psi]),
            np.column_stack([vel, psi_dot]),
            np.column_stack([acc, psi_ddot]),
        )

    def stacked(self) -> np.ndarray:
        """Shape (n, 9): ``[eta_d, eta_d_dot, eta_d_ddot]``, the layout of the compiled loop.

        The block itself (shared with the three arrays) for a sample made by
        :meth:`from_columns`, else a new array.
        """
        if self._block is not None:
            return self._block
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

    def check_horizon(self, duration: float) -> None:
        """Raise :class:`~auvtrack.ConfigError` when the reference is not defined on
        [0, ``duration``] s. Analytic references are defined for every t; a recorded
        track (``CsvReference``) only on the span of its data."""

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Evaluate at one time; returns three arrays of shape (3,)."""
        r = self.evaluate(np.array([float(t)]))
        return r.eta_d[0], r.eta_d_dot[0], r.eta_d_ddot[0]
