"""A vehicle's thrusters together: the configuration matrix B, the attainable box of eq. (2),
the parameter block of the plant kernel and the allocation of a commanded tau."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import ConfigError, vector
from .allocation import PER_THRUSTER, allocate_many
from .thruster import Thruster

__all__ = ["MAX_THRUSTERS", "ThrusterLayout"]

MAX_THRUSTERS = 16
"""The most thrusters a layout has (the allocation loops over them four times a step)."""


@dataclass(frozen=True)
class ThrusterLayout:
    """The thrusters of a vehicle, and how a commanded tau is shared among them.

    The generalised force of thruster forces f (r,) is ``tau = B f`` with the
    configuration matrix B (3 x r) whose column j is
    ``[cos alpha_j, sin alpha_j, l_x,j sin alpha_j - l_y,j cos alpha_j]`` (Fossen 2021,
    eq. 11.39). A commanded tau is allocated by the weighted pseudo-inverse with
    redistribution (:mod:`.allocation`).

    Parameters
    ----------
    thrusters : sequence of Thruster
        One or more, distinct names.
    weights : sequence of float, shape (r,), optional
        W = diag(w) of the pseudo-inverse, positive; default 1 each (least squares force);
        stored as a tuple.
    name : str
        Label in reports.
    """

    thrusters: tuple
    weights: tuple | None = None
    name: str = "thrusters"

    def __post_init__(self):
        thr = tuple(self.thrusters)
        if not thr:
            raise ConfigError("thrusters: a layout needs at least one thruster")
        if len(thr) > MAX_THRUSTERS:
            raise ConfigError(f"thrusters: at most {MAX_THRUSTERS}, got {len(thr)}")
        for t in thr:
            if not isinstance(t, Thruster):
                raise ConfigError(f"thrusters: expected Thruster entries, got {type(t).__name__}")
        names = [t.name for t in thr]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ConfigError(f"thrusters: the name {dup[0]!r} is given twice")
        w = (
            np.ones(len(thr))
            if self.weights is None
            else vector("thrusters.weights", self.weights, len(thr), positive=True)
        )
        object.__setattr__(self, "thrusters", thr)
        object.__setattr__(self, "weights", tuple(float(v) for v in w))

    @property
    def r(self) -> int:
        """Number of thrusters."""
        return len(self.thrusters)

    @property
    def ideal(self) -> bool:
        """False: a layout always stands between the command and the vehicle (allocation)."""
        return False

    @property
    def configuration(self) -> np.ndarray:
        """B (3, r): tau per newton of each thruster's force."""
        return np.array([t.column for t in self.thrusters]).T.copy()

    @property
    def lower(self) -> np.ndarray:
        """f_min (r,) [N]: minus each reverse limit."""
        return np.array([-t.reverse_limit for t in self.thrusters]) + 0.0  # no -0

    @property
    def upper(self) -> np.ndarray:
        """f_max (r,) [N]: each forward limit."""
        return np.array([t.forward_limit for t in self.thrusters])

    @property
    def rank(self) -> int:
        """Rank of B: 3 when every combination of X, Y, N can be produced (below the limits)."""
        return int(np.linalg.matrix_rank(self.configuration))

    def attainable(self) -> tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) (3,) of each channel of B f over the box f_min <= f <= f_max,
        the other channels free [N, N, N m]."""
        b = self.configuration
        lo, hi = self.lower, self.upper
        top = np.where(b > 0, b * hi, b * lo).sum(axis=1)
        bottom = np.where(b > 0, b * lo, b * hi).sum(axis=1)
        return bottom + 0.0, top + 0.0

    def tau_max(self) -> np.ndarray:
        """The symmetric box of eq. (2) per channel the layout can reach both ways:
        min(highest, -lowest) of :meth:`attainable` [N, N, N m] (0 for a channel it cannot
        actuate). Each channel alone: combined demands share the thrusters."""
        bottom, top = self.attainable()
        return np.maximum(np.minimum(top, -bottom), 0.0) + 0.0

    def unactuated(self) -> list[str]:
        """The channels ("X", "Y", "N") the layout cannot produce both ways (a zero box)."""
        return [c for c, v in zip("XYN", self.tau_max(), strict=True) if v <= 0.0]

    # --- the plant kernel's block --------------------------------------------------
    @property
    def block_size(self) -> int:
        """Entries of the parameter block: :data:`~.allocation.PER_THRUSTER` times r."""
        return PER_THRUSTER.size * self.r

    @property
    def labels(self) -> tuple[str, ...]:
        """Each thruster's name with its spaces as underscores: the channel of its series."""
        return tuple(t.name.replace(" ", "_") for t in self.thrusters)

    @property
    def state_names(self) -> tuple[str, ...]:
        """One plant state per thruster: ``n_<name>`` (shaft speed) or ``f_<name>`` (force)."""
        return tuple(
            ("n_" if t.has_curve else "f_") + label
            for t, label in zip(self.thrusters, self.labels, strict=True)
        )

    def params(self, time_step: float | None = None) -> np.ndarray:
        """The block (see :data:`~.allocation.PER_THRUSTER`) for the plant step ``time_step``.

        1/T = 0 marks a thruster without dynamics; a pure rate limiter (T = 0, R finite)
        is run as the lag T = h, as :class:`auvtrack.actuators.ActuatorDynamics` does.
        """
        r = self.r
        tc = np.array([t.time_constant for t in self.thrusters])
        rate = np.array([t.rate_limit for t in self.thrusters])
        h = 0.0 if time_step is None else float(time_step)
        # without a plant step a pure rate limiter has no lag to run as
        lagged = self.lagged & ((tc > 0) | (h > 0))
        inv_t = np.where(lagged, 1.0 / np.where(tc > 0, tc, h if h > 0 else 1.0), 0.0)
        out = np.empty(PER_THRUSTER.size * r)
        b = self.configuration
        for i in range(3):
            out[(PER_THRUSTER.at("column") + i) * r : (PER_THRUSTER.at("column") + i + 1) * r] = b[
                i
            ]
        fields = {
            "inv_weight": 1.0 / np.asarray(self.weights),
            "lower": self.lower,
            "upper": self.upper,
            "inv_time_constant": inv_t,
            "rate_limit": rate,
            "k_pos": np.array([t.k_pos for t in self.thrusters]),
            "k_neg": np.array([t.k_neg for t in self.thrusters]),
        }
        for key, values in fields.items():
            k = PER_THRUSTER.at(key)
            out[k * r : (k + 1) * r] = values
        return out

    # --- allocation and thrust, in numpy -------------------------------------------
    def allocate(self, tau) -> tuple[np.ndarray, np.ndarray]:
        """The thruster forces for commanded tau, and what they cannot produce.

        Parameters
        ----------
        tau : array_like, shape (3,) or (n, 3)
            [N, N, N m].

        Returns
        -------
        f : ndarray, shape (r,) or (n, r)
            Thruster forces [N], within their limits.
        residual : ndarray, shape (3,) or (n, 3)
            tau - B f [N, N, N m].
        """
        arr = np.asarray(tau, dtype=np.float64)
        if arr.shape[-1:] != (3,) or not np.all(np.isfinite(arr)):
            raise ConfigError(f"tau: expected finite rows of 3 values, got shape {arr.shape}")
        f, res = allocate_many(self.params(), self.r, arr.reshape(-1, 3))
        if arr.ndim == 1:
            return f[0], res[0]
        return f, res

    def forces(self, states) -> np.ndarray:
        """The forces (..., r) [N] of thruster states (..., r) (:attr:`state_names`)."""
        x = np.asarray(states, dtype=np.float64)
        out = np.empty_like(x)
        for j, t in enumerate(self.thrusters):
            if t.has_curve:
                n = x[..., j]
                out[..., j] = np.where(n >= 0, t.k_pos, t.k_neg) * n * np.abs(n)
            else:
                out[..., j] = x[..., j]
        return out

    @property
    def lagged(self) -> np.ndarray:
        """(r,) bool: True for a thruster with dynamics (a time constant or a rate limit),
        whose force is that of its state; False for one whose allocated force acts at once
        (the kernel's 1/T = 0 of :meth:`params` for any plant step)."""
        return np.array(
            [t.time_constant > 0 or np.isfinite(t.rate_limit) for t in self.thrusters], dtype=bool
        )

    def generalised(self, forces) -> np.ndarray:
        """tau = B f (..., 3) [N, N, N m] of thruster forces ``forces`` (..., r) [N] (+ 0.0:
        a channel no thruster acts on is 0, not -0)."""
        return np.asarray(forces, dtype=np.float64) @ self.configuration.T + 0.0

    def response(self, states, tau) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What the thrusters do with held saturated commands ``tau`` (n, 3) from states
        ``states`` (n, r) (:attr:`state_names`), as the plant kernel computes it.

        Returns
        -------
        commanded : ndarray, shape (n, r)
            The allocated forces f_c [N] (:meth:`allocate`).
        produced : ndarray, shape (n, r)
            The force each thruster applies [N]: that of its state (:meth:`forces`) for a
            thruster with dynamics, f_c for one without; the vehicle feels B f.
        residual : ndarray, shape (n, 3)
            tau - B f_c, what the allocation could not produce [N, N, N m].

        A row whose command is not finite (the last row of a stopped run) has NaN
        commanded forces and residual; a thruster with dynamics still has the force of
        its state there.
        """
        x = np.asarray(states, dtype=np.float64).reshape(-1, self.r)
        t = np.asarray(tau, dtype=np.float64).reshape(-1, 3)
        if x.shape[0] != t.shape[0]:
            raise ConfigError(
                f"thrusters: {x.shape[0]} rows of states against {t.shape[0]} rows of tau"
            )
        commanded = np.full((t.shape[0], self.r), np.nan)
        residual = np.full_like(t, np.nan)
        finite = np.all(np.isfinite(t), axis=1)
        if finite.any():
            commanded[finite], residual[finite] = allocate_many(self.params(), self.r, t[finite])
        produced = np.where(self.lagged, self.forces(x), commanded)
        return commanded, produced, residual

    def describe(self) -> dict:
        """The layout, JSON friendly."""
        return {
            "name": self.name,
            "weights": list(self.weights or ()),
            "thrusters": [t.describe() for t in self.thrusters],
            "tau_max": self.tau_max().tolist(),
        }
