import ast
import inspect

import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.config import build_scenario, parse_config
from auvtrack.controllers import CONTROLLERS, PYTHON_CONTROLLERS, PolicyController, policy
from auvtrack.controllers import observation as low
from auvtrack.controllers.policy import pd_policy
from auvtrack.envs import observation as high


def test_a_policy_in_simulate_matches_the_environment():
    pytest.importorskip("gymnasium")
    from auvtrack.envs import TrackingEnv

    env = TrackingEnv(duration=10.0)
    obs, _ = env.reset(seed=0)
    for _ in range(200):
        obs, _, terminated, truncated, info = env.step(pd_policy(obs))
    sc = auvtrack.scenarios.paper(PolicyController(policy=pd_policy), duration=10.0)
    res = auvtrack.simulate(sc)
    assert res.status == "ok" and res.t[-1] == pytest.approx(10.0)
    np.testing.assert_allclose(res.eta[-1], info["eta"], atol=1e-9)
    np.testing.assert_allclose(res.tau[-2], info["tau"], atol=1e-9)  # held from 9.95 s
    assert np.all(np.abs(res.tau) <= np.array([80.0, 80.0, 5.0]) + 1e-12)  # eq. (2)


def test_policy_from_a_config_runs_at_its_own_sample_time():
    cfg = parse_config({"controller": {"kind": "policy"}, "simulation": {"duration": 2.0}})
    assert cfg.controller.options["sample_time"] == 0.05
    assert cfg.controller.options["policy"] == "auvtrack.controllers.policy:pd_policy"
    res = auvtrack.simulate(build_scenario(cfg))
    assert res.status == "ok"
    # the command is held over each 50 ms sample
    k = np.flatnonzero(np.any(np.diff(res.tau_cmd, axis=0) != 0, axis=1)) + 1
    assert np.all(k % 50 == 0)
    assert "policy" in PYTHON_CONTROLLERS and "policy" not in CONTROLLERS


def test_bad_policies_are_config_errors():
    with pytest.raises(ConfigError, match="^controller.policy: cannot import"):
        PolicyController(policy="auvtrack:no_such_policy")
    with pytest.raises(ConfigError, match="^controller.policy: no such model file"):
        PolicyController(policy="missing.zip")
    ctrl = PolicyController(policy=lambda obs: np.zeros(2))
    with pytest.raises(ConfigError, match=r"returned shape \(2,\)"):
        ctrl.step(0.0, [0, 0, 0], [0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 0, 0])


def test_the_observation_lives_below_the_environments():
    """The policy controller's observation is the environment's, defined in controllers
    (envs re-exports it), so controllers import nothing from envs."""
    assert high.tracking_observation is low.tracking_observation
    assert high.OBS_NAMES == low.OBS_NAMES == tuple(high.OBS_NAMES)
    tree = ast.parse(inspect.getsource(policy))
    imported = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert not any("envs" in m for m in imported), imported
