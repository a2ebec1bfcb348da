"""``[thrusters]`` or ``[[thrusters]]``: a vehicle's actuators as mounted, and building them.

Either a published layout by the vehicle preset's name::

    [thrusters]
    preset = "otter"          # or "cybership2" (auvtrack.thrusters.LAYOUTS)

or one table per thruster (SI units, degrees where a person types an angle)::

    [[thrusters]]
    name = "port"
    l_x = -0.9                # [m] ahead of the origin
    l_y = -0.395              # [m] to starboard
    alpha_deg = 0.0           # fixed azimuth [deg]; kind = "tunnel" points to starboard
    forward_limit = 119.682   # [N]
    reverse_limit = 66.708    # [N]
    k_pos = 0.01108           # thrust curve f = k n|n| [N s^2]; 0 and 0: a force lag
    k_neg = 0.006445
    time_constant = 0.1       # [s], 0 = no lag
    rate_limit = 0.0          # of the shaft speed [rad/s^2] (or force [N/s]); 0 = none
    weight = 1.0              # its weight in the allocation's pseudo-inverse

With thrusters the saturated command of eq. (2) is allocated to them
(:mod:`auvtrack.thrusters`), and ``[vehicle] tau_max`` (the box of eq. (2), and so every
controller's ``tau_max``) defaults to the layout's attainable box. The layout's dynamics
replace ``[actuators]``, which must then be left at its defaults.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from pydantic import Field, ValidationError

from .._validation import ConfigError
from ..controllers.checker import actuation_conditions
from ..options import Option, Options
from ..thrusters import KINDS, LAYOUTS, MAX_THRUSTERS, Thruster, ThrusterLayout, layout
from ..vehicles import PRESETS
from .declared import Declared, declared
from .errors import _pydantic_message
from .fields import _rad, _Section
from .inert import _SHOWN, InputWarning
from .vehicle import preset_for, preset_of

__all__ = [
    "THRUSTER",
    "ThrusterConfig",
    "ThrusterPresetConfig",
    "build_thrusters",
    "parse_thrusters",
    "warn_unactuated",
]

_BIG = 1.0e9  # a bound no real thruster reaches, so every number option has one

THRUSTER = Options(
    Option("name", "thruster", doc="its label, unique in the layout"),
    Option("kind", "fixed", choices=KINDS, doc="fixed azimuth, or a tunnel thruster (starboard)"),
    Option("l_x", 0.0, unit="m", doc="position ahead of the origin [m]", ge=-1e4, le=1e4),
    Option("l_y", 0.0, unit="m", doc="position to starboard of the origin [m]", ge=-1e4, le=1e4),
    Option("alpha_deg", 0.0, unit="deg", doc="fixed azimuth [deg], 0 ahead", ge=-360, le=360),
    Option("forward_limit", 1.0, unit="N", doc="largest force along alpha [N]", gt=0, le=_BIG),
    Option("reverse_limit", 0.0, unit="N", doc="largest force against alpha [N]", ge=0, le=_BIG),
    Option("k_pos", 0.0, unit="N s^2", doc="thrust curve f = k_pos n|n| for n >= 0", ge=0, le=_BIG),
    Option("k_neg", 0.0, unit="N s^2", doc="thrust curve f = k_neg n|n| for n < 0", ge=0, le=_BIG),
    Option("time_constant", 0.0, unit="s", doc="lag of its state [s], 0 = none", ge=0, le=1e4),
    Option(
        "rate_limit",
        0.0,
        unit="rad/s^2 or N/s",
        doc="rate limit of its state, 0 = none",
        ge=0,
        le=_BIG,
    ),
    Option("weight", 1.0, doc="weight w in the allocation's pseudo-inverse", gt=0, le=_BIG),
)
"""The keys of one ``[[thrusters]]`` table."""


@declared(THRUSTER)
class ThrusterConfig(Declared):
    """``[[thrusters]]``: one thruster as mounted."""


if TYPE_CHECKING:
    PresetName = str
else:  # the names of auvtrack.thrusters.LAYOUTS, checked by pydantic
    PresetName = Literal[tuple(LAYOUTS)]


class ThrusterPresetConfig(_Section):
    """``[thrusters]``: the published layout of a vehicle preset."""

    preset: PresetName = Field(..., description="layout of a vehicle preset: 'otter', 'cybership2'")


def parse_thrusters(value) -> Any:
    """The validated ``thrusters`` of a raw config: None, a :class:`ThrusterPresetConfig`
    or a tuple of :class:`ThrusterConfig`; ConfigError naming the key otherwise."""
    if value is None:
        return None
    try:
        if isinstance(value, dict):
            return ThrusterPresetConfig.model_validate(value)
        if isinstance(value, list):
            if not value or len(value) > MAX_THRUSTERS:
                raise ConfigError(
                    f"thrusters: expected 1 to {MAX_THRUSTERS} [[thrusters]] tables, got "
                    f"{len(value)}"
                )
            out = []
            for i, table in enumerate(value):
                try:
                    out.append(ThrusterConfig.model_validate(table))
                except ValidationError as exc:
                    raise ConfigError(_located(exc, ("thrusters", i))) from None
            return tuple(out)
    except ValidationError as exc:
        raise ConfigError(_located(exc, ("thrusters",))) from None
    raise ConfigError(
        f"thrusters: expected a [thrusters] table with a preset or [[thrusters]] tables, "
        f"got {type(value).__name__}"
    )


def _located(exc: ValidationError, where: tuple) -> str:
    """The one-line message of ``exc``'s first error, its path under ``where``."""
    err: dict[str, Any] = dict(exc.errors()[0])
    err["loc"] = (*where, *err["loc"])
    return _pydantic_message(err)


def build_thrusters(tc) -> ThrusterLayout | None:
    """The :class:`~auvtrack.thrusters.ThrusterLayout` of a parsed ``thrusters``."""
    if tc is None:
        return None
    if isinstance(tc, ThrusterPresetConfig):
        return layout(tc.preset)
    thrusters = []
    for i, t in enumerate(tc):
        if (t.k_pos == 0.0) != (t.k_neg == 0.0):
            raise ConfigError(
                f"thrusters[{i}].k_neg: a thrust curve needs both k_pos and k_neg (or "
                f"neither, for a force lag), got k_pos = {t.k_pos}, k_neg = {t.k_neg}"
            )
        thrusters.append(
            Thruster(
                t.name,
                l_x=t.l_x,
                l_y=t.l_y,
                alpha=_rad(t.alpha_deg),
                kind=t.kind,
                forward_limit=t.forward_limit,
                reverse_limit=t.reverse_limit,
                k_pos=t.k_pos,
                k_neg=t.k_neg,
                time_constant=t.time_constant,
                rate_limit=math.inf if t.rate_limit == 0 else t.rate_limit,
                source="given",
            )
        )
    return ThrusterLayout(tuple(thrusters), weights=tuple(t.weight for t in tc), name="given")


def describe_thrusters(tc) -> Any:
    """``thrusters`` as the resolved TOML writes it: the preset table, or the list."""
    if tc is None:
        return None
    if isinstance(tc, ThrusterPresetConfig):
        return tc.model_dump()
    return [t.model_dump() for t in tc]


def warn_unactuated(cfg, controller) -> None:
    """One :class:`~.inert.InputWarning` per channel the run's controller commands but the
    vehicle cannot actuate (a zero limit of eq. (2), or a thruster layout that cannot
    produce it), naming the controller and the channel, before the run."""
    layout_ = build_thrusters(getattr(cfg, "thrusters", None))
    for row in actuation_conditions(controller, cfg.vehicle.tau_max, layout_):
        if not row["passed"]:
            warnings.warn_explicit(
                row["note"], InputWarning, filename="auvtrack", lineno=0, registry=_SHOWN
            )


def check_thruster_lags(layout_: ThrusterLayout | None, time_step: float) -> None:
    """ConfigError naming a thruster whose lag is shorter than the plant step (as
    ``actuators.time_constant``: the RK4 step cannot resolve it)."""
    if layout_ is None:
        return
    for i, t in enumerate(layout_.thrusters):
        if 0 < t.time_constant < time_step * (1 - 1e-12):
            raise ConfigError(
                f"thrusters[{i}].time_constant: must be 0 (no lag) or at least the plant "
                f"step (simulation.time_step = {time_step:g} s), got {t.time_constant:g}"
            )


def default_tau_max(data: dict, layout_: ThrusterLayout) -> dict:
    """A raw config whose ``[vehicle] tau_max`` is the layout's attainable box when neither
    ``[vehicle]`` nor ``[actuators]`` gives one (the limits of eq. (2) are then the
    thrusters')."""
    veh = data.get("vehicle", {})
    act = data.get("actuators", {})
    if not isinstance(veh, dict) or not isinstance(act, dict):
        return data  # pydantic names the wrong table
    if "tau_max" in veh or "tau_max" in act:
        return data
    box = layout_.tau_max()
    name = preset_of(veh)
    base = preset_for(name) if name in PRESETS else None
    if base is not None and np.allclose(base.tau_max, box, rtol=1e-12, atol=0.0):
        return data  # the preset's own limits are its layout's (the Otter): kept as given
    return {**data, "vehicle": {**veh, "tau_max": box.tolist()}}
