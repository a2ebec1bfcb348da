"""``[loop]`` (the loop profile) and ``[measurement.pose]``, ``[measurement.velocity]`` (what
the controller measures, :mod:`auvtrack.measurement`), and the profile's fill.

``[loop] profile = "realistic"`` fills every key the config does not write with the cited
values of :mod:`auvtrack.measurement.profile`: ``[controller] sample_time``, both
measurement groups and ``[actuators] time_constant`` / ``rate_limit`` (the latter from the
vehicle's resolved ``tau_max``). A key the config writes keeps its value, and the resolved
config lists every value the profile filled. ``"basin"`` fills the same keys with the values
of a model in a model basin (motion capture). ``"ideal"`` (the default) fills nothing.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field, field_validator

from ..controllers.options import Option, Options
from ..measurement import PROFILE_VALUES, PROFILES, ChannelGroup, Measurement, realistic_actuators
from .declared import Declared, declared
from .fields import _length, _Section

__all__ = [
    "LOOP",
    "MEASUREMENT_GROUP",
    "LoopConfig",
    "MeasurementGroupConfig",
    "MeasurementConfig",
    "apply_profile",
    "build_measurement",
]

LOOP = Options(
    Option(
        "profile",
        "ideal",
        choices=PROFILES,
        doc='"ideal": the paper\'s loop; "realistic": cited sensor rates, delays, noise '
        'and thruster lag of a vehicle at sea fill the keys not given; "basin": the same '
        "for a model in a model basin under motion capture (docs: A realistic loop)",
    ),
)
"""The keys of ``[loop]``."""

MEASUREMENT_GROUP = Options(
    Option(
        "rate",
        0.0,
        unit="Hz",
        doc="sample rate [Hz]; 0 = at every controller sample",
        ge=0,
        bounded=False,  # at most 1 / time_step, checked with the run (Scenario)
    ),
    Option(
        "delay",
        0.0,
        unit="s",
        doc="delay from sampling to availability [s], rounded to the plant step",
        ge=0,
        bounded=False,
    ),
    Option(
        "noise_std",
        [0.0, 0.0, 0.0],
        unit="m, m, rad / m/s, m/s, rad/s",
        doc="noise std per channel, drawn per sample",
        ge=0,
        bounded=False,
    ),
    Option(
        "correlation_time",
        0.0,
        unit="s",
        doc="first-order Gauss-Markov correlation time of the noise [s]; 0 = white",
        ge=0,
        bounded=False,
    ),
    Option(
        "dropout_probability",
        0.0,
        doc="probability that a sample is lost, seeded, in [0, 1)",
        ge=0,
        lt=1,
    ),
)
"""The declared keys of ``[measurement.pose]`` and ``[measurement.velocity]`` (and
``outages``, a list of [start, stop] windows, written in :class:`_GroupBase`)."""

Window = Annotated[list[Annotated[float, Field(ge=0)]], _length(2)]


class _GroupBase(Declared):
    """The declared keys of a group, plus its outage windows."""

    outages: list[Window] = Field(
        default_factory=list,
        description="windows [[start, stop], ...] [s] in which every sample is lost",
    )

    @field_validator("outages")
    @classmethod
    def _ordered(cls, v):
        for i, (start, stop) in enumerate(v):
            if not start < stop:
                raise ValueError(f"window {i}: start must be below stop, got {[start, stop]}")
        return v


@declared(LOOP)
class LoopConfig(Declared):
    """``[loop]``: the loop profile."""


@declared(MEASUREMENT_GROUP)
class MeasurementGroupConfig(_GroupBase):
    """``[measurement.pose]`` / ``[measurement.velocity]``: one channel group."""


class MeasurementConfig(_Section):
    """``[measurement]``: the ``pose`` (x, y, psi) and ``velocity`` (u, v, r) groups."""

    pose: MeasurementGroupConfig = Field(default_factory=MeasurementGroupConfig)
    velocity: MeasurementGroupConfig = Field(default_factory=MeasurementGroupConfig)


def _fill(section: Any, values: dict) -> Any:
    """``section`` with each key of ``values`` it was not given set to the value, validated."""
    given = section.model_dump(include=section.model_fields_set)
    return type(section).model_validate({**values, **given})


def apply_profile(cfg: Any, controller_options: dict, has_sample_time: bool):
    """The config and given controller options with the profile's values filled in (see the
    module docstring); unchanged for ``"ideal"``."""
    if cfg.loop.profile == "ideal":
        return cfg, controller_options
    values = PROFILE_VALUES[cfg.loop.profile]
    opts = dict(controller_options)
    if has_sample_time:
        opts.setdefault("sample_time", values["controller"]["sample_time"])
    meas = values["measurement"]
    measurement = MeasurementConfig(
        pose=_fill(cfg.measurement.pose, meas["pose"]),
        velocity=_fill(cfg.measurement.velocity, meas["velocity"]),
    )
    actuators = _fill(cfg.actuators, realistic_actuators(cfg.vehicle.tau_max))
    cfg = cfg.model_copy(update={"measurement": measurement, "actuators": actuators})
    return cfg, opts


def _group(section, name: str) -> ChannelGroup:
    return ChannelGroup(
        rate=section.rate,
        delay=section.delay,
        noise_std=np.asarray(section.noise_std, dtype=float),
        correlation_time=section.correlation_time,
        dropout_probability=section.dropout_probability,
        outages=tuple(tuple(w) for w in section.outages),
        name=name,
    )


def build_measurement(section: MeasurementConfig) -> Measurement | None:
    """The :class:`~auvtrack.measurement.Measurement` of ``[measurement]``, or None when
    both groups are ideal (the loop's path of the true state)."""
    m = Measurement(
        pose=_group(section.pose, "measurement.pose"),
        velocity=_group(section.velocity, "measurement.velocity"),
    )
    return None if m.ideal else m
