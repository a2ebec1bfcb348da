"""Waypoints passed at constant speed along a C2 cubic spline parametrised by arc length.

Why a spline and not a reference model. Fossen (2021, section 12) generates smooth
references by passing a piecewise-linear path through a third-order low-pass
reference model. That output lags behind and cuts the corners, so it does not pass
the waypoints, and its speed dips at every corner. A natural cubic spline through the
waypoints passes each of them exactly; it is C2, so the curvature, and with it the
acceleration and the yaw rate r_d of the reference, are continuous; and once it is
re-parametrised by arc length the speed is exactly the one asked for, everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import ConfigError, scalar
from . import _heading
from .base import MAX_POSITION, Reference, ReferenceSample

_SUB = 16  # first try: sub-intervals per spline piece in the arc-length table
_MAX_SUB = 1024  # refine the table up to this many until u(s) meets _TABLE_TOL
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)  # Gauss-Legendre nodes on [-1, 1]
_NEWTON = 30  # at most this many Newton steps (quadratic convergence: 3-4 suffice)
_ANCHORS = 256  # heading anchors per spline piece
_TOL = 1e-13  # Newton: stop when every miss is below _TOL * path length [m]
_TABLE_TOL = 1e-10  # largest position error [m] per metre of path of the u(s) table
_MIN_RATE = 1e-2  # smallest |dp/du| accepted (|dp/du| ~ 1 for a chord-length spline)
# Smallest chord between consecutive waypoints, as a fraction of the path length: the
# knots are cumulative chord lengths, and a chord near the float spacing of the total
# (1e-9 m after 1e9 m) makes two knots equal and the spline undefined.
_MIN_CHORD = 1e-9


def _waypoint_array(value) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(
            f"reference.waypoints: expected a list of [x, y] pairs, got {value!r}"
        ) from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ConfigError(
            f"reference.waypoints: expected a list of [x, y] pairs, got shape {arr.shape}"
        )
    if arr.shape[0] < 2:
        raise ConfigError(f"reference.waypoints: expected at least 2 waypoints, got {arr.shape[0]}")
    bad = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))
    if bad.size:
        raise ConfigError(
            f"reference.waypoints[{bad[0]}]: must be finite, got {arr[bad[0]].tolist()}"
        )
    far = np.flatnonzero(np.any(np.abs(arr) > MAX_POSITION, axis=1))
    if far.size:
        raise ConfigError(
            f"reference.waypoints[{far[0]}]: coordinates at most {MAX_POSITION:g} m, got "
            f"{arr[far[0]].tolist()}"
        )
    chord = np.hypot(*np.diff(arr, axis=0).T)
    same = np.flatnonzero(chord == 0.0)
    if same.size:
        k = int(same[0]) + 1
        raise ConfigError(
            f"reference.waypoints[{k}]: repeats waypoint {k - 1} "
            f"{arr[k].tolist()}; consecutive waypoints must differ"
        )
    length = float(chord.sum())
    close = np.flatnonzero(chord < _MIN_CHORD * length)
    if close.size:
        k = int(close[0]) + 1
        raise ConfigError(
            f"reference.waypoints[{k}]: {chord[k - 1]:.3g} m from waypoint {k - 1}, too "
            f"close on a path of {length:.3g} m (consecutive waypoints at least "
            f"{_MIN_CHORD:g} of the path length apart)"
        )
    return arr


@dataclass(frozen=True)
class WaypointReference(Reference):
    """Pass ``waypoints`` in order at constant ``speed``; heading along the path.

    The path is the natural cubic spline p(u) through the waypoints (scipy
    ``CubicSpline``, ``bc_type="natural"``) with knots at the cumulative chord lengths
    u_k. Its arc length s(u) is tabulated by Gauss-Legendre quadrature, and the
    reference at time t is the point at arc length s = speed t. u(s) is one quintic per
    table interval, matched to u, du/ds = 1/|p_u| and d2u/ds2 at both ends; the table is
    refined until, checked against Newton's method on s(u) = s, the point it gives is
    within 1e-10 m per metre of path. With u' = speed / |p_u| and
    u'' = -speed^2 (p_u . p_uu) / |p_u|^4:

        eta_d' = [p_u u', psi_d'],  p'' = p_uu u'^2 + p_u u'',
        psi_d = atan2(p_u), psi_d' = speed kappa, psi_d'' = speed kappa_u u',

    with kappa = (x_u y_uu - y_u x_uu) / |p_u|^3 the curvature. The speed is exactly
    ``speed`` for every t. The first waypoint is passed at t = 0, the k-th at
    :attr:`waypoint_times` [k]. Before t = 0 and after the last waypoint the reference
    runs straight along the end tangent at the same speed; "natural" means zero
    curvature at both ends, so this extension keeps position, velocity, acceleration
    and r_d continuous.

    **Joints.** p is C2, so eta_d, eta_d' and the acceleration are continuous
    everywhere; the spline's third derivative is piecewise constant, so psi_d'' jumps
    (finitely) at the interior waypoints and at the two ends.

    Parameters
    ----------
    waypoints : (n, 2)
        [x, y] [m], n >= 2, each coordinate at most 1e7 m in magnitude, consecutive
        waypoints at least 1e-9 of the path length apart.
    speed : float
        Speed along the path [m/s], positive.

    Raises
    ------
    ConfigError
        Too few, too far, repeated or too close waypoints, or waypoints that make the
        spline stop and turn back (a reversal: |dp/du| below 0.01).
    """

    waypoints: tuple = ((0.0, 0.0), (20.0, 0.0), (30.0, 10.0), (30.0, 30.0))
    speed: float = 1.0
    name = "waypoints"
    # built by __post_init__: the spline (knots, coefficients), heading anchors and the
    # arc-length table of _table (subdivisions, breaks u_j, arc lengths s_j, quintics)
    _knots: np.ndarray = field(init=False, repr=False, compare=False)
    _coef: np.ndarray = field(init=False, repr=False, compare=False)
    _anchor_u: np.ndarray = field(init=False, repr=False, compare=False)
    _anchor_psi: np.ndarray = field(init=False, repr=False, compare=False)
    _sub: int = field(init=False, repr=False, compare=False)
    _breaks: np.ndarray = field(init=False, repr=False, compare=False)
    _arc: np.ndarray = field(init=False, repr=False, compare=False)
    _u_poly: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        arr = _waypoint_array(self.waypoints)
        scalar("reference.speed", self.speed, positive=True)
        object.__setattr__(self, "waypoints", tuple(tuple(map(float, p)) for p in arr))
        knots = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(arr, axis=0).T))])
        # deferred: scipy.interpolate costs every process ~0.4 s at import
        from scipy.interpolate import CubicSpline

        spline = CubicSpline(knots, arr, bc_type="natural", axis=0)
        # dense sample: reversal check and heading anchors
        u = np.concatenate(
            [
                np.linspace(a, b, _ANCHORS, endpoint=False)
                for a, b in zip(knots[:-1], knots[1:], strict=True)
            ]
            + [knots[-1:]]
        )
        d = spline(u, 1)
        rate = np.hypot(d[:, 0], d[:, 1])
        if rate.min() < _MIN_RATE:
            k = int(np.searchsorted(knots, u[np.argmin(rate)]))
            raise ConfigError(
                f"reference.waypoints: the path reverses near waypoint "
                f"{min(k, len(knots) - 1)}; add a waypoint to turn more gently"
            )
        try:
            psi_anchor = _heading.anchors(np.arctan2(d[:, 1], d[:, 0]))
        except ValueError as exc:
            k = int(np.searchsorted(knots, u[exc.args[0]]))
            raise ConfigError(
                f"reference.waypoints: the path turns too sharply near waypoint "
                f"{min(k, len(knots) - 1)}; add a waypoint to turn more gently"
            ) from None
        for key, value in (
            ("_knots", knots),
            ("_coef", spline.c),
            ("_anchor_u", u),
            ("_anchor_psi", psi_anchor),
        ):
            object.__setattr__(self, key, value)
        sub = _SUB
        while True:
            table = self._table(sub)
            if table is not None or sub >= _MAX_SUB:
                break
            sub *= 2
        if table is None:  # pragma: no cover - |p_u| >= _MIN_RATE keeps u(s) smooth enough
            raise ConfigError("reference.waypoints: cannot tabulate the arc length of this path")
        for key, value in zip(("_sub", "_breaks", "_arc", "_u_poly"), table, strict=True):
            object.__setattr__(self, key, value)

    def _table(self, sub: int):
        """u(s) as one quintic per table interval, Hermite-matched to u, du/ds and d2u/ds2 at
        both ends, so that evaluating the reference needs no root finding.

        Returns (sub, breaks u_j, arc lengths s_j, coefficients (m, 6) in x = (s - s_j) /
        (s_{j+1} - s_j)), or None when, at three interior points of every interval, the
        quintic misses the Newton solution of s(u) = s by more than _TABLE_TOL per metre.
        """
        knots = self._knots
        breaks = np.concatenate(
            [
                np.linspace(a, b, sub, endpoint=False)
                for a, b in zip(knots[:-1], knots[1:], strict=True)
            ]
            + [knots[-1:]]
        )
        idx = np.arange(breaks.size - 1)
        arc = np.concatenate(
            [[0.0], np.cumsum(self._arc_integral(idx // sub, breaks[:-1], breaks[1:]))]
        )
        piece = np.append(idx // sub, knots.size - 2)  # the last break ends the last piece
        p1, p2 = self._local(piece, breaks, 1, 2)
        rate2 = p1[:, 0] ** 2 + p1[:, 1] ** 2
        du = 1.0 / np.sqrt(rate2)  # du/ds
        ddu = -(p1[:, 0] * p2[:, 0] + p1[:, 1] * p2[:, 1]) / (rate2 * rate2)  # d2u/ds2
        h = np.diff(arc)
        u0, d0, e0 = breaks[:-1], h * du[:-1], h * h * ddu[:-1]
        big_a = breaks[1:] - u0 - d0 - 0.5 * e0
        big_b = h * du[1:] - d0 - e0
        big_c = h * h * ddu[1:] - e0
        poly = np.column_stack(
            [
                u0,
                d0,
                0.5 * e0,
                10 * big_a - 4 * big_b + 0.5 * big_c,
                -15 * big_a + 7 * big_b - big_c,
                6 * big_a - 3 * big_b + 0.5 * big_c,
            ]
        )
        table = (sub, breaks, arc, poly)
        probe = (arc[:-1, None] + h[:, None] * np.array([0.25, 0.5, 0.75])).ravel()
        j = np.repeat(idx, 3)
        exact = self._newton(probe, j, idx[j] // sub, breaks, arc)
        miss = np.abs(self._horner(poly, j, (probe - arc[j]) / h[j]) - exact) * np.sqrt(rate2[j])
        return table if miss.max() <= _TABLE_TOL * max(arc[-1], 1.0) else None

    @staticmethod
    def _horner(poly, j, x):
        """The quintics of table intervals j at local x in [0, 1]."""
        a = poly[j]
        out = a[:, 5]
        for k in (4, 3, 2, 1, 0):
            out = a[:, k] + x * out
        return out

    def _newton(self, s, j, piece, breaks, arc):
        """u with s(u) = s in table interval j, by Newton's method from a linear guess."""
        lo, hi = breaks[j], breaks[j + 1]
        u = lo + (s - arc[j]) / (arc[j + 1] - arc[j]) * (hi - lo)
        tol = _TOL * max(arc[-1], 1.0)
        for _ in range(_NEWTON):
            miss = arc[j] + self._arc_integral(piece, lo, u) - s
            if not np.any(np.abs(miss) > tol):
                break
            d = self._local(piece, u, 1)[0]
            u = np.clip(u - miss / np.hypot(d[:, 0], d[:, 1]), lo, hi)
        return u

    def _local(self, piece: np.ndarray, u: np.ndarray, first: int = 0, last: int | None = None):
        """Derivatives ``first`` ... ``last`` (default ``first``) of p at u, each shaped like
        u plus a trailing axis of 2, on the given spline pieces (Horner on the local cubic
        c0 x^3 + c1 x^2 + c2 x + c3, x = u - u_k: cheaper than locating u again)."""
        c = self._coef[:, piece]
        if u.ndim == 2:
            c = c[:, :, None, :]
        x = (u - self._knots[piece].reshape(piece.shape + (1,) * (u.ndim - 1)))[..., None]
        c0, c1, c2, c3 = c
        orders = {
            0: lambda: ((c0 * x + c1) * x + c2) * x + c3,
            1: lambda: (3 * c0 * x + 2 * c1) * x + c2,
            2: lambda: 6 * c0 * x + 2 * c1,
            3: lambda: np.broadcast_to(6 * c0, np.broadcast_shapes(c0.shape, x.shape)),
        }
        return [orders[k]() for k in range(first, (first if last is None else last) + 1)]

    def _arc_integral(self, piece, a, b):
        """Integral of |p_u| from a to b (arrays on the given pieces), Gauss-Legendre."""
        half = 0.5 * (b - a)
        nodes = (0.5 * (a + b))[:, None] + half[:, None] * _GL_X[None, :]
        d = self._local(piece, nodes, 1)[0]
        return half * (np.hypot(d[..., 0], d[..., 1]) @ _GL_W)

    @property
    def path_length(self) -> float:
        """Arc length from the first to the last waypoint [m]."""
        return float(self._arc[-1])

    @property
    def waypoint_times(self) -> np.ndarray:
        """Time the reference passes each waypoint [s], shape (n,)."""
        return np.interp(self._knots, self._breaks, self._arc) / self.speed

    def _parameter(self, s: np.ndarray):
        """Spline parameter u at arc lengths s, 0 <= s <= path_length, and its piece."""
        arc = self._arc
        j = np.clip(np.searchsorted(arc, s, side="right") - 1, 0, len(arc) - 2)
        u = self._horner(self._u_poly, j, (s - arc[j]) / (arc[j + 1] - arc[j]))
        return np.clip(u, self._breaks[j], self._breaks[j + 1]), j // self._sub

    def evaluate(self, t) -> ReferenceSample:
        t = np.asarray(t, dtype=np.float64)
        v = self.speed
        s = v * t
        length = self.path_length
        u, piece = self._parameter(np.clip(s, 0.0, length))
        p0, p1, p2, p3 = self._local(piece, u, 0, 3)
        rate2 = p1[:, 0] ** 2 + p1[:, 1] ** 2
        rate = np.sqrt(rate2)
        u_dot = v / rate
        dot12 = p1[:, 0] * p2[:, 0] + p1[:, 1] * p2[:, 1]
        u_ddot = -v * v * dot12 / (rate2 * rate2)
        cross12 = p1[:, 0] * p2[:, 1] - p1[:, 1] * p2[:, 0]
        cross13 = p1[:, 0] * p3[:, 1] - p1[:, 1] * p3[:, 0]
        kappa = cross12 / (rate2 * rate)
        kappa_u = cross13 / (rate2 * rate) - 3.0 * cross12 * dot12 / (rate2 * rate2 * rate)
        vel = p1 * u_dot[:, None]
        acc = p2 * (u_dot * u_dot)[:, None] + p1 * u_ddot[:, None]
        near = np.interp(u, self._anchor_u, self._anchor_psi)
        psi = _heading.branch(np.arctan2(p1[:, 1], p1[:, 0]), near)
        psi_dot, psi_ddot = v * kappa, v * kappa_u * u_dot
        # beyond the ends: straight along the end tangent (curvature 0 there, "natural")
        out = (s < 0.0) | (s > length)
        if np.any(out):
            beyond = np.where(s < 0.0, s, s - length)[out]
            p0[out] = p0[out] + beyond[:, None] * (vel[out] / v)
            acc[out] = 0.0
            psi_dot[out] = 0.0
            psi_ddot[out] = 0.0
        return ReferenceSample.planar(p0, vel, acc, psi, psi_dot, psi_ddot)
