"""``[reference]``: a discriminated union on ``kind``, and building it.

Kinds: sine (the paper's), circle, line, figure8, lawnmower, waypoints and csv; each
section mirrors the keyword arguments of its class in :mod:`auvtrack.references`, with
angles in degrees (``*_deg`` keys, radians in the library). What the schema cannot check
(a figure-eight's period against its speed, a lawnmower's spacing against its turn
radius, waypoints that turn back, a CSV file's contents, a track shorter than the run) is
checked by building the reference in :func:`resolve_reference`, before any work starts.
A relative ``path`` is relative to the config file's folder (:func:`resolve_paths`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Self

from pydantic import Field

from ..controllers.options import Option, Options
from ..options import REQUIRED
from ..references import make_reference
from .declared import Declared, declared
from .fields import _rad
from .limits import (
    MAX_COUNT,
    MAX_HEADING_DEG,
    MAX_LENGTH,
    MAX_SPEED,
    MIN_PERIOD,
    MIN_RADIUS,
    _at_least,
)

_KINDS = "sine, circle, line, figure8, lawnmower, waypoints or csv"


def _kind(name: str) -> Option:
    """The discriminator ``kind = name`` of one reference kind's section."""
    return Option("kind", name, choices=(name,), doc="reference type: " + _KINDS)


def _speed(doc: str) -> Option:
    return Option("speed", 1.0, unit="m/s", doc=doc, gt=0, le=MAX_SPEED)


def _heading(doc: str) -> Option:
    return Option("heading_deg", 0.0, unit="deg", doc=doc, ge=-MAX_HEADING_DEG, le=MAX_HEADING_DEG)


def _length_key(name: str, default: float, doc: str) -> Option:
    return Option(name, default, unit="m", doc=doc, gt=0, le=MAX_LENGTH)


def _radius(name: str, default: float, doc: str) -> Option:
    return Option(
        name,
        default,
        unit="m",
        doc=doc,
        gt=0,
        le=MAX_LENGTH,
        validators=(_at_least(MIN_RADIUS, "m"),),  # the yaw rate is speed / radius
    )


SINE = Options(
    _kind("sine"),
    _speed("forward speed along x [m/s]"),
    Option("amplitude", 4.0, unit="m", doc="lateral amplitude [m]", ge=-MAX_LENGTH, le=MAX_LENGTH),
    Option(
        "period",
        7.0,
        unit="s",
        doc="time constant of the sine [s]",
        gt=0,
        validators=(_at_least(MIN_PERIOD, "s"),),
        bounded=False,  # a longer period is a slower, gentler sine
    ),
)
"""The keys of ``[reference] kind = "sine"``, the paper's."""

CIRCLE = Options(
    _kind("circle"),
    _radius("radius", 10.0, "radius [m]"),
    _speed("speed along the circle [m/s]"),
)
"""The keys of ``[reference] kind = "circle"``."""

LINE = Options(_kind("line"), _speed("speed [m/s]"), _heading("direction of the line [deg]"))
"""The keys of ``[reference] kind = "line"``."""

LAWNMOWER = Options(
    _kind("lawnmower"),
    _length_key("line_length", 40.0, "length of each survey line [m]"),
    _length_key("spacing", 10.0, "distance between lines [m], >= 2 turn_radius"),
    _radius("turn_radius", 5.0, "radius of the turns [m]"),
    _speed("speed along the path [m/s]"),
    Option("lines", 4, doc="number of survey lines", ge=1, le=MAX_COUNT),
    Option("start", [0.0, 0.0], size=2, unit="m", doc="start of the first line [m]", bounded=False),
    _heading("direction of the first line [deg]"),
    Option(
        "side",
        "left",
        choices=("left", "right"),
        doc="side of the first line where the next lines lie",
    ),
)
"""The keys of ``[reference] kind = "lawnmower"``."""


@declared(SINE)
class SineConfig(Declared):
    """Paper reference: x_d = speed t, y_d = amplitude sin(t/period), psi_d tangent heading."""


@declared(CIRCLE)
class CircleConfig(Declared):
    """Circle from the origin heading +x."""


@declared(LINE)
class LineConfig(Declared):
    """Straight line from the origin."""


@declared(LAWNMOWER)
class LawnmowerConfig(Declared):
    """Survey lines joined by U-turns of ``turn_radius``, at constant speed."""


FIGURE_EIGHT = Options(
    _kind("figure8"),
    Option(
        "shape",
        "gerono",
        choices=("gerono", "bernoulli"),
        doc="lemniscate of Gerono or of Bernoulli",
    ),
    _length_key("size", 10.0, "half-length of the figure along its axis [m]"),
    Option(
        "period",
        None,
        kind="float",
        nullable=True,
        unit="s",
        doc="time of one figure [s]",
        gt=0,
        validators=(_at_least(MIN_PERIOD, "s"),),
        bounded=False,  # a longer period is a slower figure
    ),
    Option(
        "speed",
        None,
        kind="float",
        nullable=True,
        unit="m/s",
        doc="mean speed, perimeter / period [m/s]; give period or speed",
        gt=0,
        le=MAX_SPEED,
    ),
    Option(
        "center",
        [0.0, 0.0],
        size=2,
        unit="m",
        doc="centre, passed at t = 0 and every period/2 [m]",
        bounded=False,
    ),
    Option(
        "axis_deg",
        0.0,
        unit="deg",
        doc="direction of the long axis [deg]",
        ge=-MAX_HEADING_DEG,
        le=MAX_HEADING_DEG,
    ),
)
"""The keys of ``[reference] kind = "figure8"``."""


@declared(FIGURE_EIGHT)
class FigureEightConfig(Declared):
    """Figure-eight through ``center`` (lemniscate of Gerono or Bernoulli), heading along it.

    Give ``period`` or ``speed`` (the mean speed, perimeter / period); the resolved config
    holds both. Neither: speed 1 m/s.
    """

    def resolved(self, ref) -> Self:
        """The section with both ``period`` and ``speed``, as the built reference has them."""
        return self.model_copy(update={"period": ref.period, "speed": ref.speed})


WAYPOINTS = Options(
    _kind("waypoints"),
    Option(
        "waypoints",
        [[0.0, 0.0], [20.0, 0.0], [30.0, 10.0], [30.0, 30.0]],
        kind="points",
        size=2,
        min_count=2,  # a spline needs two; a path that turns back is refused when built
        unit="m",
        doc="[x, y] pairs [m], at least 2, passed in order",
        bounded=False,
    ),
    _speed("speed along the path [m/s]"),
)
"""The keys of ``[reference] kind = "waypoints"``."""

CSV = Options(
    _kind("csv"),
    Option(
        "path",
        REQUIRED,
        kind="str",
        doc="CSV file; relative to the config file's folder",
    ),
    Option(
        "smoothing",
        "gcv",
        names=("gcv",),
        doc='smoothing spline lam; "gcv" = by cross-validation, 0 interpolates',
        ge=0,
        bounded=False,  # any lam >= 0 is a spline (large: a straight line)
    ),
)
"""The keys of ``[reference] kind = "csv"``."""


@declared(WAYPOINTS)
class WaypointsConfig(Declared):
    """Waypoints passed in order at constant speed along a C2 spline (natural cubic)."""


@declared(CSV)
class CsvConfig(Declared):
    """A recorded track: CSV with header t, x, y, psi [rad] (or psi_deg [deg])."""


REFERENCE_KINDS: dict[str, type[Declared]] = {
    "sine": SineConfig,
    "circle": CircleConfig,
    "line": LineConfig,
    "figure8": FigureEightConfig,
    "lawnmower": LawnmowerConfig,
    "waypoints": WaypointsConfig,
    "csv": CsvConfig,
}
ReferenceConfig = Annotated[
    SineConfig
    | CircleConfig
    | LineConfig
    | FigureEightConfig
    | LawnmowerConfig
    | WaypointsConfig
    | CsvConfig,
    Field(discriminator="kind"),
]


def build_reference(rc):
    """The reference of ``[reference]`` (``*_deg`` keys converted to radians)."""
    params = {}
    for key, value in rc.model_dump(exclude={"kind"}).items():
        if key.endswith("_deg"):
            params[key.removesuffix("_deg")] = _rad(value)
        else:
            params[key] = value
    return make_reference(rc.kind, **params)


def resolve_reference(rc, duration: float):
    """Build the reference once, so every error is raised before any work starts, check it
    covers a run of ``duration`` [s], and return the section with derived values filled."""
    ref = build_reference(rc)
    ref.check_horizon(duration)
    resolved = getattr(rc, "resolved", None)
    return resolved(ref) if resolved is not None else rc


def resolve_paths(data: dict, folder) -> dict:
    """``data`` (a raw config table) with a relative ``[reference] path`` made absolute
    against ``folder``, the config file's folder, so a config works from any directory and
    its resolved copy (written elsewhere) points at the same file."""
    ref = data.get("reference")
    if (
        isinstance(ref, dict)
        and isinstance(ref.get("path"), str)
        and not os.path.isabs(os.path.expanduser(ref["path"]))
    ):
        ref = {**ref, "path": os.path.normpath(Path(folder).absolute() / ref["path"])}
        data = {**data, "reference": ref}
    return data
