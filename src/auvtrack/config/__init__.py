"""TOML configuration: schema, validation at the edge, defaults = the paper scenario.

A config file has these tables (every key optional; the defaults are Section 4
of Li, Wang and Ma (2023) and the documented choices of docs/design.md §3)::

    [simulation]    duration [s], time_step [s], seed, record_every, divergence_bound, name
    [vehicle]       preset = "paper" | "cybership2" | "otter", any coefficient overridden
                    (rigid_body_mass, x_g, inertia_z, added_mass, mass, tau_max,
                    [vehicle.damping], [vehicle.disturbance], [vehicle.crossflow])
    [current]       speed [m/s], direction_deg, speed_std [m/s], time_constant [s],
                    min_speed, max_speed [m/s]: ocean current (Gauss-Markov when speed_std > 0)
    [initial]       position = [x, y] [m], heading_deg [deg], velocity = [u, v, r]
    [reference]     kind = "sine" | "circle" | "line" | "figure8" | "lawnmower" |
                    "waypoints" | "csv" and that kind's parameters (a relative CSV path
                    is relative to the config file's folder)
    [controller]    kind = any name in auvtrack.controllers.CONTROLLERS, plus that
                    controller's options (its declared Options: controller_model(kind))
    [sensor_noise]  enabled, eta_std [m, m, rad], nu_std [m/s, m/s, rad/s], start, stop [s]
    [metrics]       t0 [s]
    [waves]         enabled, significant_height [m], peak_period [s], direction_deg, gamma,
                    gain [N/m, N/m, N m/m], n_components, min_frequency, max_frequency
    [disturbance]   enabled, file (CSV t,X,Y,N), frame = "body" | "inertial"
    [actuators]     time_constant [s], rate_limit [N/s, N/s, N m/s] (0 = none), tau_max
    [loop]          profile = "ideal" | "realistic" | "basin" (fills the keys not given, cited)
    [measurement.pose], [measurement.velocity]
                    rate [Hz], delay [s], noise_std, correlation_time [s],
                    dropout_probability, outages = [[start, stop], ...] [s]

Angles a person types are in degrees (``heading_deg``); noise standard
deviations stay in the library's units (radians for psi), so the paper default
0.02 rad is represented exactly. Every error is one line naming the field path,
raised as :class:`~auvtrack.ConfigError`.

Controller options that describe the plant default to the plant: ``tau_max`` (the
limits a controller assumes, eq. 40) to ``[vehicle] tau_max``, ``sample_time`` to
``time_step``, and a model-based baseline's ``nominal`` model to ``[vehicle] preset``:
the preset's calm-water M, C, D, not the vehicle as the config modifies it (the
controller's model is not the plant; ``nominal = "plant"`` gives it the plant). The
resolved ``nominal_inertia`` shows the diag(M_nom) it was told.

Sections are declared as controller options are, one
:class:`~auvtrack.controllers.options.Option` per key (:mod:`.declared` makes the pydantic
model; the resolved TOML's comments and the docs' key tables follow from it): [simulation],
[initial], [metrics], [current], [waves], [disturbance], [actuators], [vehicle.crossflow]
and the sine, circle, line, figure8 and lawnmower references. [vehicle] (its coefficients
default to the preset's), [sensor_noise] (``hold`` is a period or a name), the waypoints
and csv references are still pydantic models written by hand.

``parse_config`` resolves everything once and :func:`build` makes each object once from
the result (one vehicle, one controller). The returned :class:`Config` holds the
vehicle's mass and limits and *every* controller option, so
``resolved_toml(config)`` repeats a run exactly and
``parse_config(tomllib.loads(resolved_toml(c))) == c``.
"""

from __future__ import annotations

from .conditions import check_conditions
from .controller import (
    ControllerConfig,
    controller_model,
    controller_option_names,
    controller_schema,
)
from .current import CurrentConfig, build_current
from .environment import ActuatorsConfig, DisturbanceSeriesConfig, WavesConfig, build_environment
from .fields import NonNegFloat, PosFloat, Vec2, Vec3, Vec3NonNeg, Vec3Pos
from .inert import InputWarning
from .loading import build, build_scenario, default_config, load_config, parse_config, read_toml
from .loop import LoopConfig, MeasurementConfig, MeasurementGroupConfig
from .reference import (
    REFERENCE_KINDS,
    CircleConfig,
    CsvConfig,
    FigureEightConfig,
    LawnmowerConfig,
    LineConfig,
    ReferenceConfig,
    SineConfig,
    WaypointsConfig,
    build_reference,
    resolve_paths,
    resolve_reference,
)
from .sections import Config, InitialConfig, MetricsConfig, SensorNoiseConfig, SimulationConfig
from .toml_writer import resolved_toml
from .vehicle import (
    VEHICLE_PRESETS,
    CrossflowConfig,
    DampingConfig,
    DisturbanceConfig,
    VehicleConfig,
    build_vehicle,
    check_vehicle,
)

__all__ = [
    "Config",
    "SimulationConfig",
    "VehicleConfig",
    "InitialConfig",
    "SineConfig",
    "CircleConfig",
    "LineConfig",
    "FigureEightConfig",
    "LawnmowerConfig",
    "WaypointsConfig",
    "CsvConfig",
    "ControllerConfig",
    "SensorNoiseConfig",
    "MetricsConfig",
    "load_config",
    "parse_config",
    "build",
    "build_scenario",
    "check_conditions",
    "build_vehicle",
    "default_config",
    "resolved_toml",
    "controller_option_names",
    "controller_model",
    "controller_schema",
    "VEHICLE_PRESETS",
    "CurrentConfig",
    "build_current",
    "DampingConfig",
    "DisturbanceConfig",
    "CrossflowConfig",
    "WavesConfig",
    "DisturbanceSeriesConfig",
    "ActuatorsConfig",
    "LoopConfig",
    "MeasurementConfig",
    "MeasurementGroupConfig",
    "build_environment",
    "read_toml",
    "ReferenceConfig",
    "REFERENCE_KINDS",
    "build_reference",
    "resolve_reference",
    "resolve_paths",
    "check_vehicle",
    "InputWarning",
    "NonNegFloat",
    "PosFloat",
    "Vec2",
    "Vec3",
    "Vec3NonNeg",
    "Vec3Pos",
]
