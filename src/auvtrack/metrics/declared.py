"""Every metric declared once: its name, unit, description, how the compiled loop sums it
and how it is computed from a :class:`~auvtrack.sim.Result`.

A :class:`Metric` is one quantity, per channel (keys ``iae_x``, ``iae_y``, ``iae_psi``) or
scalar (``energy``). From :data:`DECLARED` come :func:`~.summary.summary` (each
declaration's :attr:`~Metric.compute` on a Result), :data:`UNITS` and :data:`DESCRIPTIONS`,
the in-loop accumulator's running vector and output columns
(:mod:`auvtrack.sim.accumulate` lays out :attr:`~Metric.acc` and :data:`ACCUMULATED` in
this order), the docs table (:func:`markdown_table`) and the columns tables print
(:data:`REDUCTIONS`, :data:`TABLE_COLUMNS`). A new metric is one declaration here, its
numpy function in :mod:`.series` and its lines in the accumulator's loop body.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from . import series

CHANNELS = ("x", "y", "psi")
_UNIT = {"x": "m", "y": "m", "psi": "rad"}
_FORCE_UNIT = {"x": "N", "y": "N", "psi": "N m"}
_FORCES = {"x": "surge force X", "y": "sway force Y", "psi": "yaw moment N"}


@dataclass(frozen=True)
class Context:
    """What a metric needs besides the Result: the IAE window start ``t0`` [s], the settling
    ``band`` (3,) [m, m, rad], the input limits ``tau_max`` (3,) and the controller's
    ``control_period`` [s] (0: each recorded interval is one sample)."""

    t0: float
    band: np.ndarray
    tau_max: np.ndarray
    control_period: float
    computed: dict = field(default_factory=dict, compare=False, repr=False)
    """Intermediate series shared by several metrics of one Result, computed once."""

    def once(self, key: str, compute: Callable[[], object]):
        """``compute()``, called on the first request for ``key`` and then shared: a value
        several metrics of one Result read (ise for ise and rms, the track metrics' pairs)."""
        if key not in self.computed:
            self.computed[key] = compute()
        return self.computed[key]

    def track_errors(self, res) -> np.ndarray:
        """:func:`.series.track_errors` of ``res``, computed on the first call (the six
        along- and cross-track metrics share them; 12 recomputations took 0.6 s of a
        90,001-sample run's summary)."""
        if "track" not in self.computed:
            self.computed["track"] = series.track_errors(res)
        return self.computed["track"]


@dataclass(frozen=True)
class Metric:
    """One metric.

    Parameters
    ----------
    name : str
        The key (scalar) or the stem of the keys ``{name}_x``, ``{name}_y``, ``{name}_psi``.
    unit : str
        Its unit; for a per-channel metric a template where ``{u}`` is the error's unit
        (m, rad) and ``{f}`` the input's (N, N m).
    description : str
        One line; a per-channel metric's gets ", x channel" (etc.) appended, unless it
        names the channel's input with ``{force}`` ("surge force X", ...).
    compute : callable
        ``compute(res, ctx) -> (3,) or float`` from a Result and a :class:`Context`.
    accumulated : str
        How the compiled loop sums it, for the docs (the fields of :attr:`acc`).
    acc : tuple of (str, int)
        The running-vector fields it needs (shared fields are declared by the first).
    window : str
        ``"t0"``: NaN unless the run passes ``t0`` with two samples after it; ``"run"``:
        over the whole run, NaN only for a run of fewer than two samples.
    per_channel : bool
        Three keys (x, y, psi) or one.
    """

    name: str
    unit: str
    description: str
    compute: Callable
    accumulated: str
    acc: tuple = ()
    window: str = "run"
    per_channel: bool = True

    @property
    def keys(self) -> tuple[str, ...]:
        """Its keys in a metrics row."""
        if not self.per_channel:
            return (self.name,)
        return tuple(f"{self.name}_{c}" for c in CHANNELS)

    def units(self) -> dict:
        """Unit of each key."""
        if not self.per_channel:
            return {self.name: self.unit}
        return {
            k: self.unit.format(u=_UNIT[c], f=_FORCE_UNIT[c])
            for k, c in zip(self.keys, CHANNELS, strict=True)
        }

    def descriptions(self) -> dict:
        """Description of each key."""
        if not self.per_channel:
            return {self.name: self.description}
        # a description naming the force says its channel already
        named = "{force}" in self.description
        return {
            k: self.description.format(force=_FORCES[c]) + ("" if named else f", {c} channel")
            for k, c in zip(self.keys, CHANNELS, strict=True)
        }


def _sat(res, ctx):
    return series.saturation_fraction(res, 0.0)


DECLARED = (
    Metric(
        "iae",
        "{u} s",
        "eq. (48) IAE: integral of |eta_e| from t0",
        lambda res, ctx: series.iae(res, ctx.t0),
        "trapezoid of |e| over the samples with t >= t0",
        (("iae", 3),),
        window="t0",
    ),
    Metric(
        "iae0",
        "{u} s",
        "eq. (48) IAE from t = 0 (transient included)",
        lambda res, ctx: series.iae(res, 0.0),
        "trapezoid of |e| over every sample",
        (("iae0", 3),),
    ),
    Metric(
        "ise",
        "{u}^2 s",
        "integral of eta_e^2 from t0",
        lambda res, ctx: ctx.once("ise", lambda: series.ise(res, ctx.t0)),
        "trapezoid of e^2 over the samples with t >= t0",
        (("ise", 3),),
        window="t0",
    ),
    Metric(
        "itae",
        "{u} s^2",
        "integral of t |eta_e| from t0",
        lambda res, ctx: series.itae(res, ctx.t0),
        "trapezoid of t |e| over the samples with t >= t0",
        (("itae", 3),),
        window="t0",
    ),
    Metric(
        "rms",
        "{u}",
        "root mean square of eta_e from t0",
        lambda res, ctx: series.rms(res, ctx.t0, ctx.once("ise", lambda: series.ise(res, ctx.t0))),
        "sqrt(ise / (t_last - first t >= t0))",
        (("ise", 3),),
        window="t0",
    ),
    Metric(
        "peak",
        "{u}",
        "max |eta_e| from t0",
        lambda res, ctx: series.peak(res, ctx.t0),
        "running max of |e| over the samples with t >= t0",
        (("peak", 3),),
        window="t0",
    ),
    Metric(
        "energy",
        "N^2 s",
        "control energy: integral of tau^T tau of the applied input, what the vehicle "
        "gets (the saturated command of eq. (2), the actuator states with actuator "
        "dynamics, B f of the thrusters with thrusters), from t = 0; the yaw moment's "
        "(N m)^2 added as a number",
        lambda res, ctx: series.control_energy(res, 0.0),
        "trapezoid of ||tau||^2 of the applied input over every sample",
        (("energy", 1),),
        per_channel=False,
    ),
    Metric(
        "saturated",
        "1",
        "fraction of samples where the {force} command exceeds its limit (eq. 2), from t = 0",
        _sat,
        "count of samples with |tau_cmd - tau| > 1e-9, over the samples",
        (("sat", 3),),
    ),
    Metric(
        "z_final",
        "-",
        "comprehensive error z = ||eta_e|| (Fig. 5) at the last sample, metres and radians "
        "combined",
        # the norm of the last row alone: the same sum of three squares as the last row of
        # comprehensive_error's (tests/test_metrics_summary.py)
        lambda res, ctx: float(np.linalg.norm(res.eta_e[-1:], axis=1)[0]),
        "e of the last sample",
        (("elast", 3),),
        per_channel=False,
    ),
    Metric(
        "settling_time",
        "s",
        "settling time: first time after which |eta_e| stays within the settling band "
        "([metrics] settling_band) to the end; NaN: never settled",
        lambda res, ctx: series.settling_time(res, ctx.band),
        "time of the first sample of the current run of samples within the band (NaN "
        "when the sample is outside)",
        (("band", 3), ("tin", 3)),
    ),
    Metric(
        "overshoot",
        "1",
        "overshoot: largest error of opposite sign to the initial error, relative to "
        "|e(0)|; NaN when e(0) = 0",
        lambda res, ctx: series.overshoot(res),
        "e of the first sample, running max of -sign(e(0)) e",
        (("einit", 3), ("over", 3)),
    ),
    Metric(
        "rms_settled",
        "{u}",
        "root mean square of eta_e from the settling time to the end; NaN: never settled",
        lambda res, ctx: series.settled_rms(res, ctx.band),
        "trapezoid of e^2 restarted at each entry into the band",
        (("s2in", 3),),
    ),
    Metric(
        "peak_settled",
        "{u}",
        "max |eta_e| from the settling time to the end; NaN: never settled",
        lambda res, ctx: series.settled_peak(res, ctx.band),
        "running max of |e| restarted at each entry into the band",
        (("pin", 3),),
    ),
    Metric(
        "command_peak_ratio",
        "1",
        "peak command: max over channels and time of |tau_cmd_i| / tau_max_i (1: at the limit)",
        lambda res, ctx: series.command_peak_ratio(res, ctx.tau_max),
        "running max of |tau_cmd_i| / tau_max_i over the finite commands",
        (("taumax", 3), ("cpeak", 1)),
        per_channel=False,
    ),
    Metric(
        "command_variation",
        "{f}/s",
        "chattering: total variation of the {force} command per second, sum |d tau_cmd| / duration",
        lambda res, ctx: series.command_variation(res),
        "sum of |tau_cmd - previous tau_cmd| over the finite pairs, over t_last - t_first",
        (("cprev", 3), ("cvar", 3), ("tfirst", 1)),
    ),
    Metric(
        "command_variation_t0",
        "{f}/s",
        "chattering from t0: total variation of the {force} command per second over the "
        "IAE's window (t >= t0), the initial transient left out; what tuning bounds",
        lambda res, ctx: series.command_variation(res, ctx.t0),
        "sum of |tau_cmd - previous tau_cmd| over the finite pairs with both samples at "
        "t >= t0, over t_last - first t >= t0",
        (("cvarw", 3),),
        window="t0",
    ),
    Metric(
        "command_rate_peak",
        "{f}/s",
        "peak rate of the {force} command: max |d tau_cmd / dt| between controller samples",
        lambda res, ctx: series.command_rate_peak(res, ctx.control_period),
        "running max of |tau_cmd - previous| / max(dt, control period)",
        (("tc", 1), ("crate", 3)),
    ),
    *(
        Metric(
            f"{which}_track_{stat}",
            unit,
            f"{text} of the {which}-track error from t0: eta - eta_d in the path-tangential "
            f"frame at eta_d, along the reference's velocity ({sign})",
            # along and cross come from one call (both columns), shared
            lambda res, ctx, f=fn, i=col: float(
                ctx.once(f.__name__, lambda: f(res, ctx.t0, ctx.track_errors(res)))[i]
            ),
            how,
            fields,
            window="t0",
            per_channel=False,
        )
        for which, col, sign, pre in (
            ("along", 0, "> 0 ahead of the reference", "at"),
            ("cross", 1, "> 0 left of its direction of travel", "xt"),
        )
        for stat, unit, text, fn, how, fields in (
            (
                "iae",
                "m s",
                "integral of the magnitude",
                series.track_iae,
                "trapezoid of |e| over the samples with t >= t0",
                ((f"{pre}_iae", 1), (f"{pre}_prev", 2)),
            ),
            (
                "rms",
                "m",
                "root mean square",
                series.track_rms,
                "sqrt(trapezoid of e^2 / (t_last - first t >= t0))",
                ((f"{pre}_ise", 1),),
            ),
            (
                "peak",
                "m",
                "largest magnitude",
                series.track_peak,
                "running max of |e| over the samples with t >= t0",
                ((f"{pre}_peak", 1),),
            ),
        )
    ),
)
"""Every metric, in the order of a metrics row (and of the accumulator's output)."""

ACCUMULATED = tuple(k for m in DECLARED for k in m.keys)
"""The keys the compiled loop accumulates (:data:`auvtrack.sim.accumulate.METRICS`)."""

FLAGS = (
    ("flag_diverged", 'the run did not finish: status "diverged" (or "error")'),
    (
        "flag_never_settled",
        "a channel ends outside its settling band (a settling_time_* is NaN)",
    ),
    (
        "flag_saturated",
        "a channel saturated beyond [metrics] max_saturated: the verdict's saturated rule",
    ),
)
"""Failure flags (1.0 or 0.0), from a row's other keys and the verdict's rule."""

REDUCTIONS = (
    ("iae_sum", "iae", "sum", "IAE from t0, x + y + psi (m and rad added as numbers)"),
    ("iae0_sum", "iae0", "sum", "IAE from 0, x + y + psi (m and rad added as numbers)"),
    ("saturated_max", "saturated", "max", "largest saturated fraction of the three channels"),
    (
        "command_variation_sum",
        "command_variation",
        "sum",
        "chattering of the three commands added (N/s and N m/s as numbers)",
    ),
)
"""Columns tables add to a row: (key, metric, "sum" or "max", description)."""

_RED_UNITS = {"iae_sum": "-", "iae0_sum": "-", "saturated_max": "1", "command_variation_sum": "-"}

TABLE_COLUMNS = (
    ("iae_sum", "IAE t0"),
    ("iae0_sum", "IAE 0"),
    ("energy", "energy"),
    ("command_peak_ratio", "|τ|/τmax"),
    ("command_variation_sum", "TV τ/s"),
    ("saturated_max", "sat"),
)
"""(key, short header) of the columns every table prints beside its own: IAE from t0 and
from 0, effort (energy, peak command) and chattering (command variation, saturation)."""


def reduce(row: dict) -> dict:
    """The :data:`REDUCTIONS` of a metrics row: a sum is NaN when a part is (missing or)
    NaN; a max is Python's ``max`` of the three, as campaigns have always taken it."""
    out = {}
    for key, stem, how, _ in REDUCTIONS:
        x, y, p = (_num(row.get(f"{stem}_{c}")) for c in CHANNELS)
        v = x + y + p if how == "sum" else max(x, y, p)
        out[key] = math.nan if v != v else v  # the one NaN a row read back holds
    return out


def _num(v) -> float:
    try:
        return float("nan") if v is None else float(v)
    except (TypeError, ValueError):
        return float("nan")


def _describe() -> tuple[dict, dict]:
    units = {"status": "", "t_stop": "s", "t0": "s"}
    text = {
        "status": '"ok" or "diverged"',
        "t_stop": "time the run stopped (the duration when ok)",
        "t0": "start of the windowed metrics (iae, ise, itae, rms, peak)",
    }
    for m in DECLARED:
        units.update(m.units())
        text.update(m.descriptions())
    for key, what in FLAGS:
        units[key] = "1"
        text[key] = f"failure flag, 1 or 0: {what}"
    units["verdict"] = ""
    text["verdict"] = (
        '"tracked", or why not: "diverged" or the first failure rule broken, e.g. '
        '"saturated: sway 100 % > 50 %" (saturated_*, peak_x/peak_y, z_final)'
    )
    return units, text


UNITS, DESCRIPTIONS = _describe()
"""Unit (``"m s"``, ``"rad^2 s"``, ``"1"`` for a fraction, ``"-"`` for a mixed quantity) and
one-line description of every key of :func:`~.summary.summary`, in its order."""

REDUCED_UNITS = dict(_RED_UNITS)
REDUCED_DESCRIPTIONS = {key: what for key, _, _, what in REDUCTIONS}


def markdown_table() -> str:
    """The docs table of every key: name, unit, description (docs/metrics.md)."""
    lines = ["| key | unit | description |", "|---|---|---|"]
    for key, unit in UNITS.items():
        lines.append(f"| `{key}` | {unit or '-'} | {DESCRIPTIONS[key]} |")
    for key, unit in REDUCED_UNITS.items():
        lines.append(f"| `{key}` | {unit} | {REDUCED_DESCRIPTIONS[key]} (tables) |")
    return "\n".join(lines)
