"""The suite's declaration: every scenario loads on every vehicle, scaled to it."""

import numpy as np
import pytest

from auvtrack.bench import SCENARIOS, SUITE_VERSION, VEHICLES, scenario_config
from auvtrack.bench.suite import loop_available, scenarios, training_config
from auvtrack.campaign import parse_campaign
from auvtrack.config import parse_config

RUNNABLE = [s for s in SCENARIOS if not s.needs]


def test_the_suite_has_a_version_and_the_scenarios_the_issue_lists():
    assert SUITE_VERSION
    names = [s.name for s in SCENARIOS]
    assert len(set(names)) == len(names)
    for name in (
        "sine",
        "circle",
        "figure8",
        "lawnmower",
        "waypoints",
        "corner",
        "current-waves",
        "model-error",
        "dropout",
        "thruster-lag",
    ):
        assert name in names
    assert set(VEHICLES) == {"paper", "cybership2"}


@pytest.mark.parametrize("vehicle", list(VEHICLES))
@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s.name for s in SCENARIOS])
def test_each_scenario_config_loads_under_the_realistic_loop(vehicle, scenario):
    assert loop_available()  # the realistic loop is in this auvtrack: every scenario runs
    data = scenario_config(scenario, VEHICLES[vehicle], duration=20.0)
    spec = parse_campaign({**data, "campaign": {"controllers": ["pid"], "samples": 3}})
    cfg = parse_config(spec.controller_config("pid", spec.base))
    assert cfg.vehicle.preset == vehicle
    assert cfg.loop.profile == VEHICLES[vehicle].profile
    assert cfg.simulation.duration == 20.0 * VEHICLES[vehicle].time_scale
    assert set(spec.uncertainty) >= {"initial_x", "initial_y", "initial_heading_deg"}


@pytest.mark.parametrize("vehicle", list(VEHICLES))
@pytest.mark.parametrize("scenario", RUNNABLE, ids=[s.name for s in RUNNABLE])
def test_each_scenario_config_loads_under_the_ideal_loop(vehicle, scenario):
    data = scenario_config(scenario, VEHICLES[vehicle], duration=20.0, realistic=False)
    spec = parse_campaign({**data, "campaign": {"controllers": ["pid"], "samples": 3}})
    cfg = parse_config(spec.controller_config("pid", spec.base))
    assert cfg.vehicle.preset == vehicle
    assert cfg.loop.profile == "ideal"
    assert cfg.simulation.duration == 20.0 * VEHICLES[vehicle].time_scale
    assert set(spec.uncertainty) >= {"initial_x", "initial_y", "initial_heading_deg"}


def test_paths_scale_to_the_vehicle():
    sine = next(s for s in SCENARIOS if s.name == "sine")
    cs2 = scenario_config(sine, VEHICLES["cybership2"], realistic=False)
    paper = scenario_config(sine, VEHICLES["paper"], realistic=False)
    assert paper["reference"] == {"kind": "sine", "speed": 1.0, "amplitude": 4.0, "period": 7.0}
    assert "metrics" not in paper  # the defaults: t0 = 10 s, a 0.1 m band
    # CyberShip II: lengths x L = 0.3, times x T = 2, speeds x L / T = 0.15
    assert cs2["reference"]["speed"] == pytest.approx(0.15)
    assert cs2["reference"]["amplitude"] == pytest.approx(1.2)
    assert cs2["reference"]["period"] == pytest.approx(14.0)
    assert cs2["simulation"]["duration"] == pytest.approx(180.0)
    assert cs2["metrics"]["t0"] == pytest.approx(20.0)
    assert cs2["metrics"]["settling_band"] == pytest.approx([0.03, 0.03, 2.0])
    assert cs2["metrics"]["max_peak_error"] == pytest.approx(0.6)
    assert cs2["initial"]["position"] == pytest.approx([-0.6, 1.5])
    spread = cs2["uncertainty"]["initial_x"]
    assert (spread["low"], spread["high"]) == pytest.approx((-0.9, -0.3))
    waves = next(s for s in SCENARIOS if s.name == "current-waves")
    cw = scenario_config(waves, VEHICLES["cybership2"], realistic=False)
    assert cw["current"]["speed"] == pytest.approx(0.045)  # a speed: x L / T
    assert cw["waves"]["significant_height"] == 0.05
    dropout = next(s for s in SCENARIOS if s.name == "dropout")
    cd = scenario_config(dropout, VEHICLES["cybership2"], duration=20.0)
    assert np.allclose(cd["measurement"]["pose"]["outages"], [[24.0, 28.0]])  # x T
    assert cd["loop"] == {"profile": "basin"}
    cfg = parse_config({k: v for k, v in cd.items() if k != "uncertainty"})
    assert cfg.metrics.t0 == pytest.approx(20.0) and cfg.simulation.duration == 40.0
    assert cfg.measurement.pose.rate == 50.0  # the basin's motion capture
    # the figure-8's period is a time; the thruster lag is the hardware's, not scaled
    f8 = next(s for s in SCENARIOS if s.name == "figure8")
    assert scenario_config(f8, VEHICLES["cybership2"])["reference"]["period"] == 180.0
    lag = next(s for s in SCENARIOS if s.name == "thruster-lag")
    assert scenario_config(lag, VEHICLES["cybership2"])["actuators"]["time_constant"] == [
        0.2,
        0.2,
        0.2,
    ]
    lag = next(s for s in SCENARIOS if s.name == "thruster-lag")
    assert scenario_config(lag, VEHICLES["paper"], realistic=False)["actuators"] == {
        "time_constant": [0.2, 0.2, 0.2],
        "rate_limit": [200.0, 200.0, 12.5],
    }


@pytest.mark.slow
def test_each_vehicles_peak_command_bound_is_twice_what_its_tracking_default_gains_ask():
    # the tuner's default bound (20) and CyberShip II's (360) follow one rule: twice the
    # largest command_peak_ratio of the library's default gains that track the vehicle's
    # training run (its nominal sample: the offset start, no model error)
    from auvtrack import simulate
    from auvtrack.campaign.tuning.settings import TuneSettings
    from auvtrack.config import build_scenario
    from auvtrack.metrics import summary

    for name, vehicle in VEHICLES.items():
        base = {k: v for k, v in training_config(vehicle).items() if k != "uncertainty"}
        peaks = {}
        for kind in ("proposed", "b-orl", "l-orl", "pid", "backstepping", "smc"):
            cfg = parse_config({**base, "controller": {"kind": kind}})
            m = summary(simulate(build_scenario(cfg)), cfg.metrics.t0)
            if m["verdict"] == "tracked":
                peaks[kind] = m["command_peak_ratio"]
        assert {"pid", "backstepping", "smc", "proposed"} <= set(peaks), (name, peaks)
        bound = vehicle.tune.get("max_command_ratio", TuneSettings().max_command_ratio)
        assert bound == pytest.approx(2 * max(peaks.values()), rel=0.05), (name, peaks)


def test_model_error_is_20_percent_on_mass_and_damping_and_is_the_training_set():
    data = training_config(VEHICLES["paper"], realistic=False)
    assert data["uncertainty"]["mass_scale"] == {"dist": "uniform", "low": 0.8, "high": 1.2}
    assert data["uncertainty"]["damping_scale"] == {"dist": "uniform", "low": 0.8, "high": 1.2}


def test_dropout_waits_for_the_realistic_loop_with_its_reason():
    kept, left = scenarios(realistic=False)
    assert "dropout" not in [s.name for s in kept]
    assert "outages" in left["dropout"]
    kept, left = scenarios(realistic=True)
    assert "dropout" in [s.name for s in kept] and not left
    dropout = next(s for s in SCENARIOS if s.name == "dropout")
    data = scenario_config(dropout, VEHICLES["paper"], realistic=True)
    assert data["measurement"]["pose"]["outages"] == [[12.0, 14.0]]  # a 2 s dropout
    assert data["loop"] == {"profile": "realistic"}
    cfg = parse_config({k: v for k, v in data.items() if k != "uncertainty"})
    assert cfg.measurement.pose.outages == [[12.0, 14.0]]
    assert scenarios()[1] == {}  # nothing left out now that auvtrack has the loop


def test_the_default_controllers_are_the_trajectory_trackers_and_trained_policies(tmp_path):
    from auvtrack.bench.runner import _labels
    from auvtrack.controllers import CONTROLLERS
    from auvtrack.controllers.mlp import mlp_kind
    from auvtrack.controllers.mlp_file import PolicyNetwork

    assert _labels(None) == ["proposed", "b-orl", "l-orl", "pid", "backstepping", "smc"]
    assert _labels(["los", "mlp"]) == ["los", "mlp"]  # asked for by name: run
    path = tmp_path / "policy.npz"
    net = PolicyNetwork(
        weights=(np.eye(3, 12),), biases=(np.zeros(3),), tau_max=[80.0, 80.0, 5.0],
        control_period=0.05,
    )  # fmt: skip
    net.save(path)
    CONTROLLERS["trained"] = mlp_kind("trained", path)
    try:
        assert _labels(None)[-1] == "trained"  # a trained policy is a row by default
    finally:
        del CONTROLLERS["trained"]


def test_each_vehicle_half_has_a_version_no_newer_than_the_suite():
    for vehicle in VEHICLES.values():
        assert vehicle.version
        assert tuple(map(int, vehicle.version.split("."))) <= tuple(
            map(int, SUITE_VERSION.split("."))
        )
    # one half at least changed in the suite's current version
    assert SUITE_VERSION in {v.version for v in VEHICLES.values()}


@pytest.mark.parametrize("duration", [2.0, 10.0, 20.0, 90.0])
def test_a_scaled_vehicles_t0_is_t_times_the_paper_auvs_for_every_run_length(duration):
    # the paper AUV's run of `duration` starts its IAE at 10 s when that leaves two samples,
    # else at 0 (config.loading); CyberShip II's run, T times as long, at T times that
    sine = next(s for s in SCENARIOS if s.name == "sine")
    t0 = {}
    for name, vehicle in VEHICLES.items():
        data = scenario_config(sine, vehicle, duration=duration)
        cfg = parse_config({k: v for k, v in data.items() if k != "uncertainty"})
        assert cfg.simulation.duration == pytest.approx(duration * vehicle.time_scale)
        t0[name] = cfg.metrics.t0
    assert t0["paper"] == (10.0 if duration > 10.0 else 0.0)
    assert t0["cybership2"] == pytest.approx(2.0 * t0["paper"])
