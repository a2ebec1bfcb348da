"""The benchmark suite, versioned: its vehicles and its scenarios, one declaration each.

A scenario is a config fragment written for the paper AUV (Section 4: 1 m/s, a 4 m sine of
period 7 s, 90 s); each vehicle flies it scaled to what it can fly (:class:`BenchVehicle`).
Scaling multiplies every length by the vehicle's ``scale`` L and every time by its
``time_scale`` T, so every speed by L / T, every acceleration by L / T^2 and every turn
rate by 1 / T: the path keeps its shape and its headings. The run, its IAE start t0 and a
scenario's outage windows stretch by T, and the metrics' lengths (settling band, peak
error bound) shrink by L. CyberShip II (2 N surge, 1.5 N sway, 1.5 N m yaw) flies at L = 0.3
and T = 2 (:data:`VEHICLES`; why: docs/benchmark.md).

Any change to a scenario, a vehicle or the protocol's sizes that changes a number is a new
:data:`SUITE_VERSION`, and the version of each vehicle half it changes
(:attr:`BenchVehicle.version`). The results key each row by its half's version, so rows of
two versions never mix, and a resumed bench of a newer suite keeps the rows of a half
that did not change and runs a changed half again (:mod:`.runner`).

Every scenario runs under its vehicle's loop profile (:attr:`BenchVehicle.profile`:
``"realistic"`` for the paper AUV, ``"basin"``, motion capture in a model basin, for
CyberShip II). :func:`loop_available` says whether the config schema has the loop; an
auvtrack without it runs the ideal loop and leaves the dropout scenario, which needs
``[measurement.pose] outages``, out with its reason (:func:`scenarios`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

from ..config import Config, SimulationConfig
from ..config.loading import DEFAULT_T0
from ..metrics.options import SETTLING_BAND
from ..metrics.rules import MAX_PEAK_ERROR

__all__ = [
    "SUITE_VERSION",
    "BenchVehicle",
    "BenchScenario",
    "VEHICLES",
    "SCENARIOS",
    "loop_available",
    "scenarios",
    "scenario_config",
    "training_config",
]

SUITE_VERSION = "2026.3"
"""The version of the suite: its scenarios, vehicles and protocol sizes. 2026.3: CyberShip
II's half flies on its own time axis (T = 2) under motion-capture sensors (``"basin"``), its
metrics' lengths scaled (the paper AUV's half is unchanged, 2026.2). 2026.2: the tuning
budget is trials per searched option over several sampler seeds (was 30 trials, one seed),
and the tuner's chattering bound is measured after t0 (was over the whole run). Each
vehicle's half also carries the version in which it last changed
(:attr:`BenchVehicle.version`)."""


@dataclass(frozen=True)
class BenchVehicle:
    """A vehicle of the suite: its preset, the scales of every path, its loop and its sea.

    Parameters
    ----------
    name : str
        Its name in the results (also its ``vehicle.preset``).
    scale : float
        L, the factor on every length of a scenario (speeds: L / T).
    waves : dict
        ``[waves]`` of the current-and-waves scenario, sized for the hull.
    rate_limit : list of float
        ``[actuators] rate_limit`` of the thruster-lag scenario [N/s, N/s, N m/s]: 2.5 times
        ``tau_max`` per second, the ratio of examples/actuators.toml (200 N/s for 80 N).
    version : str
        The suite version in which this vehicle's half last changed: its rows are keyed by
        it, so they are kept while it does not change.
    time_scale : float
        T, the factor on every time of a scenario: the run's duration, its IAE start t0, a
        reference's period, an outage window (speeds: L / T). Default 1.
    profile : str
        The ``[loop] profile`` its scenarios run under (``auvtrack.measurement``).
        Default "realistic".
    tune : dict
        ``[tune]`` keys of its studies beside the protocol's sizes; default none (the
        tuner's defaults).
    """

    name: str
    scale: float
    waves: dict
    rate_limit: list
    version: str
    time_scale: float = 1.0
    profile: str = "realistic"
    tune: dict = field(default_factory=dict)


VEHICLES: dict[str, BenchVehicle] = {
    "paper": BenchVehicle(
        "paper",
        1.0,
        # examples/waves.toml: Hs 0.5 m, Tp 5 s, the library's gains for the paper AUV
        {"significant_height": 0.5, "peak_period": 5.0, "direction_deg": 45.0},
        [200.0, 200.0, 12.5],
        version="2026.2",
    ),
    "cybership2": BenchVehicle(
        "cybership2",
        0.3,
        # examples/cybership2_current_waves.toml: a model-basin sea for the 1:70 model
        {
            "significant_height": 0.05,
            "peak_period": 1.5,
            "direction_deg": 45.0,
            "gain": [2.0, 2.0, 0.2],
        },
        [5.0, 3.75, 3.75],
        version="2026.3",
        # T = 2: with the limits lifted PID asked up to 3.61 N of sway and 3.31 N m of yaw
        # (the lawnmower) at T = 1 against limits of 1.5 and 1.5; at T = 2 every path asks
        # at most 1.34 N of sway, and the lawnmower 1.66 N m of yaw where the reference's
        # turn rate steps at each turn's entry (examples/cybership2_suite_limits.py)
        time_scale=2.0,
        # a 1:70 model is run in a basin under motion capture, not under USBL/DVL; under
        # the latter no trial of any controller stayed below the tuner's saturation bound
        profile="basin",
        # the tuner's peak-command bound by the rule of its default 20 (twice the most the
        # library's default gains that track ask on the vehicle's training run, its offset
        # start included): on the paper AUV 2 x 10.3 (backstepping), here 2 x 181 (PID; its
        # 1.5 N of sway against a 1.5 m offset start). With 20, all 270 B-ORL trials broke
        # it, the best of them nothing else (tests/test_bench_suite.py measures the rule)
        tune={"max_command_ratio": 360.0},
    ),
}
"""The suite's vehicles: the paper AUV and CyberShip II (``vehicles/presets.py``)."""


@dataclass(frozen=True)
class BenchScenario:
    """One scenario: a config fragment for the paper AUV and how it scales.

    Parameters
    ----------
    name : str
        Its name in the results and on the leaderboard.
    description : str
        One line for the docs and the report.
    fragment : dict
        Config tables (``[reference]``, ``[current]``, ``[actuators]``...), for the paper AUV.
    lengths : tuple of str
        Dotted keys of the fragment that are lengths (scaled by the vehicle's L).
    uncertainty : dict
        Extra ``[uncertainty]`` of this scenario (beside the suite's initial-state spread).
    needs : str
        What this version of auvtrack must have to run it ("" = nothing; "loop" = the
        realistic loop's measurement model).
    speeds : tuple of str
        Dotted keys that are speeds (scaled by L / T).
    times : tuple of str
        Dotted keys that are times or time windows (scaled by T).
    """

    name: str
    description: str
    fragment: dict
    lengths: tuple = ()
    uncertainty: dict = field(default_factory=dict)
    needs: str = ""
    speeds: tuple = ()
    times: tuple = ()


_SINE = {"kind": "sine", "speed": 1.0, "amplitude": 4.0, "period": 7.0}
_SINE_LENGTHS = ("reference.amplitude",)
_SINE_SPEEDS = ("reference.speed",)
_SINE_TIMES = ("reference.period",)  # y = A sin(t / period): a time constant

SCENARIOS: tuple[BenchScenario, ...] = (
    BenchScenario(
        "sine",
        "the paper's path y = 4 sin(x / 7) at 1 m/s (Section 4)",
        {"reference": dict(_SINE)},
        _SINE_LENGTHS,
        speeds=_SINE_SPEEDS,
        times=_SINE_TIMES,
    ),
    BenchScenario(
        "circle",
        "a circle of radius 10 m at 1 m/s",
        {"reference": {"kind": "circle", "radius": 10.0, "speed": 1.0}},
        ("reference.radius",),
        speeds=("reference.speed",),
    ),
    BenchScenario(
        "figure8",
        "a Gerono figure-8, 12 m half-length, one figure in 90 s",
        {"reference": {"kind": "figure8", "size": 12.0, "period": 90.0}},
        ("reference.size",),
        times=("reference.period",),
    ),
    BenchScenario(
        "lawnmower",
        "three 25 m lines 10 m apart with half-circle turns, 1 m/s",
        {
            "reference": {
                "kind": "lawnmower",
                "line_length": 25.0,
                "spacing": 10.0,
                "turn_radius": 5.0,
                "speed": 1.0,
                "lines": 3,
            }
        },
        ("reference.line_length", "reference.spacing", "reference.turn_radius"),
        speeds=("reference.speed",),
    ),
    BenchScenario(
        "waypoints",
        "a spline through five waypoints (examples/waypoints.toml), 0.8 m/s",
        {
            "reference": {
                "kind": "waypoints",
                "waypoints": [[0.0, 0.0], [20.0, 0.0], [35.0, 15.0], [35.0, 35.0], [15.0, 45.0]],
                "speed": 0.8,
            }
        },
        ("reference.waypoints",),
        speeds=("reference.speed",),
    ),
    BenchScenario(
        # the step: a 90-degree corner, the sharpest change the waypoint reference gives (its
        # spline rounds the corner over about one waypoint spacing); a line reference has no
        # lateral offset to step
        "corner",
        "a step of the reference: waypoints with a 90-degree corner after 25 m, 1 m/s",
        {
            "reference": {
                "kind": "waypoints",
                "waypoints": [[0.0, 0.0], [25.0, 0.0], [25.0, 25.0], [25.0, 90.0]],
                "speed": 1.0,
            }
        },
        ("reference.waypoints",),
        speeds=("reference.speed",),
    ),
    BenchScenario(
        "current-waves",
        "the paper's path in a 0.3 m/s current across it, with waves (JONSWAP)",
        {
            "reference": dict(_SINE),
            "current": {"speed": 0.3, "direction_deg": 90.0},
            "waves": {},  # the vehicle's sea (BenchVehicle.waves)
        },
        _SINE_LENGTHS,
        speeds=(*_SINE_SPEEDS, "current.speed"),
        times=_SINE_TIMES,
    ),
    BenchScenario(
        "model-error",
        "the paper's path with the plant's mass and damping off by up to 20 % (controllers "
        "keep the nominal model)",
        {"reference": dict(_SINE)},
        _SINE_LENGTHS,
        {
            "mass_scale": {"dist": "uniform", "low": 0.8, "high": 1.2},
            "damping_scale": {"dist": "uniform", "low": 0.8, "high": 1.2},
        },
        speeds=_SINE_SPEEDS,
        times=_SINE_TIMES,
    ),
    BenchScenario(
        "dropout",
        "the paper's path with the position and heading measurement lost for 2 s (12-14 s, "
        "after t0)",
        {
            "reference": dict(_SINE),
            "measurement": {"pose": {"outages": [[12.0, 14.0]]}},
        },
        _SINE_LENGTHS,
        needs="loop",
        speeds=_SINE_SPEEDS,
        times=(*_SINE_TIMES, "measurement.pose.outages"),
    ),
    BenchScenario(
        "thruster-lag",
        "the paper's path with a 0.2 s first-order thrust lag and a rate limit of 2.5 tau_max/s",
        {
            "reference": dict(_SINE),
            # a thruster's lag is the hardware's, not the path's: not scaled by T
            "actuators": {"time_constant": [0.2, 0.2, 0.2]},  # rate_limit: the vehicle's
        },
        _SINE_LENGTHS,
        speeds=_SINE_SPEEDS,
        times=_SINE_TIMES,
    ),
)
"""Every scenario of :data:`SUITE_VERSION`, in leaderboard order."""

DURATION = 90.0
"""Simulated time of a full-size run of the paper AUV [s], the paper's (a vehicle's run lasts
T times it)."""

INITIAL = {"position": [-2.0, 5.0], "heading_deg": -22.5}
"""The paper's initial state (Section 4), for the paper AUV; scaled like the paths."""

SPREAD = {
    "initial_x": (-3.0, -1.0),
    "initial_y": (4.0, 6.0),
    "initial_heading_deg": (-45.0, 0.0),
}
"""Every sample's initial state: uniform in these bounds (lengths scaled by the vehicle),
so that held-out samples differ even in calm water."""


def loop_available() -> bool:
    """Whether this auvtrack's config has the realistic loop (``[loop]``, ``[measurement]``)."""
    return "loop" in Config.model_fields and "measurement" in Config.model_fields


def scenarios(*, realistic: bool | None = None) -> tuple[list[BenchScenario], dict[str, str]]:
    """The scenarios this auvtrack can run, and those it leaves out with the reason.

    ``realistic`` (default :func:`loop_available`) says whether the realistic loop exists.
    """
    loop = loop_available() if realistic is None else realistic
    kept, left = [], {}
    for sc in SCENARIOS:
        if sc.needs == "loop" and not loop:
            left[sc.name] = (
                "needs [measurement.pose] outages of the realistic loop (issue 16 §1), not in "
                "this version of auvtrack"
            )
        else:
            kept.append(sc)
    return kept, left


def _set(data: dict, dotted: str, factor: float) -> None:
    *path, last = dotted.split(".")
    node = data
    for p in path:
        node = node[p]
    node[last] = _scaled(node[last], factor)


def _scaled(value, factor: float):
    if isinstance(value, list):
        return [_scaled(v, factor) for v in value]
    return float(value) * factor


def _merge(base: dict, extra: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _paper_t0(duration: float) -> float:
    """The IAE start the paper AUV's run of ``duration`` [s] gets by default (the config's
    rule: 10 s when that leaves two recorded samples, else 0)."""
    sim = SimulationConfig()
    latest = duration - sim.time_step * sim.record_every
    return DEFAULT_T0 if DEFAULT_T0 <= latest * (1 + 1e-12) else 0.0


def _metrics(vehicle: BenchVehicle, duration: float) -> dict:
    """``[metrics]`` of a vehicle whose scales are not 1: the paper AUV's IAE start t0 for a
    run of ``duration`` stretched by T (so a short run's is 0 as the paper AUV's is, not a
    t0 beyond its end), the settling band's and the peak-error bound's lengths shrunk by L
    (the paper AUV's half writes none: its values are the defaults)."""
    out: dict = {}
    if vehicle.time_scale != 1.0:
        out["t0"] = _paper_t0(float(duration)) * vehicle.time_scale
    if vehicle.scale != 1.0:
        x, y, psi_deg = SETTLING_BAND
        out["settling_band"] = [x * vehicle.scale, y * vehicle.scale, psi_deg]
        out["max_peak_error"] = MAX_PEAK_ERROR * vehicle.scale
    return out


def _spread(vehicle: BenchVehicle) -> dict:
    out = {}
    for name, (lo, hi) in SPREAD.items():
        f = 1.0 if name.endswith("_deg") else vehicle.scale
        out[name] = {"dist": "uniform", "low": lo * f, "high": hi * f}
    return out


def scenario_config(
    scenario: BenchScenario,
    vehicle: BenchVehicle,
    *,
    duration: float = DURATION,
    realistic: bool | None = None,
) -> dict:
    """The campaign data of one scenario on one vehicle (without ``[campaign]``).

    A run config (``[simulation]``, ``[vehicle]``, ``[initial]``, the fragment scaled to
    the vehicle, the vehicle's loop profile when auvtrack has the loop) plus
    ``[uncertainty]``. ``duration`` is the paper AUV's: the run lasts ``duration`` times the
    vehicle's T. ``realistic=False`` runs the ideal loop.
    """
    loop = loop_available() if realistic is None else realistic
    frag = copy.deepcopy(scenario.fragment)
    for keys, factor in (
        (scenario.lengths, vehicle.scale),
        (scenario.speeds, vehicle.scale / vehicle.time_scale),
        (scenario.times, vehicle.time_scale),
    ):
        for key in keys:
            _set(frag, key, factor)
    if "waves" in frag:
        frag["waves"] = {**vehicle.waves, **frag["waves"]}
    if "actuators" in frag:
        frag["actuators"].setdefault("rate_limit", list(vehicle.rate_limit))
    data = {
        "simulation": {"duration": float(duration) * vehicle.time_scale},
        "vehicle": {"preset": vehicle.name},
        "initial": {
            "position": _scaled(INITIAL["position"], vehicle.scale),
            "heading_deg": INITIAL["heading_deg"],
        },
    }
    data = _merge(data, frag)
    metrics = _metrics(vehicle, duration)
    if metrics:
        data["metrics"] = metrics
    if loop:
        data = _merge(data, {"loop": {"profile": vehicle.profile}})
    data["uncertainty"] = {**_spread(vehicle), **copy.deepcopy(scenario.uncertainty)}
    return data


def training_config(
    vehicle: BenchVehicle, *, duration: float = DURATION, realistic: bool | None = None
) -> dict:
    """The data every controller is tuned on for ``vehicle``: the paper's path with the
    model error of the "model-error" scenario and the initial-state spread, drawn from the
    training stream (no held-out sample is ever seen while tuning)."""
    model_error = next(s for s in SCENARIOS if s.name == "model-error")
    return scenario_config(model_error, vehicle, duration=duration, realistic=realistic)
