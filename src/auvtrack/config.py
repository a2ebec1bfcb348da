"""TOML configuration: schema, validation at the edge, defaults = the paper scenario.

A config file has these tables (every key optional; the defaults are Section 4
of Li, Wang and Ma (2023) and the documented choices of DESIGN.md section 3)::

    [simulation]    duration [s], time_step [s], seed, record_every, divergence_bound, name
    [vehicle]       preset = "paper", mass [kg, kg, kg m^2], tau_max [N, N, N m]
    [initial]       position = [x, y] [m], heading_deg [deg], velocity = [u, v, r]
    [reference]     kind = "sine" | "circle" | "line" and that kind's parameters
    [controller]    kind = any name in auvtrack.controllers.CONTROLLERS, plus its
                    keyword options (checked against the controller's signature)
    [sensor_noise]  enabled, eta_std [m, m, rad], nu_std [m/s, m/s, rad/s], start, stop [s]
    [metrics]       t0 [s]

Angles a person types are in degrees (``heading_deg``); noise standard
deviations stay in the library's units (radians for psi), so the paper default
0.02 rad is represented exactly. Every error is one line naming the field path,
raised as :class:`~auvtrack.ConfigError`.

Controller options that describe the plant default to the ``[vehicle]`` values:
``tau_max`` (the limits a controller assumes, eq. 40) and, for the model-based
baselines, ``nominal_inertia``; ``sample_time`` defaults to ``time_step``.

``parse_config`` resolves everything: the returned :class:`Config` holds the
vehicle's mass and limits and *every* controller option, so
``resolved_toml(config)`` repeats a run exactly and
``parse_config(tomllib.loads(resolved_toml(c))) == c``.
"""

from __future__ import annotations

import difflib
import inspect
import json
import math
import tomllib
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import (AfterValidator, BaseModel, ConfigDict, Field, ValidationError,
                      model_validator)

from ._validation import ConfigError

__all__ = ["Config", "SimulationConfig", "VehicleConfig", "InitialConfig", "SineConfig",
           "CircleConfig", "LineConfig", "ControllerConfig", "SensorNoiseConfig",
           "MetricsConfig", "load_config", "parse_config", "build_scenario", "build_vehicle",
           "default_config", "resolved_toml", "controller_option_names", "VEHICLE_PRESETS"]


# --- small typed building blocks ---------------------------------------------------

def _length(n: int):
    def check(v: list) -> list:
        if len(v) != n:
            raise ValueError(f"expected {n} values, got {len(v)}")
        return v
    return AfterValidator(check)


Vec2 = Annotated[list[float], _length(2)]
Vec3 = Annotated[list[float], _length(3)]
Vec3Pos = Annotated[list[Annotated[float, Field(gt=0)]], _length(3)]
Vec3NonNeg = Annotated[list[Annotated[float, Field(ge=0)]], _length(3)]
PosFloat = Annotated[float, Field(gt=0)]
NonNegFloat = Annotated[float, Field(ge=0)]


class _Section(BaseModel):
    # strict: no string -> number coercion, ints are accepted for floats, bools are not
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def _preset_vehicles() -> dict:
    from .vehicles import paper_auv
    return {"paper": paper_auv}


VEHICLE_PRESETS = ("paper",)


# --- sections ----------------------------------------------------------------------

class SimulationConfig(_Section):
    """``[simulation]``: timing, seed and stop rule of one run."""

    duration: PosFloat = Field(90.0, description="simulated time [s]; a multiple of time_step")
    time_step: PosFloat = Field(0.001, description="RK4 step of the plant [s]")
    seed: Annotated[int, Field(ge=0)] = Field(0, description="seed of every random source")
    record_every: Annotated[int, Field(ge=1)] = Field(
        1, description="keep every n-th step in the result")
    divergence_bound: PosFloat = Field(
        1.0e3, description="stop as diverged when a position error [m] or velocity exceeds it")
    name: str = Field("", description="label of the run; empty = derived from the settings")


class VehicleConfig(_Section):
    """``[vehicle]``: a preset plant (eq. 1) with optional overrides."""

    preset: Literal["paper"] = Field("paper", description="plant model: 'paper' = Section 4 AUV")
    mass: Vec3Pos = Field(None, description="m11 [kg], m22 [kg], m33 [kg m^2] (eq. 1)")
    tau_max: Vec3Pos = Field(None, description="actuator limits [N, N, N m] (eq. 2)")

    @model_validator(mode="before")
    @classmethod
    def _fill_from_preset(cls, data):
        if isinstance(data, dict) and data.get("preset", "paper") in VEHICLE_PRESETS:
            veh = _preset_vehicles()[data.get("preset", "paper")]()
            data = dict(data)
            data.setdefault("mass", veh.mass.tolist())
            data.setdefault("tau_max", veh.tau_max.tolist())
        return data


class InitialConfig(_Section):
    """``[initial]``: eta(0) and nu(0)."""

    position: Vec2 = Field([-2.0, 5.0], description="x(0), y(0) [m]")
    heading_deg: float = Field(-22.5, description="psi(0) [deg]; paper -pi/8 = -22.5 deg")
    velocity: Vec3 = Field([0.0, 0.0, 0.0], description="u, v [m/s], r [rad/s] at t = 0")


class SineConfig(_Section):
    """Paper reference: x_d = speed t, y_d = amplitude sin(t/period), psi_d tangent heading."""

    kind: Literal["sine"] = Field("sine", description="reference type: sine, circle or line")
    speed: PosFloat = Field(1.0, description="forward speed along x [m/s]")
    amplitude: float = Field(4.0, description="lateral amplitude [m]")
    period: PosFloat = Field(7.0, description="time constant of the sine [s]")


class CircleConfig(_Section):
    """Circle from the origin heading +x."""

    kind: Literal["circle"] = Field("circle", description="reference type: sine, circle or line")
    radius: PosFloat = Field(10.0, description="radius [m]")
    speed: PosFloat = Field(1.0, description="speed along the circle [m/s]")


class LineConfig(_Section):
    """Straight line from the origin."""

    kind: Literal["line"] = Field("line", description="reference type: sine, circle or line")
    speed: PosFloat = Field(1.0, description="speed [m/s]")
    heading_deg: float = Field(0.0, description="direction of the line [deg]")


REFERENCE_KINDS = {"sine": SineConfig, "circle": CircleConfig, "line": LineConfig}
ReferenceConfig = Annotated[Union[SineConfig, CircleConfig, LineConfig],
                            Field(discriminator="kind")]


class ControllerConfig(_Section):
    """``[controller]``: ``kind`` plus that controller's keyword options (flat in TOML)."""

    kind: str = Field("proposed", description="name in auvtrack.controllers.CONTROLLERS")
    options: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="before")
    @classmethod
    def _collect_options(cls, data):
        structured = (isinstance(data, dict) and isinstance(data.get("options"), dict)
                      and set(data) <= {"kind", "options"})
        if isinstance(data, dict) and not structured:
            data = dict(data)
            kind = data.pop("kind", "proposed")
            return {"kind": kind, "options": data}
        return data


class SensorNoiseConfig(_Section):
    """``[sensor_noise]``: Gaussian noise on the measurements (Remark 6)."""

    enabled: bool = Field(False, description="add the noise (Remark 6, Table 2)")
    eta_std: Vec3NonNeg = Field([0.1, 0.1, 0.02], description="std on x, y [m] and psi [rad]")
    nu_std: Vec3NonNeg = Field([0.0, 0.0, 0.0], description="std on u, v [m/s] and r [rad/s]")
    start: NonNegFloat = Field(50.0, description="noise on for start < t < stop [s]")
    stop: PosFloat = Field(55.0, description="end of the noise window [s]")


class MetricsConfig(_Section):
    """``[metrics]``."""

    t0: NonNegFloat = Field(10.0, description="IAE start time t0 of eq. (48) [s]")


class Config(_Section):
    """A whole, validated and resolved configuration. Build with :func:`parse_config`."""

    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    vehicle: VehicleConfig = Field(default_factory=VehicleConfig)
    initial: InitialConfig = Field(default_factory=InitialConfig)
    reference: ReferenceConfig = Field(default_factory=SineConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    sensor_noise: SensorNoiseConfig = Field(default_factory=SensorNoiseConfig)
    metrics: MetricsConfig = Field(default_factory=MetricsConfig)

    @model_validator(mode="before")
    @classmethod
    def _default_reference_kind(cls, data):
        if isinstance(data, dict) and isinstance(data.get("reference"), dict) \
                and "kind" not in data["reference"]:
            data = dict(data)
            data["reference"] = {"kind": "sine", **data["reference"]}
        return data


# --- errors ------------------------------------------------------------------------

def _path(loc) -> str:
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif i == 1 and loc[0] == "reference" and part in REFERENCE_KINDS:
            continue  # the discriminated union's tag
        else:
            out += ("." if out else "") + str(part)
    return out or "config"


def _fmt(value) -> str:
    if isinstance(value, dict):
        return "a table"
    return repr(value)


def _pydantic_message(err: dict) -> str:
    kind, ctx, value = err["type"], err.get("ctx") or {}, err.get("input")
    path = _path(err["loc"])
    if kind == "extra_forbidden":
        section = err["loc"][:-1]
        if not section:
            homes = [name for name, f in Config.model_fields.items()
                     if str(err["loc"][-1]) in getattr(f.annotation, "model_fields", {})]
            if homes:
                return f"{path}: unknown key at the top level; it belongs in [{homes[0]}]"
        allowed = _allowed_keys(section)
        hint = difflib.get_close_matches(str(err["loc"][-1]), allowed, n=1)
        extra = f"; did you mean {hint[0]!r}?" if hint else (
            f"; allowed: {', '.join(allowed)}" if allowed else "")
        return f"{path}: unknown key{extra}"
    if kind == "missing":
        return f"{path}: required"
    if kind == "greater_than":
        bound = ctx.get("gt")
        what = "positive" if bound == 0 else f"greater than {bound}"
        return f"{path}: must be {what}, got {_fmt(value)}"
    if kind == "greater_than_equal":
        bound = ctx.get("ge")
        what = "non-negative" if bound == 0 else f"at least {bound}"
        return f"{path}: must be {what}, got {_fmt(value)}"
    if kind == "finite_number":
        return f"{path}: must be finite, got {_fmt(value)}"
    if kind == "union_tag_invalid":
        return (f"{path}.kind: expected one of {sorted(REFERENCE_KINDS)}, "
                f"got {ctx.get('tag', value)!r}")
    if kind == "value_error":
        msg = err["msg"].removeprefix("Value error, ")
        return f"{path}: {msg}"
    if kind in ("float_type", "int_type", "bool_type", "string_type", "list_type",
                "model_type", "model_attributes_type", "dict_type", "literal_error",
                "int_from_float"):
        expected = {"float_type": "a number", "int_type": "an integer",
                    "int_from_float": "an integer", "bool_type": "true or false",
                    "string_type": "a string", "list_type": "a list",
                    "model_type": "a table", "model_attributes_type": "a table",
                    "dict_type": "a table"}.get(kind)
        if kind == "literal_error":
            expected = f"one of {ctx.get('expected')}"
        return f"{path}: expected {expected}, got {_fmt(value)}"
    msg = err["msg"]
    return f"{path}: {msg[:1].lower()}{msg[1:]}, got {_fmt(value)}"


def _allowed_keys(section: tuple) -> list[str]:
    """Key names allowed in the table at ``section`` (a pydantic loc without the key)."""
    if not section:
        return sorted(Config.model_fields)
    if section[0] == "reference":
        kind = section[1] if len(section) > 1 else None
        return sorted(REFERENCE_KINDS[kind].model_fields) if kind in REFERENCE_KINDS else []
    field = Config.model_fields.get(section[0]) if len(section) == 1 else None
    return sorted(getattr(field.annotation, "model_fields", {})) if field else []


def _reject_nonfinite(obj, path: str = "") -> None:
    """TOML allows ``nan`` and ``inf``; no field of auvtrack accepts them."""
    if isinstance(obj, float) and not math.isfinite(obj):
        raise ConfigError(f"{path or 'config'}: must be finite, got {obj}")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _reject_nonfinite(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _reject_nonfinite(v, f"{path}[{i}]")


def _multiple(value: float, step: float) -> bool:
    ratio = value / step
    return round(ratio) >= 1 and abs(ratio - round(ratio)) <= 1e-9 * max(ratio, 1.0)


# --- controller options ------------------------------------------------------------

def _controller_class(kind: str):
    from .controllers import CONTROLLERS
    if not isinstance(kind, str) or kind not in CONTROLLERS:
        raise ConfigError(f"controller.kind: expected one of {sorted(CONTROLLERS)}, got {kind!r}")
    return CONTROLLERS[kind]


def controller_option_names(kind: str) -> dict[str, Any]:
    """Keyword-only options of controller ``kind`` and their defaults (``inspect.Parameter.empty``
    when required)."""
    sig = inspect.signature(_controller_class(kind).__init__)
    return {n: p.default for n, p in sig.parameters.items() if p.kind is p.KEYWORD_ONLY}


def _plain(value):
    """numpy / tuple values -> TOML-friendly Python values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def _check_option_type(kind: str, name: str, value, default) -> None:
    if default is inspect.Parameter.empty or default is None:
        return
    where = f"controller.{name}"
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {value!r}")
    elif isinstance(default, str):
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
    elif _is_number(default) or isinstance(default, (list, tuple, np.ndarray)):
        if isinstance(value, list):
            if not all(_is_number(v) for v in value):
                raise ConfigError(f"{where}: expected numbers, got {value!r}")
        elif not _is_number(value):
            raise ConfigError(f"{where}: expected a number, got {value!r}")


def _make_controller(kind: str, options: dict):
    from .controllers import make_controller
    try:
        return make_controller(kind, **options)
    except ConfigError as exc:
        msg = str(exc)
        if not msg.startswith("controller"):
            msg = f"controller.{msg}"
        raise ConfigError(msg) from None
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"controller ({kind}): {exc}") from None


def _resolve_controller(kind: str, given: dict, time_step: float, tau_max: list,
                        mass: list) -> dict:
    names = controller_option_names(kind)
    sig = inspect.signature(_controller_class(kind).__init__)
    var_kw = any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values())
    for key, value in given.items():
        if key not in names and not var_kw:
            hint = difflib.get_close_matches(key, list(names), n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else ""
            raise ConfigError(f"controller.{key}: unknown option for controller {kind!r}{extra}")
        if key in names:
            _check_option_type(kind, key, value, names[key])
    opts = dict(given)
    if "sample_time" in names:
        opts.setdefault("sample_time", time_step)   # controller sampled every plant step
    if "tau_max" in names:
        opts.setdefault("tau_max", list(tau_max))   # the controller knows the real limits
    if "nominal_inertia" in names:
        opts.setdefault("nominal_inertia", list(mass))  # model-based baselines know M
    ctrl = _make_controller(kind, opts)
    resolved = {n: _plain(d) for n, d in names.items()
                if d is not inspect.Parameter.empty and d is not None}
    resolved.update({k: _plain(v) for k, v in opts.items()})
    settings = ctrl.settings() if hasattr(ctrl, "settings") else {}
    resolved.update({k: _plain(v) for k, v in settings.items() if k in names or var_kw})
    resolved = {k: v for k, v in resolved.items() if v is not None}
    if "sample_time" in resolved and not _multiple(float(resolved["sample_time"]), time_step):
        raise ConfigError(f"controller.sample_time: must be a positive multiple of "
                          f"simulation.time_step ({time_step}), got {resolved['sample_time']}")
    return resolved


# --- public functions --------------------------------------------------------------

def parse_config(data: dict | None = None) -> Config:
    """Validate a config dictionary (as read from TOML) and resolve every default.

    Raises
    ------
    ConfigError
        One line naming the field path and the reason.
    """
    if data is None:
        data = {}
    if isinstance(data, Config):
        return data
    if not isinstance(data, dict):
        raise ConfigError(f"config: expected a table, got {type(data).__name__}")
    _reject_nonfinite(data)
    try:
        cfg = Config.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_pydantic_message(exc.errors()[0])) from None

    sim = cfg.simulation
    if not _multiple(sim.duration, sim.time_step):
        raise ConfigError(f"simulation.duration: must be a multiple of simulation.time_step "
                          f"({sim.time_step}), got {sim.duration}")
    noise = cfg.sensor_noise
    if not noise.stop > noise.start:
        raise ConfigError(f"sensor_noise.stop: must exceed sensor_noise.start ({noise.start}), "
                          f"got {noise.stop}")
    options = _resolve_controller(cfg.controller.kind, cfg.controller.options, sim.time_step,
                                  cfg.vehicle.tau_max, cfg.vehicle.mass)
    name = sim.name or _default_name(cfg)
    return cfg.model_copy(update={
        "controller": cfg.controller.model_copy(update={"options": options}),
        "simulation": sim.model_copy(update={"name": name})})


def _default_name(cfg: Config) -> str:
    paper_like = (cfg.reference == SineConfig() and cfg.vehicle == VehicleConfig()
                  and cfg.initial == InitialConfig())
    base = "paper" if paper_like else cfg.reference.kind
    return f"{base}/{cfg.controller.kind}" + ("+noise" if cfg.sensor_noise.enabled else "")


def read_toml(path) -> dict:
    """Read a TOML file into a plain dict, without validating it.

    Raises :class:`ConfigError` (one line) when the file is missing or not TOML.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: is a directory, expected a TOML file") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text ({exc.reason})") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None


def load_config(path) -> Config:
    """Read and validate a TOML file. Raises :class:`ConfigError` (one line) on any problem."""
    return parse_config(read_toml(path))


def default_config() -> Config:
    """The paper scenario (Section 4) with the proposed controller."""
    return parse_config({})


def build_vehicle(vc: VehicleConfig):
    """The plant of ``[vehicle]``: the preset, with mass and limits overridden when they differ."""
    from .vehicles import Vehicle
    base = _preset_vehicles()[vc.preset]()
    if list(vc.mass) == base.mass.tolist() and list(vc.tau_max) == base.tau_max.tolist():
        return base
    return Vehicle(mass=list(vc.mass), damping=base.damping, disturbance=base.disturbance,
                   tau_max=list(vc.tau_max), name=f"{base.name}, modified")


def build_reference(rc):
    """The reference of ``[reference]`` (angles converted from degrees)."""
    from .references import make_reference
    params = rc.model_dump(exclude={"kind"})
    if "heading_deg" in params:
        params["heading"] = _rad(params.pop("heading_deg"))
    return make_reference(rc.kind, **params)


def _rad(deg: float) -> float:
    # deg / 180 first: exact for the usual fractions, so -22.5 deg == -pi/8 bit for bit
    return float(deg) / 180.0 * math.pi


def build_scenario(config: Config | dict | None = None):
    """The :class:`~auvtrack.Scenario` described by ``config`` (a Config or a raw dict)."""
    from .scenarios import Scenario
    from .sensors import SensorNoise
    cfg = parse_config(config) if not isinstance(config, Config) else config
    sim, ini, sn = cfg.simulation, cfg.initial, cfg.sensor_noise
    noise = (SensorNoise(eta_std=tuple(sn.eta_std), nu_std=tuple(sn.nu_std), start=sn.start,
                         stop=sn.stop) if sn.enabled else None)
    return Scenario(
        vehicle=build_vehicle(cfg.vehicle),
        controller=_make_controller(cfg.controller.kind, dict(cfg.controller.options)),
        reference=build_reference(cfg.reference), duration=sim.duration,
        time_step=sim.time_step,
        initial_position=(ini.position[0], ini.position[1], _rad(ini.heading_deg)),
        initial_velocity=tuple(ini.velocity), sensor_noise=noise, seed=sim.seed,
        record_every=sim.record_every, divergence_bound=sim.divergence_bound, name=sim.name)


# --- TOML output -------------------------------------------------------------------

def _toml_value(v) -> str:
    v = _plain(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _section_lines(title: str, model: BaseModel, values: dict) -> list[str]:
    lines = [f"[{title}]"]
    fields = type(model).model_fields
    for key, value in values.items():
        desc = fields[key].description if key in fields else None
        line = f"{key} = {_toml_value(value)}"
        lines.append(f"{line}  # {desc}" if desc else line)
    return lines


def resolved_toml(config: Config) -> str:
    """The fully resolved config as TOML, every key written, so a run can be repeated."""
    from . import __version__
    cfg = parse_config(config) if not isinstance(config, Config) else config
    out = [f"# auvtrack {__version__}: resolved configuration (every key, every default)", ""]
    for title in ("simulation", "vehicle", "initial", "reference"):
        model = getattr(cfg, title)
        out += _section_lines(title, model, model.model_dump()) + [""]
    ctrl = cfg.controller
    out += _section_lines("controller", ctrl, {"kind": ctrl.kind, **ctrl.options}) + [""]
    for title in ("sensor_noise", "metrics"):
        model = getattr(cfg, title)
        out += _section_lines(title, model, model.model_dump()) + [""]
    return "\n".join(out)
