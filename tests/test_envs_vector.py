"""The vector environment: bit-equality with the single one, autoreset, seeding, make_vec."""

import math
import warnings

import numpy as np
import pytest

from auvtrack import ConfigError

gym = pytest.importorskip("gymnasium")

from auvtrack.envs import EpisodeDraw, TrackingEnv, TrackingVectorEnv  # noqa: E402

# short episodes with random starts and a tight bound: resets by termination and truncation
SHORT = {"duration": 3.0, "randomize_start": True, "max_position_error": 6.0}


def _singles(n, **kw):
    return [TrackingEnv(**kw, sample_offset=i, sample_stride=n) for i in range(n)]


def _assert_same_step(step, i, got, want):
    obs, reward, terminated, truncated, info = got
    w_obs, w_reward, w_term, w_trunc, w_info = want
    assert np.array_equal(obs[i], w_obs), (step, i, obs[i], w_obs)
    assert reward[i] == w_reward, (step, i, reward[i], w_reward)
    assert (terminated[i], truncated[i]) == (w_term, w_trunc), step
    for key, value in w_info.items():
        assert np.array_equal(info[key][i], value), (step, i, key, info[key][i], value)
        assert info["_" + key][i]


def _run_side_by_side(vec, singles, seed, steps, rng):
    """Step ``vec`` and the single environments with the same actions (NextStep rules for
    the singles); return the number of episodes that ended."""
    n = vec.num_envs
    obs, info = vec.reset(seed=seed)
    for i, env in enumerate(singles):
        w_obs, w_info = env.reset(seed=seed + i)
        _assert_same_step(
            -1,
            i,
            (obs, np.zeros(n), [False] * n, [False] * n, info),
            (w_obs, 0.0, False, False, w_info),
        )
    pending = [False] * n
    ended = 0
    for step in range(steps):
        actions = rng.uniform(-1.2, 1.2, (n, 3)).astype(np.float32)
        got = vec.step(actions)
        for i, env in enumerate(singles):
            if pending[i]:
                w_obs, w_info = env.reset()
                want = (w_obs, 0.0, False, False, w_info)
            else:
                want = env.step(actions[i])
            _assert_same_step(step, i, got, want)
            pending[i] = want[2] or want[3]
            ended += pending[i]
    return ended


@pytest.mark.parametrize("threads", [False, True])
def test_sub_environments_equal_the_single_environment_bit_for_bit(threads):
    vec = TrackingVectorEnv(3, threads=threads, **SHORT)
    ended = _run_side_by_side(vec, _singles(3, **SHORT), 11, 300, np.random.default_rng(0))
    # 60 steps per episode at most: several terminations and truncations were crossed
    assert ended >= 12


def test_equality_in_a_gauss_markov_current_with_domain_randomisation():
    from auvtrack.campaign.uncertainty import perturb_vehicle
    from auvtrack.environment import OceanCurrent
    from auvtrack.vehicles import paper_auv

    nominal = paper_auv()

    def domain(index):
        f = 0.8 + 0.05 * (index % 9)
        return EpisodeDraw(
            vehicle=perturb_vehicle(nominal, {"mass": f, "damping": 2.0 - f}),
            current=OceanCurrent(speed=0.1 + 0.01 * index, direction=0.3, speed_std=0.05),
            initial_position=(-2.0, 5.0 - 0.1 * index, -math.pi / 8),
        )

    current = OceanCurrent(speed=0.2, direction=1.0, speed_std=0.05)
    kw = {**SHORT, "current": current, "domain": domain}
    vec = TrackingVectorEnv(3, **kw)
    singles = _singles(3, **kw)
    seen: list[list[int]] = [[], [], []]
    for env, mine in zip(singles, seen, strict=True):  # the indices each asks for
        env.domain = lambda i, mine=mine: (mine.append(i), domain(i))[1]
    ended = _run_side_by_side(vec, singles, 3, 150, np.random.default_rng(1))
    assert ended >= 3
    # sub-environment i of 3 met samples i, i + 3, i + 6, ...: disjoint, none skipped
    for i, mine in enumerate(seen):
        assert len(mine) >= 2 and mine == [i + 3 * e for e in range(len(mine))]
    # the drawn plant acts: a sub-environment's state differs from the nominal plant's
    nom = TrackingVectorEnv(3, **{**SHORT, "current": current})
    a = np.full((3, 3), 0.5, dtype=np.float32)
    vec.reset(seed=3)
    nom.reset(seed=3)
    assert not np.array_equal(vec.step(a)[0], nom.step(a)[0])


@pytest.mark.parametrize(
    "noise",
    [
        {"start": 0.3, "stop": 2.5},
        {"start": 0.0, "stop": 3.0, "hold": 0.2, "correlation_time": 0.5},
    ],
)
def test_equality_with_sensor_noise_on_the_observation(noise):
    from auvtrack.sensors import SensorNoise

    kw = {**SHORT, "sensor_noise": SensorNoise(**noise)}
    vec = TrackingVectorEnv(2, **kw)
    assert _run_side_by_side(vec, _singles(2, **kw), 4, 120, np.random.default_rng(3)) >= 4
    # the noise reaches the observation, not the reward's true state
    quiet = TrackingVectorEnv(2, **SHORT)
    a = np.zeros((2, 3), dtype=np.float32)
    vec.reset(seed=4)
    quiet.reset(seed=4)
    for _ in range(20):
        noisy_step, quiet_step = vec.step(a), quiet.step(a)
    assert not np.array_equal(noisy_step[0], quiet_step[0])
    np.testing.assert_array_equal(noisy_step[1], quiet_step[1])
    np.testing.assert_array_equal(noisy_step[4]["eta"], quiet_step[4]["eta"])


@pytest.mark.parametrize("threads", [False, True])
def test_sub_environments_with_a_measurement_equal_the_single_one(threads):
    from measurement_models import MIXED

    from auvtrack.sensors import SensorNoise

    kw = {
        **SHORT,
        "measurement": MIXED,
        "loop_profile": "realistic",
        "sensor_noise": SensorNoise(start=0.5, stop=2.0),
    }
    vec = TrackingVectorEnv(3, threads=threads, **kw)
    assert _run_side_by_side(vec, _singles(3, **kw), 21, 200, np.random.default_rng(5)) >= 6
    # the episode seeds are the singles' (simulate replays an episode from them)
    singles = _singles(3, **kw)
    vec.reset(seed=21)
    for i, env in enumerate(singles):
        env.reset(seed=21 + i)
        assert vec.episode_seeds[i] == env.episode_seed


@pytest.mark.parametrize("loop", ["ideal", "realistic"])
def test_same_step_autoreset_gives_final_obs_and_final_info(loop):
    n = 3
    kw = {**SHORT, "loop_profile": loop}
    vec = TrackingVectorEnv(n, autoreset_mode="SameStep", **kw)
    assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.SAME_STEP
    singles = _singles(n, **kw)
    obs, _ = vec.reset(seed=5)
    for i, env in enumerate(singles):
        assert np.array_equal(obs[i], env.reset(seed=5 + i)[0])
    rng = np.random.default_rng(2)
    finals = 0
    for step in range(200):
        actions = rng.uniform(-1.0, 1.0, (n, 3)).astype(np.float32)
        obs, reward, term, trunc, info = vec.step(actions)
        for i, env in enumerate(singles):
            w_obs, w_reward, w_term, w_trunc, w_info = env.step(actions[i])
            assert reward[i] == w_reward and (term[i], trunc[i]) == (w_term, w_trunc)
            if w_term or w_trunc:
                finals += 1
                assert info["_final_obs"][i] and info["_final_info"][i]
                assert np.array_equal(info["final_obs"][i], w_obs)
                assert info["final_info"]["position_error"][i] == w_info["position_error"]
                assert info["final_info"]["_t"][i]
                w_obs, w_info = env.reset()
                assert info["t"][i] == 0.0
            else:
                assert not info.get("_final_obs", np.zeros(n, bool))[i]
            assert np.array_equal(obs[i], w_obs), (step, i)
            assert info["position_error"][i] == w_info["position_error"]
    assert finals >= 6


def test_next_step_autoreset_ignores_the_action_and_restarts():
    vec = TrackingVectorEnv(2, duration=0.1)  # two steps per episode
    vec.reset(seed=0)
    a = np.ones((2, 3), dtype=np.float32)
    _, _, _, trunc, _ = vec.step(a)
    assert not trunc.any()
    _, _, _, trunc, info = vec.step(a)
    assert trunc.all() and np.allclose(info["t"], 0.1)
    obs, reward, term, trunc, info = vec.step(a * 1e5)  # ignored: reset instead
    assert np.array_equal(reward, [0.0, 0.0]) and not term.any() and not trunc.any()
    assert np.array_equal(info["t"], [0.0, 0.0]) and np.array_equal(info["tau"], np.zeros((2, 3)))
    first, _ = TrackingVectorEnv(2, duration=0.1).reset(seed=0)
    np.testing.assert_array_equal(obs, first)  # the paper's start, no random offset


def test_seeding_as_sync_vector_env():
    vec = TrackingVectorEnv(4, randomize_start=True)
    obs_a, _ = vec.reset(seed=42)
    obs_b, _ = vec.reset(seed=42)
    np.testing.assert_array_equal(obs_a, obs_b)
    obs_c, _ = vec.reset(seed=[42, 43, 44, 45])
    np.testing.assert_array_equal(obs_a, obs_c)
    sync = gym.vector.SyncVectorEnv([lambda: TrackingEnv(randomize_start=True)] * 4)
    np.testing.assert_array_equal(obs_a, sync.reset(seed=42)[0])
    # different seeds, different random starts
    assert not np.array_equal(obs_a[0], obs_a[1])
    obs_d, _ = vec.reset(seed=None)  # continues each sub-environment's generator
    assert not np.array_equal(obs_d, obs_a)


def test_reset_mask_resets_only_those():
    vec = TrackingVectorEnv(3, randomize_start=True)
    vec.reset(seed=1)
    obs, _, _, _, _ = vec.step(np.zeros((3, 3), dtype=np.float32))
    mask = np.array([True, False, True])
    new, info = vec.reset(options={"reset_mask": mask})
    np.testing.assert_array_equal(new[1], obs[1])
    assert info["t"][1] == pytest.approx(0.05) and info["t"][0] == 0.0 and info["t"][2] == 0.0


def test_make_vec_returns_the_compiled_vector_env():
    envs = gym.make_vec("auvtrack/Tracking-v0", num_envs=5, control_period=0.1)
    assert isinstance(envs.unwrapped, TrackingVectorEnv)
    assert envs.num_envs == 5 and envs.unwrapped.control_period == 0.1
    assert envs.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    assert envs.single_observation_space == gym.spaces.Box(-np.inf, np.inf, (12,), np.float32)
    assert envs.observation_space.shape == (5, 12) and envs.action_space.shape == (5, 3)
    assert envs.action_space.dtype == np.float32
    obs, info = envs.reset(seed=0)
    assert obs.dtype == np.float32 and envs.observation_space.contains(obs)
    assert set(info) >= {"t", "_t", "eta", "_eta", "position_error", "_position_error"}
    assert info["eta"].shape == (5, 3) and info["_eta"].dtype == np.bool_
    envs.action_space.seed(0)
    obs, reward, term, trunc, _ = envs.step(envs.action_space.sample())
    assert envs.observation_space.contains(obs)
    assert reward.shape == (5,) and reward.dtype == np.float64
    assert term.dtype == np.bool_ and trunc.dtype == np.bool_
    sync = gym.make_vec("auvtrack/Tracking-v0", num_envs=2, vectorization_mode="sync")
    assert isinstance(sync, gym.vector.SyncVectorEnv)
    envs.close()


def test_the_sub_environment_passes_gymnasium_check_env():
    from gymnasium.utils.env_checker import check_env

    from auvtrack.environment import OceanCurrent

    for kw in (
        {**SHORT, "time_step": 0.005},
        {"current": OceanCurrent(speed=0.2, direction=1.0, speed_std=0.05)},
    ):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(TrackingEnv(**kw, sample_offset=1, sample_stride=4))
        others = [
            str(w.message)
            for w in caught
            if not any(a in str(w.message) for a in ("infinity", "not having a spec"))
        ]
        assert others == []


def test_the_returned_arrays_are_not_reused():
    vec = TrackingVectorEnv(2)
    obs0, info0 = vec.reset(seed=0)
    obs1, reward1, *_, info1 = vec.step(np.ones((2, 3), dtype=np.float32))
    assert not np.array_equal(obs0, obs1)
    keep = obs1.copy(), reward1.copy(), info1["eta"].copy()
    vec.step(-np.ones((2, 3), dtype=np.float32))
    np.testing.assert_array_equal(obs1, keep[0])
    np.testing.assert_array_equal(reward1, keep[1])
    np.testing.assert_array_equal(info1["eta"], keep[2])
    assert info0["t"][0] == 0.0


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((2, 2)), "shape"),
        (np.full((3, 3), np.nan), "finite"),
        (np.full((3, 3), 2e6), "within"),
        (np.array([["a"] * 3] * 3), "real numbers"),
    ],
)
def test_bad_actions_are_refused_before_the_plant_moves(bad, match):
    vec = TrackingVectorEnv(3)
    vec.reset(seed=0)
    with pytest.raises(ConfigError, match=match):
        vec.step(bad)
    obs, *_, info = vec.step(np.zeros((3, 3)))
    assert info["t"][0] == pytest.approx(0.05)


def test_bad_options_are_refused():
    with pytest.raises(ConfigError, match="num_envs"):
        TrackingVectorEnv(0)
    with pytest.raises(ConfigError, match="render_mode"):
        TrackingVectorEnv(2, render_mode="rgb_array")
    with pytest.raises(ConfigError, match="autoreset_mode"):
        TrackingVectorEnv(2, autoreset_mode="Disabled")
    with pytest.raises(ConfigError, match="threads"):
        TrackingVectorEnv(2, threads=2)
    with pytest.raises(ConfigError, match="control_period"):
        TrackingVectorEnv(2, control_period=0.0015)
    with pytest.raises(RuntimeError, match="reset"):
        TrackingVectorEnv(2).step(np.zeros((2, 3)))
    from auvtrack.environment import OceanCurrent

    # a drawn current in calm water would need another plant kernel
    vec = TrackingVectorEnv(2, domain=lambda i: EpisodeDraw(current=OceanCurrent(speed=0.3)))
    with pytest.raises(ConfigError, match="kernel"):
        vec.reset(seed=0)
    vec = TrackingVectorEnv(2, domain=lambda i: {"mass_scale": 1.1})
    with pytest.raises(ConfigError, match="EpisodeDraw"):
        vec.reset(seed=0)


def test_training_domain_draws_the_campaign_training_samples():
    from auvtrack.campaign import TRAINING, draw_sample, parse_campaign
    from auvtrack.campaign.domain import training_domain
    from auvtrack.config import read_toml
    from auvtrack.vehicles import paper_auv

    data = read_toml("examples/campaign.toml")
    domain = training_domain("examples/campaign.toml")
    spec = parse_campaign(data)
    nominal = paper_auv()
    for index in (0, 5):
        drawn = draw_sample(spec.uncertainty, spec.seed, index, TRAINING)
        d = domain(index)
        # params[0] is m11 (auvtrack.vehicles.dynamics.pack)
        assert d.vehicle.params[0] == pytest.approx(drawn["mass_scale"] * nominal.params[0])
        assert d.initial_position[2] == pytest.approx(math.radians(drawn["initial_heading_deg"]))
    held_out = training_domain(data, stream=0)(0)
    assert held_out.vehicle.params[0] != domain(0).vehicle.params[0]
    vec = TrackingVectorEnv(2, domain=domain, duration=1.0)
    _, info = vec.reset(seed=0)
    assert info["eta"][1][2] == pytest.approx(domain(1).initial_position[2])
