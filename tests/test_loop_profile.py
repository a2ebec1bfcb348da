"""``[loop] profile``: "ideal" is today's loop, "realistic" resolves to the documented values,
each one overridable; bad ``[measurement]`` input names its key (the CLI exits 2)."""

from __future__ import annotations

import math
import tomllib
import warnings

import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.cli import main
from auvtrack.config import build, parse_config, resolved_toml
from auvtrack.measurement import loop_profile

SHORT = {"simulation": {"duration": 3.0, "time_step": 0.01}, "controller": {"kind": "pid"}}


def _realistic(**sections):
    return parse_config({**SHORT, "loop": {"profile": "realistic"}, **sections})


def test_ideal_is_a_config_without_loop():
    ideal = parse_config({**SHORT, "loop": {"profile": "ideal"}})
    plain = parse_config(SHORT)
    assert ideal == plain
    assert build(ideal).measurement is None and build(ideal).environment is None
    a, b = auvtrack.simulate(build(ideal)), auvtrack.simulate(build(plain))
    assert np.array_equal(a.eta, b.eta) and np.array_equal(a.tau_cmd, b.tau_cmd)


def _assert_filled(cfg, pose_values, velocity_values):
    """A profile's fill: 20 Hz control, each group's (rate, delay, noise_std), 0.1 s lag."""
    assert cfg.controller.options["sample_time"] == 0.05
    for group, (rate, delay, noise) in (
        (cfg.measurement.pose, pose_values),
        (cfg.measurement.velocity, velocity_values),
    ):
        assert (group.rate, group.delay) == (rate, delay)
        assert group.noise_std == noise
    assert cfg.actuators.time_constant == [0.1, 0.1, 0.1]


def test_realistic_resolves_to_the_documented_values():
    cfg = _realistic()
    _assert_filled(
        cfg, (5.0, 0.15, [0.1, 0.1, math.radians(0.5)]), (5.0, 0.0, [0.01, 0.01, math.radians(0.1)])
    )
    assert cfg.actuators.rate_limit == pytest.approx([800.0, 800.0, 50.0])  # tau_max / 0.1 s
    assert cfg.simulation.name.endswith("+realistic")
    sc = build(cfg)
    assert sc.controller.sample_time == 0.05
    assert sc.measurement.pose.rate == 5.0
    assert sc.environment.actuators.time_constant.tolist() == [0.1, 0.1, 0.1]


def test_basin_resolves_to_motion_capture_and_the_realistic_thrusters():
    cfg = parse_config({**SHORT, "loop": {"profile": "basin"}, "vehicle": {"preset": "cybership2"}})
    # the thrusters are the realistic profile's, from CyberShip II's limits (2, 1.5, 1.5)
    _assert_filled(
        cfg,
        (50.0, 0.02, [0.002, 0.002, math.radians(0.1)]),
        (50.0, 0.02, [0.005, 0.005, math.radians(0.5)]),
    )
    assert cfg.actuators.rate_limit == pytest.approx([20.0, 15.0, 15.0])
    assert cfg.simulation.name.endswith("+basin")
    # a key the config writes keeps its value
    given = parse_config(
        {**SHORT, "loop": {"profile": "basin"}, "measurement": {"pose": {"rate": 25.0}}}
    )
    assert given.measurement.pose.rate == 25.0 and given.measurement.pose.delay == 0.02
    prof = loop_profile("basin", auvtrack.vehicles.cybership2())
    sc = build(cfg)
    assert prof.name == "basin" and prof.sample_time == sc.controller.sample_time
    assert prof.measurement.describe() == sc.measurement.describe()
    assert prof.actuators.rate_limit.tolist() == sc.environment.actuators.rate_limit.tolist()


def test_realistic_fills_the_thrusters_from_the_vehicle():
    cfg = _realistic(vehicle={"preset": "cybership2"})
    assert cfg.actuators.rate_limit == pytest.approx([20.0, 15.0, 15.0])


def test_the_resolved_config_shows_the_filled_values_and_repeats():
    cfg = _realistic()
    text = resolved_toml(cfg)
    back = tomllib.loads(text)
    assert back["loop"]["profile"] == "realistic"
    assert back["measurement"]["pose"]["delay"] == 0.15
    assert back["actuators"]["time_constant"] == [0.1, 0.1, 0.1]
    assert back["controller"]["sample_time"] == 0.05
    assert parse_config(back) == cfg


def _flat(cfg) -> dict:
    out = {f"controller.{k}": v for k, v in cfg.controller.options.items()}
    for title in ("measurement", "actuators"):
        for key, value in getattr(cfg, title).model_dump().items():
            if isinstance(value, dict):
                out.update({f"{title}.{key}.{k}": v for k, v in value.items()})
            else:
                out[f"{title}.{key}"] = value
    return out


@pytest.mark.parametrize(
    "section, value, read",
    [
        (
            {"controller": {"kind": "pid", "sample_time": 0.02}},
            0.02,
            lambda c: c.controller.options["sample_time"],
        ),
        ({"measurement": {"pose": {"rate": 2.0}}}, 2.0, lambda c: c.measurement.pose.rate),
        ({"measurement": {"pose": {"delay": 0.3}}}, 0.3, lambda c: c.measurement.pose.delay),
        (
            {"measurement": {"pose": {"noise_std": [0.0, 0.0, 0.0]}}},
            [0.0, 0.0, 0.0],
            lambda c: c.measurement.pose.noise_std,
        ),
        (
            {"measurement": {"pose": {"correlation_time": 2.0}}},
            2.0,
            lambda c: c.measurement.pose.correlation_time,
        ),
        (
            {"measurement": {"pose": {"dropout_probability": 0.1}}},
            0.1,
            lambda c: c.measurement.pose.dropout_probability,
        ),
        (
            {"measurement": {"pose": {"outages": [[1.0, 2.0]]}}},
            [[1.0, 2.0]],
            lambda c: c.measurement.pose.outages,
        ),
        ({"measurement": {"velocity": {"rate": 0.0}}}, 0.0, lambda c: c.measurement.velocity.rate),
        (
            {"measurement": {"velocity": {"delay": 0.05}}},
            0.05,
            lambda c: c.measurement.velocity.delay,
        ),
        (
            {"actuators": {"time_constant": [0.2, 0.2, 0.1]}},
            [0.2, 0.2, 0.1],
            lambda c: c.actuators.time_constant,
        ),
        (
            {"actuators": {"rate_limit": [0.0, 0.0, 0.0]}},
            [0.0, 0.0, 0.0],
            lambda c: c.actuators.rate_limit,
        ),
    ],
)
def test_every_realistic_value_is_overridable(section, value, read):
    cfg = _realistic(**section)
    assert read(cfg) == value
    # nothing else moves: every other key keeps the profile's value
    base, got = _flat(_realistic()), _flat(cfg)
    changed = {k for k in base if base[k] != got[k]}
    assert len(changed) <= 1


def test_python_loop_profile_matches_the_config():
    prof = loop_profile("realistic", auvtrack.vehicles.paper_auv())
    sc = build(_realistic())
    assert prof.sample_time == sc.controller.sample_time
    assert prof.measurement.describe() == sc.measurement.describe()
    assert prof.actuators.time_constant.tolist() == sc.environment.actuators.time_constant.tolist()
    assert prof.actuators.rate_limit.tolist() == sc.environment.actuators.rate_limit.tolist()
    assert loop_profile("ideal", auvtrack.vehicles.paper_auv()).measurement is None
    with pytest.raises(ConfigError, match="loop.profile: expected one of"):
        loop_profile("lab", auvtrack.vehicles.paper_auv())


def test_a_realistic_run_runs():
    res = auvtrack.simulate(build(_realistic()))
    assert res.status == "ok"
    # the controller holds its command for 0.05 s = 5 steps
    assert np.all(res.tau_cmd[1:5] == res.tau_cmd[0])


BAD = [
    ('[loop]\nprofile = "lab"\n', "loop.profile"),
    ("[measurement.pose]\nrate = -1.0\n", "measurement.pose.rate"),
    ("[measurement.pose]\nrate = 5000.0\n", "measurement.pose.rate: must not exceed"),
    ("[measurement.velocity]\ndelay = -0.1\n", "measurement.velocity.delay"),
    ("[measurement.pose]\nnoise_std = [0.1, 0.1]\n", "measurement.pose.noise_std"),
    ("[measurement.pose]\ndropout_probability = 1.0\n", "measurement.pose.dropout_probability"),
    ("[measurement.pose]\noutages = [[3.0, 2.0]]\n", "measurement.pose.outages"),
    ("[measurement.pose]\noutages = [[1.0]]\n", "measurement.pose.outages"),
    ("[measurement.pose]\nbogus = 1\n", "measurement.pose.bogus"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_input_exits_2_naming_the_key(capsys, tmp_path, text, message):
    path = tmp_path / "c.toml"
    path.write_text(text)
    code = main(["check", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    with pytest.raises(ConfigError, match=message.split(":")[0]):
        parse_config(tomllib.loads(text))


def test_an_outage_after_the_run_is_warned():
    with pytest.warns(UserWarning, match=r"measurement.pose.outages\[0\]: starts at 9 s"):
        parse_config({**SHORT, "measurement": {"pose": {"outages": [[9.0, 10.0]]}}})


@pytest.mark.parametrize("profile", ["realistic", "basin"])
def test_a_resolved_config_with_thrusters_reads_back_under_every_profile(profile):
    # the profile fills [actuators] beside [[thrusters]] (which keep their own dynamics);
    # read back, that fill is the profile's, not the user's, and is accepted
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the otter's unactuated sway, beside the point here
        data = {"vehicle": {"preset": "otter"}, "thrusters": {"preset": "otter"}}
        cfg = parse_config({**data, "loop": {"profile": profile}})
        again = parse_config(tomllib.loads(resolved_toml(cfg)))
    assert again == cfg and again.loop.profile == profile
    env = build(again).environment
    assert env.thrusters is not None and env.actuators is env.thrusters
