"""Reading, validating and resolving a config, and building the Scenario it describes."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from .._validation import ConfigError, steps
from ..io import NotReadable, read_regular
from ..measurement import realistic_actuators
from ..options.docs import PLANT_KEYS
from ..scenarios import Scenario
from ..sensors import SensorNoise
from ..sim.simulate import check_run_size
from .controller import (
    _controller_class,
    _make_controller,
    _resolve_options,
    resolve_controller_files,
)
from .current import build_current, check_current
from .effects import effect_settings
from .environment import build_environment, resolve_files
from .errors import _pydantic_message, _reject_nonfinite
from .fields import _plain, _rad
from .inert import current_acts, warn_implicit_preset, warn_inert, warn_nominal
from .limits import MAX_FILE_BYTES
from .loop import apply_profile, build_measurement
from .reference import SineConfig, build_reference, resolve_paths, resolve_reference
from .sections import Config, InitialConfig
from .thrusters import (
    build_thrusters,
    check_thruster_lags,
    default_tau_max,
    parse_thrusters,
    warn_unactuated,
)
from .vehicle import (
    NO_PRESET,
    VehicleConfig,
    build_vehicle,
    check_required,
    check_vehicle,
    preset_for,
)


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
    # [thrusters] / [[thrusters]] is validated on its own (a table or a list of tables);
    # the box of eq. (2) defaults to the layout's attainable box
    thrusters = parse_thrusters(data.get("thrusters"))
    layout = build_thrusters(thrusters)
    data = {k: v for k, v in data.items() if k != "thrusters"}
    if layout is not None:
        data = default_tau_max(data, layout)
    act = data.get("actuators")
    # before pydantic, which would prefix the section to the one line naming the key
    check_required(
        data.get("vehicle"), ("tau_max",) if isinstance(act, dict) and "tau_max" in act else ()
    )
    presets: dict = {}  # each preset this parse reads, built once (vehicle.preset_for)
    try:
        cfg = Config.model_validate(data, context={"presets": presets})
    except ValidationError as exc:
        raise ConfigError(_pydantic_message(exc.errors()[0])) from None
    if layout is not None:
        if cfg.actuators != type(cfg.actuators)() and not _profile_filled(cfg):
            raise ConfigError(
                "actuators: the thrusters have their own dynamics (time_constant, "
                "rate_limit per [[thrusters]]); leave [actuators] out with [thrusters]"
            )
        check_thruster_lags(layout, cfg.simulation.time_step)
        cfg = cfg.model_copy(update={"thrusters": thrusters})

    # the plant, built once: its check, and what a nominal = "plant" controller is told
    plant = check_vehicle(cfg.vehicle, preset_for(cfg.vehicle.preset, presets))
    sim = cfg.simulation
    check_current(cfg.current, sim.time_step)
    # a countable number of steps that fits in memory, before anything is allocated
    check_run_size(
        sim.duration,
        sim.time_step,
        sim.record_every,
        n_thrusters=0 if layout is None else layout.r,
        field="simulation.duration",
        step_name="simulation.time_step",
    )
    noise = cfg.sensor_noise
    if not noise.stop > noise.start:
        raise ConfigError(
            f"sensor_noise.stop: must exceed sensor_noise.start ({noise.start}), got {noise.stop}"
        )
    # the loop profile fills the keys not given (controller period, sensors, thrusters)
    cfg, given_options = apply_profile(
        cfg, cfg.controller.options, "sample_time" in _controller_class(cfg.controller.kind).options
    )
    options = _resolve_controller(
        cfg.controller.kind,
        given_options,
        sim.time_step,
        cfg.vehicle.tau_max,
        cfg.vehicle.mass,
        cfg.vehicle.preset,
        plant,
    )
    sample_time = options.get("sample_time")
    if sample_time is not None and sample_time > sim.duration:
        raise ConfigError(
            f"controller.sample_time: must not exceed simulation.duration "
            f"({sim.duration:g} s), got {sample_time:g}"
        )
    measurement = build_measurement(cfg.measurement)
    if measurement is not None:  # a rate above the plant's refused, an idle outage warned
        measurement.check(sim.duration, sim.time_step)
    t0 = _resolve_t0(cfg.metrics.t0, sim.duration, sim.time_step * sim.record_every)
    wv = cfg.waves
    if wv.enabled and not wv.max_frequency > wv.min_frequency:
        raise ConfigError(
            f"waves.max_frequency: must exceed waves.min_frequency "
            f"({wv.min_frequency}), got {wv.max_frequency}"
        )
    _check_lags(cfg.actuators.time_constant, sim.time_step)
    if cfg.disturbance.enabled:
        # read and check the series now, before any work: one line naming file and line
        build_environment(cfg.waves, cfg.disturbance, cfg.actuators).check(sim.duration)
    name = sim.name or _default_name(cfg, presets)
    reference = resolve_reference(cfg.reference, sim.duration)
    out = cfg.model_copy(
        update={
            "controller": cfg.controller.model_copy(update={"options": options}),
            "simulation": sim.model_copy(update={"name": name}),
            "reference": reference,
            "metrics": cfg.metrics.model_copy(update={"t0": t0}),
        }
    )
    warn_inert(out)  # keys that cannot act on this run, by name, before it starts
    # a channel the controller commands and the vehicle cannot actuate, by name
    warn_unactuated(out, _controller_class(cfg.controller.kind))
    warn_implicit_preset(data.get("vehicle"))  # which preset an unnamed [vehicle] inherits
    base = preset_for(cfg.vehicle.preset, presets)
    if "nominal" not in cfg.controller.options and options.get("nominal") not in (None, "plant"):
        # a modified preset: the controller's model stays the preset's (a model-error
        # study on purpose, or not), so the user is told once which model it assumes
        # (a vehicle whose limits alone differ, e.g. its thrusters' box, has the same model)
        if base is not None and plant is not base and not np.array_equal(plant.params, base.params):
            warn_nominal(cfg.controller.kind, options["nominal"])
    return out


def _profile_filled(cfg: Config) -> bool:
    """Whether ``[actuators]`` holds what the loop profile fills in (a resolved config read
    back; "realistic" and "basin" fill the same thrusters): with thrusters it is not used,
    their own dynamics are."""
    if cfg.loop.profile == "ideal":
        return False
    filled = realistic_actuators(cfg.vehicle.tau_max)
    return cfg.actuators == type(cfg.actuators).model_validate(filled)


def _check_lags(time_constant: list, time_step: float) -> None:
    """ConfigError naming ``actuators.time_constant`` for a lag shorter than the plant step.

    The lag is integrated with the vehicle by the fixed RK4 step, whose factor for
    tau' = (target - tau) / T is stable only for h / T < 2.79; a lag shorter than the step
    is not resolved by it at all (refused rather than run: it once read as the controller
    diverging). 0 is no lag; a shorter lag needs a smaller ``simulation.time_step``.
    """
    for i, tc in enumerate(time_constant):
        if 0 < tc < time_step * (1 - 1e-12):
            raise ConfigError(
                f"actuators.time_constant[{i}]: must be 0 (no lag) or at least the plant "
                f"step (simulation.time_step = {time_step:g} s), which cannot resolve a "
                f"shorter lag; got {tc:g}"
            )


DEFAULT_T0 = 10.0
"""IAE start [s] when ``metrics.t0`` is not given (the paper's Table 1)."""


def _resolve_t0(t0: float | None, duration: float, spacing: float) -> float:
    """``metrics.t0``: given, it must leave two recorded samples before the end of the run;
    not given, it is 10 s when that leaves two samples, else 0 (a short run's IAE is then
    over the whole run rather than empty)."""
    latest = duration - spacing  # the last t0 that still leaves two samples
    if t0 is None:
        return DEFAULT_T0 if DEFAULT_T0 <= latest * (1 + 1e-12) else 0.0
    if t0 > latest * (1 + 1e-12):
        raise ConfigError(
            f"metrics.t0: must leave two samples before the end of the run, "
            f"i.e. be at most {latest:g} s (simulation.duration {duration:g} s), "
            f"got {t0:g}"
        )
    return float(t0)


def _default_name(cfg: Config, presets: dict | None = None) -> str:
    """The run's label from its settings; ``presets`` is the parse's preset cache (the
    default vehicle compared against is the paper preset, built no second time)."""
    paper_like = (
        cfg.reference == SineConfig()
        and cfg.vehicle.preset == "paper"
        and cfg.vehicle == VehicleConfig.model_validate({}, context={"presets": presets})
        and cfg.initial == InitialConfig()
    )
    base: str = "paper" if paper_like else cfg.reference.kind
    if cfg.vehicle.preset == NO_PRESET:
        base += "-custom"
    elif cfg.vehicle.preset != "paper":
        base += f"-{cfg.vehicle.preset}"
    extras = [
        label
        for label, on in (
            ("noise", cfg.sensor_noise.enabled),
            ("current", current_acts(cfg.current)),  # a calm one with a direction: none
            ("waves", cfg.waves.enabled),
            ("disturbance", cfg.disturbance.enabled),
            (cfg.loop.profile, cfg.loop.profile != "ideal"),  # "realistic", "basin"
        )
        if on
    ]
    return f"{base}/{cfg.controller.kind}" + "".join(f"+{e}" for e in extras)


def read_toml(path) -> dict:
    """Read a TOML file into a plain dict, without validating it.

    A relative ``[reference] path``, ``[disturbance] path`` or controller file (the mlp's
    ``policy_file``, also in ``[campaign.options.*]``) is made absolute against the file's
    folder, so a run, sweep, campaign or tuning of the file reads the same one.
    Only a regular file is read: a FIFO or a device is refused before it is
    opened for reading (reading one could block forever or never end), and so
    is a file larger than 10 MiB. A UTF-8 byte-order mark is accepted.
    Raises :class:`ConfigError` (one line) when the file is missing, not a
    regular file, not UTF-8 or not TOML.
    """
    path = Path(path)
    try:
        raw = read_regular(path, max_bytes=MAX_FILE_BYTES)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except (IsADirectoryError, NotReadable) as exc:
        reason = "is a directory" if isinstance(exc, IsADirectoryError) else str(exc)
        raise ConfigError(f"{path}: {reason}, expected a TOML file") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8-sig")  # -sig: a leading byte-order mark is not TOML
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text ({exc.reason})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None
    # the file's own folder, whoever reads it (run, sweep, campaign, tune)
    folder = path.resolve().parent
    return resolve_controller_files(resolve_files(resolve_paths(data, path.parent), folder), folder)


def load_config(path) -> Config:
    """Read and validate a TOML file. Raises :class:`ConfigError` (one line) on any problem."""
    return parse_config(read_toml(path))


def default_config() -> Config:
    """The paper scenario (Section 4) with the proposed controller."""
    return parse_config({})


def build(config: Config | dict | None = None) -> Scenario:
    """The :class:`~auvtrack.Scenario` described by ``config`` (a Config or a raw dict).

    Each object is made once from the resolved spec: one vehicle (its preset built once),
    one controller from the resolved options, told the plant only when its ``nominal`` is
    ``"plant"``, one reference, current and environment. A raw dict is parsed first.
    """
    cfg = parse_config(config) if not isinstance(config, Config) else config
    sim, ini, sn = cfg.simulation, cfg.initial, cfg.sensor_noise
    noise = (
        SensorNoise(
            eta_std=np.asarray(sn.eta_std, dtype=float),
            nu_std=np.asarray(sn.nu_std, dtype=float),
            start=sn.start,
            stop=sn.stop,
            hold=sn.hold,
            correlation_time=sn.correlation_time,
        )
        if sn.enabled
        else None
    )
    vehicle = build_vehicle(cfg.vehicle)
    controller = _make_controller(cfg.controller.kind, dict(cfg.controller.options))
    if getattr(controller, "nominal", None) == "plant":
        controller.bind_plant(vehicle)  # its own object: the Scenario needs no bound copy
    return Scenario(
        vehicle=vehicle,
        controller=controller,
        reference=build_reference(cfg.reference),
        duration=sim.duration,
        time_step=sim.time_step,
        initial_position=(ini.position[0], ini.position[1], _rad(ini.heading_deg)),
        initial_velocity=tuple(ini.velocity),
        sensor_noise=noise,
        current=build_current(cfg.current),
        environment=build_environment(
            cfg.waves,
            cfg.disturbance,
            cfg.actuators,
            effect_settings(cfg),
            thrusters=build_thrusters(cfg.thrusters),
        ),
        seed=sim.seed,
        record_every=sim.record_every,
        divergence_bound=sim.divergence_bound,
        name=sim.name,
        measurement=build_measurement(cfg.measurement),
    )


build_scenario = build
"""The former name of :func:`build`."""


def _resolve_controller(
    kind: str,
    given: dict,
    time_step: float,
    tau_max: list,
    mass: list,
    preset: str = "paper",
    vehicle=None,
) -> dict:
    """Every option of controller ``kind``, checked; plant-describing ones default to the plant.

    ``preset`` is ``[vehicle] preset``, the default of a model-based controller's ``nominal``
    (``"plant"`` for ``preset = "none"``: a vehicle given by its coefficients is its own
    best model, never the paper AUV's); ``vehicle`` (the built plant) is what a
    ``nominal = "plant"`` controller is told, so the resolved options show the nominal
    inertia it uses.
    """
    options = _controller_class(kind).options
    for key in given:
        if key not in options:
            raise ConfigError(f"controller.{options.unknown_message(key, kind)}")
    # options that describe the plant default to the plant's values
    nominal = "plant" if preset == NO_PRESET else preset
    plant = {
        "time_step": time_step,
        "tau_max": list(tau_max),
        "mass": list(mass),
        "preset": nominal,
    }
    opts = dict(given)
    from_plant = {}  # option -> the plant key it was taken from, for the error's name
    for opt in options:
        if opt.plant is not None and opt.name not in given:
            opts[opt.name] = plant[opt.plant]
            from_plant[opt.name] = PLANT_KEYS[opt.plant]
    # the class resolves the options, no object made: the declared checks (Option.check,
    # the same the [controller] schema's model runs) and its derive() hooks, the rules its
    # setup() applies: derived defaults the resolved config records (pid's tracking_time,
    # mlp's sample_time read from its policy file, a model-based controller's
    # nominal_inertia from its nominal model or this plant) and checks across options that
    # must fail here, not at build (RBF basis sizes, l-orl's Riccati solution, which the
    # build's controller reuses, a policy that does not import). build() makes the one object.
    try:
        settings = _resolve_options(kind, opts, vehicle)
    except ConfigError as exc:
        msg = str(exc)
        for name, key in from_plant.items():
            if msg.startswith(f"controller.{name}:"):
                # the user wrote the plant's key, not this option: name what they wrote
                raise ConfigError(
                    f"{key}{msg.removeprefix(f'controller.{name}')} (as the {kind} "
                    f"controller's {name})"
                ) from None
        raise
    resolved = {k: _plain(v) for k, v in settings.items() if v is not None}
    if "sample_time" in resolved:
        steps(
            "controller.sample_time",
            resolved["sample_time"],
            time_step,
            step_name="simulation.time_step",
        )
    return resolved
