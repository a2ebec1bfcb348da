"""What the policy sees: the measured state of an episode, drawn as ``simulate`` draws it.

An environment with a measurement model (:mod:`auvtrack.measurement`: per channel group a
rate, a delay, noise, dropouts and outages) gives its policy, at each action, the state a
controller would see in :func:`~auvtrack.simulate` at that sample: per group the plant
step of the latest available sample not lost, plus that sample's noise, then the Remark 6
sensor noise on top, summed in the compiled loop's order (``(x + meas_noise) + noise``).
The schedule is :func:`auvtrack.measurement.schedule` of the episode's seed (the seed a
:class:`~auvtrack.Scenario` would carry to reproduce the episode in ``simulate``), so the
pose and velocity noise and dropouts are the same numbers in both. The reward is computed
on the true state.

:func:`loop_settings` resolves the environments' ``measurement`` and ``loop_profile``
options (the config's ``[measurement]`` and ``[loop] profile``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validation import ConfigError
from ..environment import Environment
from ..measurement import PROFILES, Measurement, Schedule, loop_profile, schedule

__all__ = ["loop_settings", "with_actuators", "episode_schedule", "sensor_rows"]


def loop_settings(measurement, profile: str, vehicle, environment):
    """(measurement or None, profile actuators or None) of the environments' options.

    ``measurement``: a :class:`~auvtrack.measurement.Measurement`, a dict of its groups
    (``{"pose": {...}, "velocity": {...}}``) or None; an ideal one is None (the true
    state, as ``simulate`` takes it). ``profile = "realistic"`` or ``"basin"`` fills the
    measurement when it is None and the actuator dynamics of an environment that has none
    (:func:`auvtrack.measurement.loop_profile` for ``vehicle``), as ``[loop] profile`` fills
    the keys a config does not give.
    """
    if profile not in PROFILES:
        raise ConfigError(f"loop_profile: expected one of {list(PROFILES)}, got {profile!r}")
    if isinstance(measurement, dict):
        unknown = set(measurement) - {"pose", "velocity"}
        if unknown:
            raise ConfigError(
                f"measurement: unknown keys {sorted(unknown)}; expected 'pose', 'velocity'"
            )
        measurement = Measurement(**measurement)
    if measurement is not None and not isinstance(measurement, Measurement):
        raise ConfigError(
            f"measurement: expected a Measurement, a dict or None, got {type(measurement).__name__}"
        )
    actuators = None
    if profile != "ideal":
        filled = loop_profile(profile, vehicle)
        measurement = filled.measurement if measurement is None else measurement
        has = environment is not None and environment.actuators is not None
        actuators = None if has else filled.actuators
    if measurement is not None and measurement.ideal:
        measurement = None
    return measurement, actuators


def with_actuators(environment, actuators):
    """``environment`` with the profile's ``actuators`` where it has none (unchanged when
    ``actuators`` is None)."""
    if actuators is None:
        return environment
    if environment is None:
        return Environment(actuators=actuators)
    if environment.actuators is not None:
        return environment
    return dataclasses.replace(environment, actuators=actuators)


def episode_schedule(
    measurement: Measurement, n_steps: int, substeps: int, h: float, seed: int
) -> Schedule:
    """The measurement schedule of an episode of ``n_steps`` actions of ``substeps`` plant
    steps of ``h`` [s]: ``simulate``'s for a scenario of that duration, controller period
    and ``seed`` (row k is what the policy sees at action k)."""
    return schedule(measurement, n_steps * substeps, h, substeps, seed)


def sensor_rows(sensor_noise, seed: int, n_rows: int, substeps: int, h: float) -> np.ndarray:
    """The Remark 6 noise (n_rows, 6) at the action instants t = k substeps h, k = 0 ..
    n_rows - 1, from a generator of the episode's ``seed`` read in time order, as
    :meth:`auvtrack.Plant.measure` reads it after :meth:`~auvtrack.Plant.reset`."""
    noise = sensor_noise.stream(np.random.default_rng(seed))
    rows = np.empty((n_rows, 6))
    for k in range(n_rows):
        rows[k] = noise.at((k * substeps) * h)
    return rows
