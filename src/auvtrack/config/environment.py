"""``[waves]``, ``[disturbance]`` and ``[actuators]``: the plant's environment, and building
it (with the sections of the registered effects, :mod:`.effects`).

Writing a ``[waves]`` or ``[disturbance]`` table switches it on (``enabled`` defaults
to true there); without the table it is off. See :mod:`auvtrack.environment` and
:class:`auvtrack.actuators.ActuatorDynamics`. The waves are seeded by
``[simulation] seed`` (their own stream: the sensor noise of a seed does not change).

``[actuators] tau_max`` is the limit of eq. (2); it is also accepted in ``[vehicle]``
(its historical place). Given in one of the two it is used; given in both with
different values it is an error. The resolved config lists it under ``[vehicle]``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._validation import ConfigError
from ..actuators import ActuatorDynamics
from ..controllers.options import Option, Options
from ..environment import DisturbanceSeries, Environment, Waves
from ..environment import waves as waves_limits
from .declared import Declared, declared
from .effects import EFFECT_SECTIONS
from .fields import _rad
from .limits import MAX_HEADING_DEG


def _positive(name: str, default: float, doc: str, unit: str = "") -> Option:
    return Option(name, default, unit=unit, doc=doc, gt=0, bounded=False)


def _per_dof(name: str, doc: str, unit: str) -> Option:
    return Option(name, [0.0, 0.0, 0.0], unit=unit, doc=doc, ge=0, bounded=False)


WAVES = Options(
    Option("enabled", False, doc="add the wave force (on when [waves] is given)"),
    Option(
        "significant_height",
        0.5,
        unit="m",
        doc="significant wave height Hs [m]",
        gt=0,
        le=waves_limits.MAX_HEIGHT,
    ),
    Option(
        "peak_period",
        5.0,
        unit="s",
        doc="peak period Tp [s]",
        ge=waves_limits.MIN_PERIOD,
        le=waves_limits.MAX_PERIOD,
    ),
    Option(
        "direction_deg",
        0.0,
        unit="deg",
        doc="direction the waves travel toward, from x toward y [deg]",
        ge=-MAX_HEADING_DEG,  # as every angle a person types
        le=MAX_HEADING_DEG,
    ),
    Option(
        "gamma",
        3.3,
        doc="JONSWAP peak enhancement (DNV-RP-C205); 1 = Pierson-Moskowitz",
        ge=1.0,
        le=waves_limits.MAX_GAMMA,
    ),
    Option(
        "gain",
        [10.0, 10.0, 1.0],
        unit="N/m, N/m, N m/m",
        doc="force per metre of elevation K_X, K_Y [N/m], K_N [N m/m]",
        ge=0,
        bounded=False,
    ),
    Option("n_components", 100, doc="number of sinusoids", ge=1, le=waves_limits.MAX_COMPONENTS),
    _positive("min_frequency", 0.5, "lowest frequency / peak frequency"),
    _positive("max_frequency", 4.0, "highest frequency / peak frequency"),
)
"""The keys of ``[waves]``, declared once (schema, resolved TOML, docs)."""

DISTURBANCE = Options(
    Option("enabled", False, doc="apply the series (on when [disturbance] is given)"),
    Option(
        "path",
        "",
        doc="CSV with a header and columns t [s], X [N], Y [N], N [N m]"
        "; relative to the config file",
        allow_empty=True,
    ),
    Option("frame", "body", choices=("body", "inertial"), doc="frame of X and Y"),
)
"""The keys of ``[disturbance]``."""

ACTUATORS = Options(
    _per_dof("time_constant", "lag T per DOF [s]; 0 = no lag", "s"),
    _per_dof("rate_limit", "rate limit per DOF [N/s, N/s, N m/s]; 0 = no limit", "N/s, N/s, N m/s"),
)
"""The keys of ``[actuators]`` (its ``tau_max`` is resolved into ``[vehicle]``)."""


@declared(WAVES)
class WavesConfig(Declared):
    """``[waves]``: a JONSWAP-shaped wave-like disturbance force (not a seakeeping model)."""


@declared(DISTURBANCE)
class DisturbanceSeriesConfig(Declared):
    """``[disturbance]``: a force series [X, Y, N] from a CSV (header, columns t,X,Y,N)."""


@declared(ACTUATORS)
class ActuatorsConfig(Declared):
    """``[actuators]``: first-order thrust lag and rate limits, beyond eq. (2)."""


def move_tau_max(data: dict) -> dict:
    """Move ``[actuators] tau_max`` to ``[vehicle]``, refusing two different values."""
    act = data.get("actuators")
    if not isinstance(act, dict) or "tau_max" not in act:
        return data
    data = dict(data)
    act = dict(act)
    limits = act.pop("tau_max")
    veh = data.get("vehicle", {})
    if isinstance(veh, dict):
        if "tau_max" in veh and veh["tau_max"] != limits:
            raise ConfigError(
                f"actuators.tau_max: conflicts with vehicle.tau_max "
                f"({veh['tau_max']}); give it in one place, got {limits}"
            )
        data["vehicle"] = {**veh, "tau_max": limits}
    data["actuators"] = act
    return data


def switch_on_given(data: dict) -> dict:
    """``enabled`` defaults to true in a ``[waves]`` or ``[disturbance]`` table that is
    given, and in the table of every registered effect (:data:`.effects.EFFECT_SECTIONS`)."""
    for key in ("waves", "disturbance", *EFFECT_SECTIONS):
        if isinstance(data.get(key), dict) and "enabled" not in data[key]:
            data = dict(data)
            data[key] = {"enabled": True, **data[key]}
    return data


def resolve_files(data: dict, base: Path) -> dict:
    """A relative ``[disturbance] path`` is relative to the config file's folder ``base``."""
    dist = data.get("disturbance")
    if isinstance(dist, dict) and isinstance(dist.get("path"), str) and dist["path"]:
        path = Path(dist["path"])
        if not path.is_absolute():
            data = dict(data)
            data["disturbance"] = {**dist, "path": str(base / path)}
    return data


def build_environment(
    waves: WavesConfig,
    dist: DisturbanceSeriesConfig,
    act: ActuatorsConfig,
    effects: tuple = (),
    thrusters=None,
):
    """The :class:`~auvtrack.environment.Environment` of the tables, or None when idle;
    ``effects`` the settings of further registered effects (:func:`.effects.effect_settings`);
    ``thrusters`` a :class:`~auvtrack.thrusters.ThrusterLayout`, whose dynamics then take
    the place of ``[actuators]`` (a loop profile's lags included)."""
    w = None
    if waves.enabled:
        w = Waves(
            significant_height=waves.significant_height,
            peak_period=waves.peak_period,
            direction=_rad(waves.direction_deg),
            gamma=waves.gamma,
            gain=tuple(waves.gain),
            n_components=waves.n_components,
            min_frequency=waves.min_frequency,
            max_frequency=waves.max_frequency,
        )
    d = None
    if dist.enabled:
        if not dist.path:
            raise ConfigError("disturbance.path: required when the disturbance is enabled")
        d = DisturbanceSeries.from_csv(dist.path, frame=dist.frame)
    a = ActuatorDynamics(
        time_constant=np.asarray(act.time_constant, dtype=float),
        rate_limit=np.array([math.inf if r == 0 else r for r in act.rate_limit], dtype=float),
    )
    env = Environment(
        waves=w,
        disturbance=d,
        actuators=thrusters if thrusters is not None else (None if a.ideal else a),
        effects=tuple(effects),
    )
    return env if env.active else None


__all__ = [
    "WavesConfig",
    "DisturbanceSeriesConfig",
    "ActuatorsConfig",
    "build_environment",
    "move_tau_max",
    "switch_on_given",
    "resolve_files",
]
