"""``[current]``: an ocean current, constant or slowly varying (Gauss-Markov), and building it.

Keys (every one optional; the default is calm water)::

    speed          mean speed V_c [m/s], >= 0; 0 with speed_std = 0 is calm water
    direction_deg  direction the water flows toward, from x toward y [deg]
    speed_std      stationary standard deviation of the speed [m/s]; > 0 makes it vary
    time_constant  T of the first-order Gauss-Markov process [s]
    min_speed      lower bound of the speed [m/s]
    max_speed      upper bound of the speed [m/s]

See :class:`auvtrack.environment.OceanCurrent`. The speed's noise is seeded by
``[simulation] seed``.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from ..environment import OceanCurrent
from .fields import _rad, _Section
from .limits import MAX_SPEED, HeadingDeg

MAX_TIME_CONSTANT = 1.0e9
"""Largest Gauss-Markov time constant [s] (beyond it the speed is constant for any run)."""
CurrentSpeed = Annotated[float, Field(ge=0, le=MAX_SPEED)]


class CurrentConfig(_Section):
    """``[current]``: ocean current (Fossen 2021, §6.7 and §8.3)."""

    speed: CurrentSpeed = Field(0.0, description="mean current speed V_c [m/s]")
    direction_deg: HeadingDeg = Field(
        0.0, description="direction the water flows toward, from x toward y [deg]"
    )
    speed_std: CurrentSpeed = Field(
        0.0, description="stationary std of the speed [m/s]; > 0: Gauss-Markov, else constant"
    )
    time_constant: Annotated[float, Field(gt=0, le=MAX_TIME_CONSTANT)] = Field(
        60.0, description="Gauss-Markov time constant T [s]"
    )
    min_speed: CurrentSpeed = Field(0.0, description="lower bound of the speed [m/s]")
    max_speed: CurrentSpeed = Field(5.0, description="upper bound of the speed [m/s]")


def build_current(cc: CurrentConfig):
    """The :class:`~auvtrack.environment.OceanCurrent` of ``[current]``, or None in calm water."""
    cur = OceanCurrent(
        speed=cc.speed,
        direction=_rad(cc.direction_deg),
        speed_std=cc.speed_std,
        time_constant=cc.time_constant,
        min_speed=cc.min_speed,
        max_speed=cc.max_speed,
    )
    return None if cur.calm else cur
