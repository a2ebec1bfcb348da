"""The config schema: the simple ``[sections]`` and :class:`Config`, which composes them all."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pydantic import Field, create_model, model_validator

from ..controllers.options import Option, Options
from ..metrics import METRIC_OPTIONS
from ..sensors import HOLD_NAMES
from .controller import ControllerConfig
from .current import CurrentConfig
from .declared import Declared, declared
from .effects import EFFECT_SECTIONS
from .environment import (
    ActuatorsConfig,
    DisturbanceSeriesConfig,
    WavesConfig,
    move_tau_max,
    switch_on_given,
)
from .fields import NonNegFloat, PosFloat, Vec2, Vec3, Vec3NonNeg, Vec3Pos, _length, _Section  # noqa: F401
from .limits import MAX_HEADING_DEG, MAX_NOISE_STD, MAX_SEED, MIN_TIME_STEP, _at_least
from .loop import LoopConfig, MeasurementConfig
from .reference import ReferenceConfig, SineConfig
from .vehicle import VehicleConfig

SIMULATION = Options(
    Option(
        "duration",
        90.0,
        unit="s",
        doc="simulated time [s]; a multiple of time_step",
        gt=0,
        bounded=False,  # limited by the run's size (check_run_size)
    ),
    Option(
        "time_step",
        0.001,
        unit="s",
        doc="RK4 step of the plant [s]",
        gt=0,
        validators=(_at_least(MIN_TIME_STEP, "s"),),
        bounded=False,  # limited by the run's size (check_run_size)
    ),
    Option("seed", 0, doc="seed of every random source", ge=0, le=MAX_SEED),
    Option(
        "record_every",
        1,
        doc="keep every n-th step in the result",
        ge=1,
        bounded=False,  # a stride past the run's end keeps its first sample only
    ),
    Option(
        "divergence_bound",
        1.0e3,
        unit="m, m/s",
        doc="stop as diverged when a position error [m] or velocity exceeds it",
        gt=0,
        bounded=False,  # a threshold, not an amount: any positive value is one
    ),
    Option("name", "", doc="label of the run; empty = derived from the settings", allow_empty=True),
)
"""The keys of ``[simulation]``, declared once (schema, resolved TOML, docs)."""

INITIAL = Options(
    Option("position", [-2.0, 5.0], size=2, unit="m", doc="x(0), y(0) [m]", bounded=False),
    Option(
        "heading_deg",
        -22.5,
        unit="deg",
        doc="psi(0) [deg]; paper -pi/8 = -22.5 deg",
        ge=-MAX_HEADING_DEG,
        le=MAX_HEADING_DEG,
    ),
    Option(
        "velocity",
        [0.0, 0.0, 0.0],
        unit="m/s, m/s, rad/s",
        doc="u, v [m/s], r [rad/s] at t = 0",
        bounded=False,
    ),
)
"""The keys of ``[initial]`` (:class:`InitialConfig`)."""

METRICS = METRIC_OPTIONS  # declared beside the metrics they set (auvtrack.metrics.options)
"""The keys of ``[metrics]``."""

SENSOR_NOISE = Options(
    Option("enabled", False, doc="add the noise (Remark 6, Table 2)"),
    Option(
        "eta_std",
        [0.1, 0.1, 0.02],
        unit="m, m, rad",
        doc="std on x, y [m] and psi [rad]",
        ge=0,
        le=MAX_NOISE_STD,
    ),
    Option(
        "nu_std",
        [0.0, 0.0, 0.0],
        unit="m/s, m/s, rad/s",
        doc="std on u, v [m/s] and r [rad/s]",
        ge=0,
        le=MAX_NOISE_STD,
    ),
    # the window is checked against itself (stop > start) and the run when loaded
    Option("start", 50.0, unit="s", doc="noise on for start < t < stop [s]", ge=0, bounded=False),
    Option("stop", 55.0, unit="s", doc="end of the noise window [s]", gt=0, bounded=False),
    Option(
        "hold",
        "step",
        unit="s",
        names=HOLD_NAMES,
        doc='sample-and-hold period [s], or "step" (new value every plant '
        'step) or "controller" (every controller sample)',
        gt=0,
        # t / hold must stay a countable number of windows
        validators=(_at_least(MIN_TIME_STEP, "s"),),
        bounded=False,  # any period from MIN_TIME_STEP up, as the sensors take it
    ),
    Option(
        "correlation_time",
        0.0,
        unit="s",
        doc="first-order Gauss-Markov correlation time [s]; 0 = white",
        ge=0,
        bounded=False,
    ),
)
"""The keys of ``[sensor_noise]`` (:class:`SensorNoiseConfig`)."""


@declared(SIMULATION)
class SimulationConfig(Declared):
    """``[simulation]``: timing, seed and stop rule of one run."""


@declared(INITIAL)
class InitialConfig(Declared):
    """``[initial]``: eta(0) and nu(0)."""


@declared(METRICS)
class MetricsConfig(Declared):
    """``[metrics]``: the metrics' start time and a verdict's failure rules."""


@declared(SENSOR_NOISE)
class SensorNoiseConfig(Declared):
    """``[sensor_noise]``: Gaussian noise on the measurements (Remark 6)."""


class _Sections(_Section):
    """The sections of :class:`Config` written here; those of the registered environment
    effects are added to it from the registry (:data:`.effects.EFFECT_SECTIONS`)."""

    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    vehicle: VehicleConfig = Field(default_factory=VehicleConfig)
    current: CurrentConfig = Field(default_factory=CurrentConfig)
    initial: InitialConfig = Field(default_factory=InitialConfig)
    reference: ReferenceConfig = Field(default_factory=SineConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    sensor_noise: SensorNoiseConfig = Field(default_factory=SensorNoiseConfig)
    metrics: MetricsConfig = Field(default_factory=MetricsConfig)
    waves: WavesConfig = Field(default_factory=WavesConfig)
    disturbance: DisturbanceSeriesConfig = Field(default_factory=DisturbanceSeriesConfig)
    actuators: ActuatorsConfig = Field(default_factory=ActuatorsConfig)
    loop: LoopConfig = Field(default_factory=LoopConfig)
    measurement: MeasurementConfig = Field(default_factory=MeasurementConfig)
    # validated apart (a table or a list of tables, :func:`.thrusters.parse_thrusters`)
    # and set by parse_config: None, a ThrusterPresetConfig or a tuple of ThrusterConfig
    thrusters: Any = Field(None, description="the vehicle's thrusters ([thrusters] docs)")

    @model_validator(mode="before")
    @classmethod
    def _environment_tables(cls, data):
        if isinstance(data, dict):
            data = switch_on_given(move_tau_max(data))
            if "vehicle" not in data:
                # validated as a given empty table, not by the default factory, so its
                # preset comes from the parse's cache (the validation context)
                data = {**data, "vehicle": {}}
        return data

    @model_validator(mode="before")
    @classmethod
    def _default_reference_kind(cls, data):
        if (
            isinstance(data, dict)
            and isinstance(data.get("reference"), dict)
            and "kind" not in data["reference"]
        ):
            data = dict(data)
            data["reference"] = {"kind": "sine", **data["reference"]}
        return data


def _with_effect_sections(cls: type[_Sections]) -> Any:
    """``cls`` (its name, module and docstring) with a field per registered effect's section
    (:data:`.effects.EFFECT_SECTIONS`), made at run time."""
    fields: dict[str, Any] = {
        title: (model, Field(default_factory=model)) for title, model in EFFECT_SECTIONS.items()
    }
    return create_model(
        cls.__name__, __base__=cls, __doc__=cls.__doc__, __module__=cls.__module__, **fields
    )


@_with_effect_sections
class Config(_Sections):
    """A whole, validated and resolved configuration. Build with :func:`parse_config`."""

    if TYPE_CHECKING:
        # the sections of the registered effects are made at run time: for the type checker
        def __getattr__(self, name: str) -> Any: ...
