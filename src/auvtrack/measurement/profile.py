"""Named loop profiles: ``"ideal"`` (today's loop), ``"realistic"`` (a cited sensor and
thruster set of a vehicle at sea) and ``"basin"`` (a model-scale vessel in a model basin, under
motion capture), for the config's ``[loop] profile`` and for Python (:func:`loop_profile`).

The realistic values and where each comes from (docs/vehicles-and-environment.md, "A
realistic loop", has the same table):

- controller at 20 Hz (``sample_time = 0.05`` s): a common figure for an embedded
  tracking controller; library choice (no datasheet fixes a control rate).
- pose (x, y, psi) at 5 Hz, std 0.1 m, 0.1 m, 0.5 deg, delay 0.15 s, white:
  0.1 m is 0.1 % of a 100 m slant range, the USBL accuracy class quoted for combined
  USBL positioning ("under 0.1 % of the slant range", vivu.tv, "How accurate is USBL?");
  0.5 deg heading and the 5 Hz rate are a common figures (library choice, a GNSS/AHRS
  class); 0.15 s is library choice in the 0.1-0.2 s class: the one-way acoustic
  travel over ~100 m at 1500 m/s (0.067 s, the sound speed Water Linked's DVL-A50 uses)
  plus processing.
- velocity (u, v, r) at 5 Hz, std 0.01 m/s, 0.01 m/s, 0.1 deg/s, no delay, white:
  5 Hz is the update rate of the Water Linked DVL-A50 at 1.5-14 m altitude (range mode 2,
  "5 - 6 Hz", docs.waterlinked.com/dvl/range-mode/); its "long term accuracy" is
  +-0.1 cm/s (waterlinked.github.io/docs/dvl/dvl-a50/), a bound on the mean, so the
  per-sample 1 cm/s is library choice (ten times that bound); r from a gyro at 0.1 deg/s
  is library choice.
- thrusters: first-order lag T = 0.1 s per DOF, the propeller (shaft speed) time constant
  ``T_n = 0.1`` of the Otter USV in Fossen's Python Vehicle Simulator
  (``vehicles/otter.py``: ``n_dot = (u_control - n) / T_n``), the model there nearest in
  size to the paper's 25.8 kg AUV (the 80 kg Otter; its REMUS 100 uses 0.1 s too; the
  ship-sized ``supply.py`` uses 1 s). No preset of :mod:`auvtrack.vehicles` publishes
  thruster dynamics, so every preset takes this generic value
  (:data:`THRUSTER_TIME_CONSTANT`); a 1 s lag with a tau_max / 1 s rate limit breaks
  tracking of the paper's path for every controller (measured). Rate limit tau_max / T
  per DOF (full thrust from rest in one time constant): library choice; 0 (none) where
  tau_max is 0.

The basin values (:data:`BASIN`: a model such as CyberShip II, 1:70, in a basin whose
position and heading come from an optical motion-capture system; NTNU's Marine Cybernetics
Laboratory, where CyberShip II is run, has a Qualisys system, *Marine cybernetics laboratory
handbook*, NTNU Department of Marine Technology, 2016, section 1.1.1):

- controller at 20 Hz, thrusters as in ``"realistic"``: the same library choices, so that
  the two profiles differ in their sensors only.
- pose at 50 Hz, std 2 mm, 2 mm, 0.1 deg, delay 0.02 s, white: a Qualisys system measured
  6-7 ms of real-time latency at 200 Hz (ETH Zurich's test, qualisys.com news, "Real-time
  latency tests of a Qualisys system"); 20 ms allows for the radio link to the model and its
  computer (library choice); 50 Hz, 2 mm and 0.1 deg are library choices, a few times the
  sub-millimetre noise of a still Qualisys marker (Jensenius et al., "A study of the
  noise-level in two infrared marker-based motion capture systems", SMC 2012).
- velocity at 50 Hz, std 5 mm/s, 5 mm/s, 0.5 deg/s, delay 0.02 s, white: the pose
  differenced and filtered on board; library choice (2 mm over 20 ms, smoothed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import ConfigError
from ..actuators import ActuatorDynamics
from .model import ChannelGroup, Measurement

__all__ = [
    "BASIN",
    "PROFILES",
    "PROFILE_VALUES",
    "REALISTIC",
    "THRUSTER_TIME_CONSTANT",
    "LoopProfile",
    "loop_profile",
    "realistic_actuators",
]

PROFILES = ("ideal", "realistic", "basin")
"""The names ``[loop] profile`` accepts."""

THRUSTER_TIME_CONSTANT = 0.1
"""Generic thrust lag [s]: the propeller time constant T_n of the Otter USV (and REMUS 100)
in Fossen's Python Vehicle Simulator (vehicles/otter.py)."""

REALISTIC: dict[str, Any] = {
    # 20 Hz control; library choice
    "controller": {"sample_time": 0.05},
    "measurement": {
        "pose": {
            "rate": 5.0,  # GNSS/USBL class; library choice
            "delay": 0.15,  # ~100 m acoustic path at 1500 m/s plus processing; library choice
            # 0.1 % of a 100 m slant range (USBL class), 0.5 deg heading (library choice)
            "noise_std": [0.1, 0.1, math.radians(0.5)],
            "correlation_time": 0.0,
            "dropout_probability": 0.0,
            "outages": [],
        },
        "velocity": {
            "rate": 5.0,  # Water Linked DVL-A50, range mode 2: 5-6 Hz
            "delay": 0.0,
            # 10x the DVL-A50's +-0.1 cm/s long-term accuracy; gyro 0.1 deg/s; library choice
            "noise_std": [0.01, 0.01, math.radians(0.1)],
            "correlation_time": 0.0,
            "dropout_probability": 0.0,
            "outages": [],
        },
    },
}
"""The values ``"realistic"`` fills, by section and key (the thrusters depend on the
vehicle: :func:`realistic_actuators`)."""

BASIN: dict[str, Any] = {
    # 20 Hz control, as "realistic": the two profiles differ in their sensors only
    "controller": {"sample_time": 0.05},
    "measurement": {
        "pose": {
            "rate": 50.0,  # motion capture; library choice
            "delay": 0.02,  # 6-7 ms Qualisys latency (ETH test) plus the radio link
            # a few times a still Qualisys marker's sub-millimetre noise; library choice
            "noise_std": [0.002, 0.002, math.radians(0.1)],
            "correlation_time": 0.0,
            "dropout_probability": 0.0,
            "outages": [],
        },
        "velocity": {
            "rate": 50.0,  # the pose differenced and filtered on board; library choice
            "delay": 0.02,
            "noise_std": [0.005, 0.005, math.radians(0.5)],
            "correlation_time": 0.0,
            "dropout_probability": 0.0,
            "outages": [],
        },
    },
}
"""The values ``"basin"`` fills: a model in a model basin under motion capture (the
thrusters as ``"realistic"``: :func:`realistic_actuators`)."""

PROFILE_VALUES: dict[str, dict[str, Any]] = {"realistic": REALISTIC, "basin": BASIN}
"""The values each profile but ``"ideal"`` fills, by profile name."""


def realistic_actuators(tau_max) -> dict:
    """``[actuators]`` of the realistic profile for limits ``tau_max`` (3,): lag
    :data:`THRUSTER_TIME_CONSTANT` and rate limit tau_max / T (0 = none where tau_max is 0)."""
    t = THRUSTER_TIME_CONSTANT
    return {
        "time_constant": [t, t, t],
        "rate_limit": [float(v) / t for v in tau_max],
    }


@dataclass(frozen=True)
class LoopProfile:
    """A loop profile resolved for one vehicle.

    Attributes
    ----------
    name : str
    sample_time : float or None
        The controller period [s]; None keeps the controller's own.
    measurement : Measurement or None
        None for the ideal loop.
    actuators : ActuatorDynamics or None
        None for the ideal loop (eq. (2) alone).
    """

    name: str
    sample_time: float | None
    measurement: Measurement | None
    actuators: ActuatorDynamics | None


def loop_profile(name: str, vehicle) -> LoopProfile:
    """The profile ``name`` (:data:`PROFILES`) for ``vehicle`` (its ``tau_max``).

    Use its fields with a scenario, e.g.
    ``paper(controller_options={"sample_time": p.sample_time}, measurement=p.measurement,
    environment=Environment(actuators=p.actuators))``.
    """
    if name not in PROFILES:
        raise ConfigError(f"loop.profile: expected one of {list(PROFILES)}, got {name!r}")
    if name == "ideal":
        return LoopProfile("ideal", None, None, None)
    values = PROFILE_VALUES[name]
    meas = values["measurement"]
    act = realistic_actuators(vehicle.tau_max)
    return LoopProfile(
        name,
        values["controller"]["sample_time"],
        Measurement(pose=ChannelGroup(**meas["pose"]), velocity=ChannelGroup(**meas["velocity"])),
        ActuatorDynamics(
            time_constant=np.asarray(act["time_constant"], dtype=float),
            rate_limit=np.array([math.inf if r == 0 else r for r in act["rate_limit"]]),
        ),
    )
