"""Concrete references: the paper's sinusoid, a circle and a straight line."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import ClassVar

import numpy as np

from .._validation import scalar
from .base import Reference, ReferenceSample


class _ScalarFields:
    """Checks, after ``__init__``, that every field of the dataclass is a finite number
    (:class:`~auvtrack.ConfigError` naming ``reference.<field>``), those in ``positive`` > 0."""

    positive: ClassVar[tuple[str, ...]] = ()

    def __post_init__(self):
        for f in fields(self):  # type: ignore[arg-type]  # every subclass is a dataclass
            scalar(f"reference.{f.name}", getattr(self, f.name), positive=f.name in self.positive)


@dataclass(frozen=True)
class SineReference(_ScalarFields, Reference):
    """x_d = speed t, y_d = amplitude sin(t / period), psi_d the tangent heading.

    With the defaults this is the paper's reference (Section 4):
    ``eta_d = [t, 4 sin(t/7), atan(4/7 cos(t/7))]`` ("artan" in the text is atan,
    the heading of the path tangent).

    Parameters
    ----------
    speed : float
        Forward speed along x [m/s], positive.
    amplitude : float
        Lateral amplitude [m].
    period : float
        Time constant of the sine [s]: y_d = amplitude sin(t / period).
    """

    speed: float = 1.0
    amplitude: float = 4.0
    period: float = 7.0
    name = "sine"
    positive = ("speed", "period")

    def evaluate(self, t) -> ReferenceSample:
        t = np.asarray(t, dtype=np.float64)
        a, w, u = self.amplitude, 1.0 / self.period, self.speed
        sn, cs = np.sin(w * t), np.cos(w * t)
        y, yd, ydd = a * sn, a * w * cs, -a * w * w * sn
        # psi_d = atan(y'/x') with x' = speed > 0; q = y'/speed and its two derivatives
        q, qd, qdd = yd / u, ydd / u, -a * w**3 * cs / u
        den = 1.0 + q * q
        psi_d = qd / den
        psi_dd = (qdd * den - 2.0 * q * qd * qd) / (den * den)
        # written straight into the loop's layout: the paper's run evaluates 90,001 times
        return ReferenceSample.from_columns(
            t.shape[0], (u * t, y, np.arctan(q), u, yd, psi_d, 0.0, ydd, psi_dd)
        )


@dataclass(frozen=True)
class CircleReference(_ScalarFields, Reference):
    """Circle of ``radius`` [m] starting at the origin heading +x, traversed at ``speed`` [m/s]."""

    radius: float = 10.0
    speed: float = 1.0
    name = "circle"
    positive = ("radius", "speed")

    def evaluate(self, t) -> ReferenceSample:
        t = np.asarray(t, dtype=np.float64)
        rad, w = self.radius, self.speed / self.radius
        s, c = np.sin(w * t), np.cos(w * t)
        eta = np.stack([rad * s, rad * (1 - c), w * t], 1)
        deta = np.stack([rad * w * c, rad * w * s, np.full_like(t, w)], 1)
        ddeta = np.stack([-rad * w * w * s, rad * w * w * c, np.zeros_like(t)], 1)
        return ReferenceSample(eta, deta, ddeta)


@dataclass(frozen=True)
class LineReference(_ScalarFields, Reference):
    """Straight line from the origin at ``heading`` [rad] with constant ``speed`` [m/s]."""

    speed: float = 1.0
    heading: float = 0.0
    name = "line"
    positive = ("speed",)

    def evaluate(self, t) -> ReferenceSample:
        t = np.asarray(t, dtype=np.float64)
        c, s = np.cos(self.heading), np.sin(self.heading)
        eta = np.stack([self.speed * c * t, self.speed * s * t, np.full_like(t, self.heading)], 1)
        deta = np.stack(
            [np.full_like(t, self.speed * c), np.full_like(t, self.speed * s), np.zeros_like(t)], 1
        )
        return ReferenceSample(eta, deta, np.zeros_like(eta))
