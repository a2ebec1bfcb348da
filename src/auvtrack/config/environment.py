"""``[waves]``, ``[disturbance]``, ``[wind]`` and ``[actuators]``: the plant's environment,
and building it.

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
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from .._validation import ConfigError
from ..actuators import ActuatorDynamics
from ..environment import DisturbanceSeries, Environment, Waves, Wind
from .fields import NonNegFloat, PosFloat, Vec3NonNeg, _length, _rad, _Section


class WavesConfig(_Section):
    """``[waves]``: a JONSWAP-shaped wave-like disturbance force (not a seakeeping model)."""

    enabled: bool = Field(False, description="add the wave force (on when [waves] is given)")
    significant_height: PosFloat = Field(0.5, description="significant wave height Hs [m]")
    peak_period: PosFloat = Field(5.0, description="peak period Tp [s]")
    direction_deg: float = Field(
        0.0, description="direction the waves travel toward, from x toward y [deg]"
    )
    gamma: Annotated[float, Field(ge=1.0)] = Field(
        3.3, description="JONSWAP peak enhancement (DNV-RP-C205); 1 = Pierson-Moskowitz"
    )
    gain: Vec3NonNeg = Field(
        [10.0, 10.0, 1.0], description="force per metre of elevation K_X, K_Y [N/m], K_N [N m/m]"
    )
    n_components: Annotated[int, Field(ge=1)] = Field(100, description="number of sinusoids")
    min_frequency: PosFloat = Field(0.5, description="lowest frequency / peak frequency")
    max_frequency: PosFloat = Field(4.0, description="highest frequency / peak frequency")


class DisturbanceSeriesConfig(_Section):
    """``[disturbance]``: a force series [X, Y, N] from a CSV (header, columns t,X,Y,N)."""

    enabled: bool = Field(False, description="apply the series (on when [disturbance] is given)")
    path: str = Field(
        "",
        description="CSV with a header and columns t [s], X [N], Y [N], N [N m]"
        "; relative to the config file",
    )
    frame: Literal["body", "inertial"] = Field("body", description="frame of X and Y")


RateLimits = Annotated[list[Annotated[float, Field(ge=0)]], _length(3)]


class ActuatorsConfig(_Section):
    """``[actuators]``: first-order thrust lag and rate limits, beyond eq. (2)."""

    time_constant: Vec3NonNeg = Field([0.0, 0.0, 0.0], description="lag T per DOF [s]; 0 = no lag")
    rate_limit: RateLimits = Field(
        [0.0, 0.0, 0.0], description="rate limit per DOF [N/s, N/s, N m/s]; 0 = no limit"
    )


class WindConfig(_Section):
    """``[wind]``: a mean wind plus gusts on the above-water hull (Fossen 2021, §10.1)."""

    enabled: bool = Field(False, description="add the wind force (on when [wind] is given)")
    speed: NonNegFloat = Field(0.0, description="mean wind speed V_w [m/s]")
    direction_deg: float = Field(
        0.0, description="direction the wind blows toward, from x toward y [deg]"
    )
    gust_std: NonNegFloat = Field(0.0, description="standard deviation of the gusts [m/s]")
    gust_time_constant: PosFloat = Field(5.0, description="time constant of the gusts [s]")
    frontal_area: NonNegFloat = Field(1.0, description="frontal projected area A_Fw [m^2]")
    lateral_area: NonNegFloat = Field(1.0, description="lateral projected area A_Lw [m^2]")
    length: NonNegFloat = Field(1.0, description="length overall L_oa [m]")
    coefficients: Vec3NonNeg = Field(
        [0.7, 0.8, 0.1], description="c_x, c_y, c_n of Fossen's simple wind coefficients"
    )
    air_density: PosFloat = Field(1.225, description="air density rho_a [kg/m^3]")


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
    """``enabled`` defaults to true in a ``[waves]``, ``[disturbance]`` or ``[wind]`` table
    that is given."""
    for key in ("waves", "disturbance", "wind"):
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
    wind: WindConfig | None = None,
):
    """The :class:`~auvtrack.environment.Environment` of the tables, or None when idle."""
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
    wd = None
    if wind is not None and wind.enabled:
        wd = Wind(
            speed=wind.speed,
            direction=_rad(wind.direction_deg),
            gust_std=wind.gust_std,
            gust_time_constant=wind.gust_time_constant,
            frontal_area=wind.frontal_area,
            lateral_area=wind.lateral_area,
            length=wind.length,
            coefficients=tuple(wind.coefficients),
            air_density=wind.air_density,
        )
    env = Environment(
        waves=w,
        disturbance=d,
        actuators=None if a.ideal else a,
        effects=() if wd is None else (wd,),
    )
    return env if env.active else None


__all__ = [
    "WavesConfig",
    "DisturbanceSeriesConfig",
    "ActuatorsConfig",
    "WindConfig",
    "build_environment",
    "move_tau_max",
    "switch_on_given",
    "resolve_files",
]
