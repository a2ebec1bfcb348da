"""The measurement model in the environments: the policy sees what simulate's controller sees."""

from pathlib import Path

import numpy as np
import pytest

from auvtrack import ConfigError

pytest.importorskip("gymnasium")

from measurement_models import MIXED  # noqa: E402

import auvtrack  # noqa: E402
from auvtrack.controllers.mlp import MLPController, policy_action  # noqa: E402
from auvtrack.controllers.policy import PolicyController, pd_policy  # noqa: E402
from auvtrack.environment import Environment  # noqa: E402
from auvtrack.envs import TrackingEnv, TrackingVectorEnv  # noqa: E402
from auvtrack.measurement import (  # noqa: E402
    Measurement,
    loop_profile,
    schedule,
)
from auvtrack.scenarios import paper  # noqa: E402
from auvtrack.vehicles import paper_auv  # noqa: E402

POLICY = Path(__file__).resolve().parents[1] / "examples" / "policies" / "ppo_tracking.npz"


def _episode_scenario(env, controller, start):
    """The scenario of ``env``'s current episode (its ``start`` eta, its seed, its loop:
    measurement and thrusters) with ``controller``, every step recorded."""
    return paper(
        controller,
        duration=env.duration,
        time_step=env.plant.time_step,
        seed=env.episode_seed,
        initial_position=start,
        measurement=env.measurement,
        environment=env.plant.environment,
    )


@pytest.mark.parametrize("measurement", [None, MIXED])
def test_an_mlp_policy_in_the_env_and_in_simulate_has_the_same_trajectory(measurement):
    # the shipped PPO policy (kind = "mlp") with the realistic loop: 5 Hz pose 0.15 s late,
    # 5 Hz velocity, their noise, the thrusters' lag; the env's episode seed is simulate's
    duration = 3.0
    env = TrackingEnv(
        duration=duration, loop_profile="realistic", measurement=measurement, randomize_start=True
    )
    assert env.plant.environment.actuators is not None  # the profile's thrust lag
    obs, info = env.reset(seed=7)
    ctrl = MLPController(policy_file=str(POLICY))
    p = ctrl.params_vector()
    start = info["eta"]
    etas, nus = [info["eta"]], [info["nu"]]
    a = np.empty(3)
    done = False
    while not done:
        policy_action(p, obs.astype(np.float64), a)
        obs, _, terminated, truncated, info = env.step(np.clip(a, -1.0, 1.0))
        etas.append(info["eta"])
        nus.append(info["nu"])
        done = terminated or truncated
    assert truncated and len(etas) == 61
    res = auvtrack.simulate(_episode_scenario(env, ctrl, start))
    assert res.status == "ok"
    every = round(env.control_period / env.plant.time_step)
    sched = schedule(env.measurement, env.n_steps * every, env.plant.time_step, every, 0)
    # some samples show a plant step inside a control period (the env keeps its state)
    assert np.any(sched.src % every != 0) == (measurement is not None)
    np.testing.assert_array_equal(np.array(etas), res.eta[::every])
    np.testing.assert_array_equal(np.array(nus), res.nu[::every])
    # the measurement acts: the same policy with the true state moves otherwise
    ideal = TrackingEnv(duration=duration, randomize_start=True)
    obs_i, _ = ideal.reset(seed=7)
    assert not np.array_equal(obs_i, env.reset(seed=7)[0])


def test_the_env_observation_is_the_one_simulate_gives_a_policy():
    # PolicyController calls the same compiled feature function on simulate's measured
    # state; record what it sees and step the env with the same actions
    duration = 2.0
    seen = []

    def policy(obs):
        seen.append(obs.copy())
        return pd_policy(obs)

    for kw in ({"measurement": MIXED}, {}):
        env = TrackingEnv(duration=duration, randomize_start=True, **kw)
        obs, info = env.reset(seed=2)
        start = info["eta"]
        mine = [obs]
        for _ in range(env.n_steps):
            obs = env.step(pd_policy(obs))[0]
            mine.append(obs)
        seen.clear()
        ctrl = PolicyController(policy=policy, sample_time=env.control_period)
        assert auvtrack.simulate(_episode_scenario(env, ctrl, start)).status == "ok"
        assert len(seen) == len(mine) == env.n_steps + 1
        for k, (a, b) in enumerate(zip(seen, mine, strict=True)):
            assert a.dtype == b.dtype == np.float32
            assert np.array_equal(a, b), (kw, k, a, b)


def test_the_ideal_loop_is_the_true_state():
    kw = {"duration": 2.0, "randomize_start": True}
    ideal = Measurement(pose={"rate": 0.0}, velocity=None)
    a = TrackingEnv(**kw)
    b = TrackingEnv(**kw, measurement=ideal, loop_profile="ideal")
    assert b.measurement is None and b.plant.environment is None
    oa, _ = a.reset(seed=1)
    ob, _ = b.reset(seed=1)
    assert np.array_equal(oa, ob)
    act = np.array([0.3, -0.2, 0.1])
    for _ in range(10):
        assert np.array_equal(a.step(act)[0], b.step(act)[0])


def test_the_realistic_profile_fills_only_what_is_not_given():
    from auvtrack.actuators import ActuatorDynamics

    env = TrackingEnv(loop_profile="realistic")
    prof = loop_profile("realistic", paper_auv())
    assert env.measurement.describe() == prof.measurement.describe()
    lag = ActuatorDynamics(time_constant=np.array([0.3, 0.3, 0.3]))
    own = TrackingEnv(
        loop_profile="realistic",
        measurement={"pose": {"rate": 2.0}},
        environment=Environment(actuators=lag),
    )
    assert own.measurement.pose.rate == 2.0 and own.measurement.velocity.ideal
    assert own.plant.environment.actuators is lag


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"loop_profile": "fast"}, "loop_profile"),
        ({"measurement": {"gps": {}}}, "unknown keys"),
        ({"measurement": 3}, "measurement: expected"),
        ({"measurement": {"pose": {"rate": 2000.0}}}, "measurement.pose.rate"),
    ],
)
def test_bad_measurement_options_are_refused(kw, match):
    with pytest.raises(ConfigError, match=match):
        TrackingEnv(**kw)
    with pytest.raises(ConfigError, match=match):
        TrackingVectorEnv(2, **kw)


def test_a_ring_of_recent_states_beyond_the_memory_bound_is_refused_by_name(monkeypatch):
    # a pose outage of most of the episode: the state shown at its end is ~20 s old, so
    # every sub-env's ring must hold ~20 s of plant states
    long_outage = {"pose": {"outages": [[0.5, 20.5]]}}
    env = TrackingVectorEnv(2, measurement=long_outage, duration=30.0)
    env.reset(seed=0)
    ring_bytes = 2 * env._ring.shape[1] * 6 * 8
    built = 2 * (env.n_steps + 1) * 64  # what the construction's check counts
    assert env._ring.shape[1] > 10_000 and built < ring_bytes // 2
    monkeypatch.setattr("auvtrack.envs.vector.MAX_NOISE_BYTES", ring_bytes - 1)
    small = TrackingVectorEnv(2, measurement=long_outage, duration=30.0)  # built: fits
    with pytest.raises(ConfigError, match=r"measurement: episode 0 of sub-env 0 .* GB"):
        small.reset(seed=0)
