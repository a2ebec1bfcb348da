"""Wind (Fossen 2021, §10.1) as a composed force effect: calm is nothing, a head wind gives
the analytic force, it adds to a current, and [wind] configures it."""

import math
import tomllib

import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.config import build_scenario, parse_config, resolved_toml
from auvtrack.controllers import PIDController
from auvtrack.environment import Environment, OceanCurrent, Wind, plant_model
from auvtrack.environment.wind import WindRows
from auvtrack.vehicles import paper_auv
from auvtrack.vehicles.dynamics import CALM_WATER_KERNEL

OPTS = {"sample_time": 0.01, "tau_max": (80.0, 80.0, 5.0)}


def _run(duration=2.0, **scenario):
    sc = auvtrack.scenarios.paper(
        PIDController(**OPTS), duration=duration, initial_position=(0.0, 0.0, 0.0), **scenario
    )
    return auvtrack.simulate(sc)


def test_calm_wind_is_no_wind_bit_for_bit():
    calm = Environment(effects=(Wind(speed=0.0, frontal_area=5.0),))
    model = plant_model(paper_auv(), time_step=0.001, environment=calm)
    assert model.kernel is CALM_WATER_KERNEL and model.force_blocks == ()
    ref = _run()
    got = _run(environment=calm)
    np.testing.assert_array_equal(got.eta, ref.eta)
    np.testing.assert_array_equal(got.tau, ref.tau)
    assert got.environment == {}


def test_head_wind_gives_the_analytic_force():
    v = 8.0
    wind = Wind(speed=v, direction=math.pi, frontal_area=2.0, lateral_area=3.0, length=2.5)
    res = _run(environment=Environment(effects=(wind,)))
    tau_env = res.environment["tau_env"]
    # at rest, heading 0, wind toward -x: gamma_rw = 0, C_X = -c_x, C_Y = C_N = 0 (§10.1.1)
    x_expected = -0.5 * wind.air_density * wind.coefficients[0] * wind.frontal_area * v**2
    np.testing.assert_allclose(tau_env[0], [x_expected, 0.0, 0.0], rtol=1e-12, atol=1e-12)
    assert x_expected == pytest.approx(-0.5 * 1.225 * 0.7 * 2.0 * 64.0)
    # on every row the force of the moving vehicle, from the angle form of Wind.force
    np.testing.assert_allclose(tau_env, wind.force(res.eta, res.nu), rtol=1e-9, atol=1e-9)
    # it pushes the vehicle back against its controller
    assert np.mean(res.eta[:, 0] - _run().eta[:, 0]) < 0


def test_wind_adds_to_a_current():
    wind = Wind(speed=6.0, direction=math.pi / 2, lateral_area=2.0, frontal_area=1.0)
    cur = OceanCurrent(speed=0.3, direction=0.0)
    both = _run(environment=Environment(effects=(wind,)), current=cur)
    assert set(both.environment) == {"nu_c", "tau_env"}
    # the wind sees the air, not the water: its force from the vehicle's own velocity
    np.testing.assert_allclose(
        both.environment["tau_env"], wind.force(both.eta, both.nu), rtol=1e-9, atol=1e-9
    )
    np.testing.assert_allclose(both.environment["nu_c"][:, 0], 0.3 * np.cos(both.eta[:, 2]))
    current_only = _run(current=cur)
    # a cross wind toward +y adds a sway push to the current's
    assert np.mean(both.eta[:, 1] - current_only.eta[:, 1]) > 0


def test_gusts_are_a_stationary_gauss_markov_process_in_any_chunks():
    wind = Wind(speed=5.0, gust_std=1.5, gust_time_constant=0.5)
    h, n = 0.01, 200_000
    rows = WindRows(wind, h, seed=7).rows(0, n)[:, 0]
    g = rows - 5.0
    a = math.exp(-h / 0.5)
    assert g.std() == pytest.approx(1.5, rel=0.05)
    assert np.corrcoef(g[:-1], g[1:])[0, 1] == pytest.approx(a, abs=0.005)
    pieces = WindRows(wind, h, seed=7)
    chunked = np.concatenate([pieces.rows(k, 1000)[:, 0] for k in range(0, n, 1000)])
    np.testing.assert_array_equal(chunked, rows)
    with pytest.raises(ValueError, match="time order"):
        WindRows(wind, h, seed=7).rows(5, 10)


def test_wind_from_the_config():
    cfg = parse_config(
        {"wind": {"speed": 4.0, "direction_deg": 90.0, "gust_std": 0.5, "frontal_area": 2.0}}
    )
    env = build_scenario(cfg).environment
    (wind,) = env.effects
    assert isinstance(wind, Wind) and wind.direction == pytest.approx(math.pi / 2)
    assert (wind.speed, wind.gust_std, wind.frontal_area) == (4.0, 0.5, 2.0)
    assert env.describe()["wind"]["direction_deg"] == pytest.approx(90.0)
    assert build_scenario(parse_config({})).environment is None
    # the resolved config repeats the wind
    again = parse_config(tomllib.loads(resolved_toml(cfg)))
    assert again.wind == cfg.wind and again.wind.enabled
    with pytest.raises(ConfigError):
        parse_config({"wind": {"speed": -1.0}})


def test_environment_refuses_an_unregistered_or_repeated_effect():
    with pytest.raises(ConfigError, match="registered effect"):
        Environment(effects=(OceanCurrent(speed=0.1),))
    with pytest.raises(ConfigError, match="twice"):
        Environment(effects=(Wind(speed=1.0), Wind(speed=2.0)))
