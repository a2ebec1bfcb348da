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
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field

from ..references import make_reference
from .fields import Vec2, _rad, _Section
from .limits import Amplitude, Count, HeadingDeg, Length, Period, Radius, Speed

_KINDS = "sine, circle, line, figure8, lawnmower, waypoints or csv"


class SineConfig(_Section):
    """Paper reference: x_d = speed t, y_d = amplitude sin(t/period), psi_d tangent heading."""

    kind: Literal["sine"] = Field("sine", description="reference type: " + _KINDS)
    speed: Speed = Field(1.0, description="forward speed along x [m/s]")
    amplitude: Amplitude = Field(4.0, description="lateral amplitude [m]")
    period: Period = Field(7.0, description="time constant of the sine [s]")


class CircleConfig(_Section):
    """Circle from the origin heading +x."""

    kind: Literal["circle"] = Field("circle", description="reference type: " + _KINDS)
    radius: Radius = Field(10.0, description="radius [m]")
    speed: Speed = Field(1.0, description="speed along the circle [m/s]")


class LineConfig(_Section):
    """Straight line from the origin."""

    kind: Literal["line"] = Field("line", description="reference type: " + _KINDS)
    speed: Speed = Field(1.0, description="speed [m/s]")
    heading_deg: HeadingDeg = Field(0.0, description="direction of the line [deg]")


class FigureEightConfig(_Section):
    """Figure-eight through ``center`` (lemniscate of Gerono or Bernoulli), heading along it.

    Give ``period`` or ``speed`` (the mean speed, perimeter / period); the resolved config
    holds both. Neither: speed 1 m/s.
    """

    kind: Literal["figure8"] = Field("figure8", description="reference type: " + _KINDS)
    shape: Literal["gerono", "bernoulli"] = Field(
        "gerono", description="lemniscate of Gerono or of Bernoulli"
    )
    size: Length = Field(10.0, description="half-length of the figure along its axis [m]")
    period: Period | None = Field(None, description="time of one figure [s]")
    speed: Speed | None = Field(
        None, description="mean speed, perimeter / period [m/s]; give period or speed"
    )
    center: Vec2 = Field([0.0, 0.0], description="centre, passed at t = 0 and every period/2 [m]")
    axis_deg: HeadingDeg = Field(0.0, description="direction of the long axis [deg]")

    def resolved(self, ref) -> FigureEightConfig:
        return self.model_copy(update={"period": ref.period, "speed": ref.speed})


class LawnmowerConfig(_Section):
    """Survey lines joined by U-turns of ``turn_radius``, at constant speed."""

    kind: Literal["lawnmower"] = Field("lawnmower", description="reference type: " + _KINDS)
    line_length: Length = Field(40.0, description="length of each survey line [m]")
    spacing: Length = Field(10.0, description="distance between lines [m], >= 2 turn_radius")
    turn_radius: Radius = Field(5.0, description="radius of the turns [m]")
    speed: Speed = Field(1.0, description="speed along the path [m/s]")
    lines: Count = Field(4, description="number of survey lines")
    start: Vec2 = Field([0.0, 0.0], description="start of the first line [m]")
    heading_deg: HeadingDeg = Field(0.0, description="direction of the first line [deg]")
    side: Literal["left", "right"] = Field(
        "left", description="side of the first line where the next lines lie"
    )


class WaypointsConfig(_Section):
    """Waypoints passed in order at constant speed along a C2 spline (natural cubic)."""

    kind: Literal["waypoints"] = Field("waypoints", description="reference type: " + _KINDS)
    waypoints: list[Vec2] = Field(
        [[0.0, 0.0], [20.0, 0.0], [30.0, 10.0], [30.0, 30.0]],
        description="[x, y] pairs [m], at least 2, passed in order",
    )
    speed: Speed = Field(1.0, description="speed along the path [m/s]")


def _smoothing(value):
    ok = (
        value == "gcv"
        if isinstance(value, str)
        else (isinstance(value, (int, float)) and not isinstance(value, bool) and value >= 0)
    )
    if not ok:
        raise ValueError(f'expected "gcv" or a number >= 0, got {value!r}')
    return value if isinstance(value, str) else float(value)


class CsvConfig(_Section):
    """A recorded track: CSV with header t, x, y, psi [rad] (or psi_deg [deg])."""

    kind: Literal["csv"] = Field("csv", description="reference type: " + _KINDS)
    path: str = Field(description="CSV file; relative to the config file's folder")
    smoothing: Annotated[str | float, BeforeValidator(_smoothing)] = Field(
        "gcv", description='smoothing spline lam; "gcv" = by cross-validation, 0 interpolates'
    )


REFERENCE_KINDS: dict[str, type[_Section]] = {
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
