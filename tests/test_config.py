"""auvtrack.config and auvtrack.conditions: schema, defaults, errors, round trip."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.conditions import all_pass
from auvtrack.config import (
    Config,
    build_scenario,
    check_conditions,
    default_config,
    load_config,
    parse_config,
    resolved_toml,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _same_scenario(a, b):
    assert a.describe() == b.describe()
    assert np.array_equal(a.vehicle.params, b.vehicle.params)
    assert np.array_equal(a.controller.params_vector(), b.controller.params_vector())
    assert a.reference == b.reference
    assert a.initial_position == b.initial_position  # describe() also covers the noise


# --- defaults and examples -----------------------------------------------------------


def test_default_config_values():
    c = default_config()
    assert isinstance(c, Config)
    assert c.simulation.duration == 90.0
    assert c.simulation.time_step == 0.001
    assert c.simulation.seed == 0
    assert c.simulation.name == "paper/proposed"
    assert c.vehicle.mass == [25.8, 24.6612, 2.76]
    assert c.vehicle.tau_max == [80.0, 80.0, 5.0]
    assert c.initial.position == [-2.0, 5.0]
    assert c.initial.heading_deg == -22.5
    assert c.reference.kind == "sine"
    assert (c.reference.speed, c.reference.amplitude, c.reference.period) == (1.0, 4.0, 7.0)
    opts = c.controller.options
    assert c.controller.kind == "proposed"
    assert opts["feedback_gain"] == 6.0
    assert opts["filter_gain"] == [1.2, 1.2, 1.2]
    assert opts["eso_beta1"] == [6.0] * 3 and opts["eso_beta3"] == [16.0] * 3
    assert opts["aux_gain"] == [30.0] * 3
    assert (opts["critic_rate"], opts["actor_rate"], opts["discount"]) == (0.1, 0.3, 0.6)
    assert opts["n_neurons"] == 12
    assert opts["sample_time"] == 0.001 and opts["tau_max"] == [80.0, 80.0, 5.0]
    assert c.sensor_noise.enabled is False
    assert c.sensor_noise.eta_std == [0.1, 0.1, 0.02]
    assert c.metrics.t0 == 10.0


def test_default_builds_exactly_the_paper_scenario():
    sc = build_scenario(default_config())
    _same_scenario(sc, auvtrack.scenarios.paper())
    assert sc.initial_position[2] == -math.pi / 8  # -22.5 deg, bit for bit
    assert sc.sensor_noise is None


def test_paper_example_equals_defaults():
    c = load_config(EXAMPLES / "paper.toml")
    assert c == default_config()
    _same_scenario(build_scenario(c), auvtrack.scenarios.paper())


def test_paper_example_writes_every_key():
    """examples/paper.toml spells out every key of the resolved config."""
    written = tomllib.loads((EXAMPLES / "paper.toml").read_text())
    resolved = tomllib.loads(resolved_toml(default_config()))
    assert written == resolved


def test_noise_example_is_remark6():
    c = load_config(EXAMPLES / "noise.toml")
    assert c.sensor_noise.enabled is True
    sc = build_scenario(c)
    ref = auvtrack.scenarios.paper(sensor_noise=True)
    assert sc.describe() == ref.describe()
    assert np.array_equal(sc.sensor_noise.eta_std, [0.1, 0.1, 0.02])
    assert (sc.sensor_noise.start, sc.sensor_noise.stop) == (50.0, 55.0)


def test_circle_example():
    c = load_config(EXAMPLES / "circle.toml")
    sc = build_scenario(c)
    assert isinstance(sc.reference, auvtrack.references.CircleReference)
    assert sc.reference.radius == 10.0
    assert sc.controller.feedback_gain == 8.0
    assert sc.initial_position == (-2.0, 3.0, 0.0)
    assert sc.duration == 60.0
    assert c.simulation.name == "circle/proposed"


@pytest.mark.parametrize("name", ["paper.toml", "noise.toml", "circle.toml"])
def test_resolved_round_trip(name):
    c = load_config(EXAMPLES / name)
    again = parse_config(tomllib.loads(resolved_toml(c)))
    assert again == c
    assert build_scenario(again).describe() == build_scenario(c).describe()


def test_round_trip_with_overrides(tmp_path):
    raw = {
        "simulation": {"duration": 3.0, "time_step": 0.002, "seed": 7, "record_every": 5},
        "vehicle": {"mass": [30.0, 30.0, 3.0], "tau_max": [50, 50, 4]},
        "reference": {"kind": "line", "speed": 0.5, "heading_deg": 30.0},
        "controller": {"feedback_gain": 7, "filter_gain": 1.5, "sample_time": 0.004},
        "sensor_noise": {"enabled": True, "nu_std": [0.01, 0.01, 0.001], "start": 0.5, "stop": 2.0},
        "metrics": {"t0": 1.0},
    }
    c = parse_config(raw)
    path = tmp_path / "resolved.toml"
    path.write_text(resolved_toml(c))
    assert load_config(path) == c
    sc = build_scenario(c)
    assert sc.vehicle.mass.tolist() == [30.0, 30.0, 3.0]
    assert sc.tau_max == (50.0, 50.0, 4.0)
    assert sc.controller.tau_max.tolist() == [50.0, 50.0, 4.0]  # follows the vehicle
    assert sc.controller.sample_time == 0.004
    assert sc.controller.filter_gain.tolist() == [1.5, 1.5, 1.5]
    assert sc.reference.heading == pytest.approx(math.pi / 6)
    assert sc.seed == 7 and sc.record_every == 5 and sc.time_step == 0.002
    assert c.simulation.name == "line/proposed+noise"


@pytest.mark.parametrize("hold", [0.05, 1, "controller", "step"])
def test_noise_bandwidth_reaches_the_scenario(hold):
    c = parse_config({"sensor_noise": {"enabled": True, "hold": hold, "correlation_time": 0.2}})
    sn = build_scenario(c).sensor_noise
    assert sn.hold == (hold if isinstance(hold, str) else float(hold))
    assert sn.correlation_time == 0.2
    assert parse_config(tomllib.loads(resolved_toml(c))) == c


def test_partial_section_keeps_other_defaults():
    c = parse_config({"controller": {"feedback_gain": 8.0}, "reference": {"amplitude": 3.0}})
    assert c.controller.options["feedback_gain"] == 8.0
    assert c.controller.options["actor_rate"] == 0.3
    assert c.reference.kind == "sine" and c.reference.amplitude == 3.0
    assert c.reference.period == 7.0


def test_integers_accepted_for_floats():
    c = parse_config({"simulation": {"duration": 2}, "initial": {"position": [0, 0]}})
    assert c.simulation.duration == 2.0 and isinstance(c.simulation.duration, float)
    assert build_scenario(c).initial_position[:2] == (0.0, 0.0)


# --- errors --------------------------------------------------------------------------

BAD = [
    ({"simulation": {"time_step": -0.001}}, "simulation.time_step: must be positive, got -0.001"),
    ({"simulation": {"time_step": 0}}, "simulation.time_step: must be positive"),
    ({"simulation": {"duration": -1.0}}, "simulation.duration: must be positive"),
    (
        {"simulation": {"duration": 1.0005}},
        "simulation.duration: must be a positive multiple of simulation.time_step",
    ),
    ({"simulation": {"duration": float("nan")}}, "simulation.duration: must be finite"),
    ({"simulation": {"time_step": float("inf")}}, "simulation.time_step: must be finite"),
    ({"simulation": {"seed": -1}}, "simulation.seed: must be non-negative"),
    ({"simulation": {"seed": 1.5}}, "simulation.seed: expected an integer"),
    ({"simulation": {"record_every": 0}}, "simulation.record_every"),
    ({"simulation": {"divergence_bound": 0.0}}, "simulation.divergence_bound: must be positive"),
    ({"simulation": {"time_step": "0.01"}}, "simulation.time_step: expected a number"),
    (
        {"simulation": {"tme_step": 0.01}},
        "simulation.tme_step: unknown key; did you mean 'time_step'",
    ),
    ({"simulation": 3}, "simulation: expected a table"),
    ({"plant": {}}, "plant: unknown key"),
    ({"duration": 90.0}, "duration: unknown key at the top level; it belongs in [simulation]"),
    ({"reference": 3}, "reference: expected a table"),
    ({"vehicle": {"tau_max": [80, 80]}}, "vehicle.tau_max: expected 3 values, got 2"),
    ({"vehicle": {"tau_max": [80, -1, 5]}}, "vehicle.tau_max[1]: must be non-negative"),
    ({"vehicle": {"mass": [25.8, 24.6, float("inf")]}}, "vehicle.mass[2]: must be finite"),
    ({"vehicle": {"preset": "boat"}}, "vehicle.preset"),
    ({"initial": {"position": [1.0, 2.0, 3.0]}}, "initial.position: expected 2 values, got 3"),
    ({"initial": {"velocity": [0.0, 0.0]}}, "initial.velocity: expected 3 values, got 2"),
    ({"initial": {"velocity": [1, "a", 3]}}, "initial.velocity[1]: expected a number"),
    ({"initial": {"heading_deg": True}}, "initial.heading_deg: expected a number"),
    ({"initial": {"heading": 0.0}}, "initial.heading: unknown key; did you mean 'heading_deg'"),
    (
        {"reference": {"kind": "spiral"}},
        "reference.kind: expected one of ['circle', 'csv', 'figure8', 'lawnmower', 'line', "
        "'sine', 'waypoints']",
    ),
    ({"reference": {"kind": "circle", "radius": -1}}, "reference.radius: must be positive"),
    ({"reference": {"kind": "circle", "amplitude": 1}}, "reference.amplitude: unknown key"),
    ({"reference": {"period": float("nan")}}, "reference.period: must be finite"),
    ({"controller": {"kind": "nope"}}, "controller.kind: expected one of"),
    ({"controller": {"foo": 1}}, "controller.foo: unknown option for controller 'proposed'"),
    (
        {"controller": {"feedbak_gain": 1}},
        "controller.feedbak_gain: unknown option for "
        "controller 'proposed'; did you mean 'feedback_gain'",
    ),
    ({"controller": {"feedback_gain": -1}}, "controller.feedback_gain: must be positive"),
    ({"controller": {"feedback_gain": "6"}}, "controller.feedback_gain: expected a number"),
    ({"controller": {"feedback_gain": float("inf")}}, "controller.feedback_gain: must be finite"),
    ({"controller": {"filter_gain": [1.0, 2.0]}}, "controller.filter_gain: expected 3 values"),
    (
        {"controller": {"eso_beta1": [6.0, float("nan"), 6.0]}},
        "controller.eso_beta1[1]: must be finite",
    ),
    ({"controller": {"exploration": 1}}, "controller.exploration: expected true or false"),
    ({"controller": {"aux_update": "rk4"}}, "controller.aux_update: expected one of"),
    ({"controller": {"tau_max": [80, 80, -1]}}, "controller.tau_max: values must be non-negative"),
    (
        {"controller": {"sample_time": 0.0015}},
        "controller.sample_time: must be a positive multiple of simulation.time_step (0.001)",
    ),
    ({"controller": {"sample_time": -0.001}}, "controller.sample_time"),
    ({"sensor_noise": {"start": 60.0}}, "sensor_noise.stop: must exceed sensor_noise.start"),
    ({"sensor_noise": {"stop": float("inf")}}, "sensor_noise.stop: must be finite"),
    (
        {"sensor_noise": {"eta_std": [0.1, -0.1, 0.0]}},
        "sensor_noise.eta_std[1]: must be non-negative",
    ),
    ({"sensor_noise": {"eta_std": [0.1, 0.1]}}, "sensor_noise.eta_std: expected 3 values"),
    ({"sensor_noise": {"enabled": "yes"}}, "sensor_noise.enabled: expected true or false"),
    ({"sensor_noise": {"hold": 0}}, "sensor_noise.hold: must be positive, got 0"),
    # hold is declared as a number [s] that may be one of the names (Option.names): the
    # message is that declaration's, the same for every such key
    ({"sensor_noise": {"hold": "sample"}}, "sensor_noise.hold: expected a number [s] or one of"),
    ({"sensor_noise": {"hold": True}}, "sensor_noise.hold: expected a number [s] or one of"),
    ({"sensor_noise": {"hold": 1e-12}}, "sensor_noise.hold: must be at least 1e-09 s, got 1e-12"),
    (
        {"sensor_noise": {"correlation_time": -0.1}},
        "sensor_noise.correlation_time: must be non-negative",
    ),
    ({"metrics": {"t0": -1.0}}, "metrics.t0: must be non-negative"),
    ({"metrics": {"t": 1.0}}, "metrics.t: unknown key; did you mean 't0'"),
]


@pytest.mark.parametrize(
    "raw, message", BAD, ids=[m.split(":")[0] + str(i) for i, (_, m) in enumerate(BAD)]
)
def test_bad_input_names_the_field(raw, message):
    with pytest.raises(ConfigError) as info:
        parse_config(raw)
    text = str(info.value)
    assert message in text
    assert "\n" not in text


def test_errors_raised_before_building_anything():
    """A bad config fails in parse_config; no controller is built from it by build_scenario."""
    with pytest.raises(ConfigError, match="simulation.time_step"):
        build_scenario({"simulation": {"time_step": -1.0}})


def test_malformed_toml_reports_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[simulation]\nduration = 2.0\ntime_step = = 0.1\n")
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert "invalid TOML" in str(info.value)
    assert "line 3" in str(info.value)
    assert str(path) in str(info.value)


def test_toml_nan_and_inf_literals_rejected(tmp_path):
    path = tmp_path / "nan.toml"
    path.write_text("[initial]\nheading_deg = nan\n")
    with pytest.raises(ConfigError, match=r"initial.heading_deg: must be finite, got nan"):
        load_config(path)
    path.write_text("[controller]\naux_gain = [30.0, inf, 30.0]\n")
    with pytest.raises(ConfigError, match=r"controller.aux_gain\[1\]: must be finite, got inf"):
        load_config(path)


def test_missing_file():
    with pytest.raises(ConfigError, match="no such config file"):
        load_config("/nonexistent/auvtrack.toml")


def test_not_a_table():
    with pytest.raises(ConfigError, match="config: expected a table"):
        parse_config([1, 2])


# --- conditions ----------------------------------------------------------------------


def test_conditions_paper_gains():
    rows = {r["id"]: r for r in check_conditions(default_config())}
    assert set(rows) == {"eso_eq15", "eso_hurwitz", "lambda", "k_s", "k_chi", "l_a"}
    eq15 = rows["eso_eq15"]
    assert eq15["passed"] and eq15["lhs"] == [48.0] * 3 and eq15["rhs"] == [16.0] * 3
    assert rows["eso_hurwitz"]["passed"] and rows["eso_hurwitz"]["lhs"][0] < 0
    # s^3 + 6 s^2 + 8 s + 16: the real root is the slowest mode
    roots = np.roots([1.0, 6.0, 8.0, 16.0])
    assert rows["eso_hurwitz"]["lhs"][0] == pytest.approx(max(roots.real))
    rho2 = 1 / 25.8**2 + 1 / 24.6612**2 + 1 / 2.76**2
    assert rows["k_s"]["rhs"][0] == pytest.approx((7 + 2 * rho2 + 3 * 1.2**2) / 2)
    assert rows["k_s"]["rhs"][0] == pytest.approx(5.7944, abs=1e-4)
    assert rows["k_s"]["lhs"] == [6.0] and rows["k_s"]["passed"]
    assert rows["lambda"]["passed"] and rows["k_chi"]["passed"]
    assert rows["l_a"]["lhs"] == [0.3] and rows["l_a"]["rhs"][0] == pytest.approx(0.01)
    assert all_pass(rows.values())


def test_conditions_detect_failures():
    c = parse_config(
        {
            "controller": {
                "eso_beta3": 60.0,
                "filter_gain": [1.2, 1.0, 1.5],
                "feedback_gain": 5.0,
                "aux_gain": 2.0,
                "actor_rate": 0.005,
            }
        }
    )
    rows = {r["id"]: r for r in check_conditions(c)}
    assert not rows["eso_eq15"]["passed"]  # 6 * 8 = 48 < 60
    assert not rows["eso_hurwitz"]["passed"]  # Routh-Hurwitz: same condition
    assert not rows["lambda"]["passed"]  # 1.0 is not > 1
    assert not rows["k_s"]["passed"]
    assert not rows["k_chi"]["passed"]
    assert not rows["l_a"]["passed"]  # 0.005 < 0.1^2
    assert not all_pass(rows.values())


def test_conditions_use_vehicle_mass():
    c = parse_config(
        {
            "vehicle": {
                "preset": "paper",
                "rigid_body_mass": 0.5,
                "inertia_z": 0.5,
                "mass": [1.0] * 3,
            }
        }
    )
    rows = {r["id"]: r for r in check_conditions(c)}
    assert rows["k_s"]["rhs"][0] == pytest.approx((7 + 2 * 3 + 4.32) / 2)
    assert not rows["k_s"]["passed"]


def test_conditions_need_proposed():
    if "b-orl" not in auvtrack.controllers.CONTROLLERS:
        pytest.skip("b-orl not registered")
    with pytest.raises(ConfigError, match="controller.kind"):
        check_conditions({"controller": {"kind": "b-orl"}})


def test_baselines_resolve_and_follow_the_vehicle():
    for kind in sorted(auvtrack.controllers.CONTROLLERS):
        c = parse_config(
            {
                "controller": {"kind": kind},
                "vehicle": {"mass": [30.0, 28.0, 3.0], "tau_max": [60, 60, 4]},
            }
        )
        assert parse_config(tomllib.loads(resolved_toml(c))) == c
        opts = c.controller.options
        if kind == "mlp":  # its action scale is the policy file's, the one it was trained with
            assert "tau_max" not in opts
        else:
            assert opts["tau_max"] == [60.0, 60.0, 4.0]
        if "nominal_inertia" in opts:  # the preset's model, not the modified plant
            assert opts["nominal"] == "paper"
            assert opts["nominal_inertia"] == [25.8, 24.6612, 2.76]
        assert build_scenario(c).controller.name == kind


# --- [waves], [disturbance], [actuators] --------------------------------------------


def test_environment_tables_switch_on_and_build(tmp_path):
    (tmp_path / "d.csv").write_text("t,X,Y,N\n0,1,0,0\n100,1,0,0\n")
    path = tmp_path / "c.toml"
    path.write_text(
        "[waves]\nsignificant_height = 1.2\ndirection_deg = 90\n"
        '[disturbance]\npath = "d.csv"\nframe = "inertial"\n'
        "[actuators]\ntime_constant = [0.2, 0.2, 0.1]\nrate_limit = [100, 0, 5]\n"
        "tau_max = [60, 60, 4]\n"
    )
    cfg = load_config(path)
    assert cfg.waves.enabled and cfg.disturbance.enabled
    assert cfg.vehicle.tau_max == [60, 60, 4]
    sc = build_scenario(cfg)
    env = sc.environment
    assert env.waves.significant_height == 1.2
    assert env.waves.direction == pytest.approx(math.pi / 2)
    assert env.disturbance.inertial and env.disturbance.source == str(tmp_path / "d.csv")
    assert env.actuators.rate_limit.tolist() == [100.0, math.inf, 5.0]
    assert sc.tau_max == (60.0, 60.0, 4.0)
    # the resolved config repeats the run
    again = parse_config(tomllib.loads(resolved_toml(cfg)))
    assert again == cfg


def test_default_config_has_no_environment():
    assert build_scenario(default_config()).environment is None


@pytest.mark.parametrize(
    "data, field",
    [
        ({"waves": {"significant_height": 0.0}}, "waves.significant_height"),
        ({"waves": {"significant_height": -1.0}}, "waves.significant_height"),
        ({"waves": {"peak_period": 0.0}}, "waves.peak_period"),
        ({"waves": {"min_frequency": 3.0, "max_frequency": 2.0}}, "waves.max_frequency"),
        ({"actuators": {"time_constant": [0.1, -0.1, 0.0]}}, "actuators.time_constant"),
        ({"actuators": {"rate_limit": [1.0, -1.0, 0.0]}}, "actuators.rate_limit"),
        (
            {"actuators": {"tau_max": [1, 1, 1]}, "vehicle": {"tau_max": [2, 2, 2]}},
            "actuators.tau_max",
        ),
        ({"disturbance": {"frame": "earth", "path": "x.csv"}}, "disturbance.frame"),
        ({"disturbance": {"enabled": True}}, "disturbance.path"),
        ({"disturbance": {"path": "/nonexistent/d.csv"}}, "disturbance.path"),
    ],
)
def test_bad_environment_names_the_field(data, field):
    with pytest.raises(ConfigError, match=field) as exc:
        build_scenario(parse_config(data))
    assert "\n" not in str(exc.value)


def test_bad_disturbance_csv_refused_before_work(tmp_path):
    (tmp_path / "d.csv").write_text("t,X,Y,N\n0,1,0,0\n5,1,0,0\n3,1,0,0\n")
    with pytest.raises(ConfigError, match=r"d.csv, line 4"):
        parse_config({"disturbance": {"path": str(tmp_path / "d.csv")}})
    (tmp_path / "short.csv").write_text("t,X,Y,N\n0,1,0,0\n5,1,0,0\n")
    with pytest.raises(ConfigError, match=r"run needs \[0, 90\] s"):
        parse_config({"disturbance": {"path": str(tmp_path / "short.csv")}})


def test_environment_examples_build():
    sc = build_scenario(load_config(EXAMPLES / "waves.toml"))
    assert sc.environment.waves.gain == (20.0, 20.0, 2.0) and sc.environment.actuators is None
    sc = build_scenario(load_config(EXAMPLES / "actuators.toml"))
    assert sc.environment.waves is None
    np.testing.assert_array_equal(sc.environment.actuators.time_constant, [0.2, 0.2, 0.1])
    sc = build_scenario(load_config(EXAMPLES / "cybership2_current_waves.toml"))
    assert sc.current.speed == 0.2 and sc.environment.waves is not None
    assert sc.vehicle.name.lower().startswith("cybership")
