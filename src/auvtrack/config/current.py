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

from ..controllers.options import Option, Options
from ..environment import OceanCurrent
from .declared import Declared, declared
from .fields import _rad
from .limits import MAX_HEADING_DEG, MAX_SPEED

MAX_TIME_CONSTANT = 1.0e9
"""Largest Gauss-Markov time constant [s] (beyond it the speed is constant for any run)."""


def _speed(name: str, default: float, doc: str) -> Option:
    return Option(name, default, unit="m/s", doc=doc, ge=0, le=MAX_SPEED)


CURRENT = Options(
    _speed("speed", 0.0, "mean current speed V_c [m/s]"),
    Option(
        "direction_deg",
        0.0,
        unit="deg",
        doc="direction the water flows toward, from x toward y [deg]",
        ge=-MAX_HEADING_DEG,
        le=MAX_HEADING_DEG,
    ),
    _speed("speed_std", 0.0, "stationary std of the speed [m/s]; > 0: Gauss-Markov, else constant"),
    Option(
        "time_constant",
        60.0,
        unit="s",
        doc="Gauss-Markov time constant T [s]",
        gt=0,
        le=MAX_TIME_CONSTANT,
    ),
    _speed("min_speed", 0.0, "lower bound of the speed [m/s]"),
    _speed("max_speed", 5.0, "upper bound of the speed [m/s]"),
)
"""The keys of ``[current]``, declared once (schema, resolved TOML, docs)."""


@declared(CURRENT)
class CurrentConfig(Declared):
    """``[current]``: ocean current (Fossen 2021, §6.7 and §8.3)."""


def check_current(cc: CurrentConfig, time_step: float) -> None:
    """Build ``[current]`` once and check its Gauss-Markov process against the plant step
    (:meth:`~auvtrack.environment.OceanCurrent.noise_gain`): ConfigError naming the key."""
    cur = build_current(cc)
    if cur is not None:
        cur.noise_gain(time_step)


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
