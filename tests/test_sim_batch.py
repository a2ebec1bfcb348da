"""simulate_batch: the same trajectories as simulate(), whatever the threads and the mix."""

import math

import numba
import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.controllers import CONTROLLERS

NOISE = auvtrack.SensorNoise(start=0.5, stop=1.5)


def _assert_same_result(a, b):
    assert (a.status, a.message, a.t_stop) == (b.status, b.message, b.t_stop)
    for name, arr in a.series().items():
        np.testing.assert_array_equal(arr, b.series()[name], err_msg=name)


def _mixed():
    """Every controller, two RBF sizes, two durations, white, held and coloured noise and none,
    another reference, and a diverging case."""
    out = [
        auvtrack.scenarios.paper(controller=kind, sensor_noise=NOISE, seed=i, duration=2.0)
        for i, kind in enumerate(CONTROLLERS)
    ]
    out.append(
        auvtrack.scenarios.paper(duration=1.3, record_every=7, controller_options={"n_neurons": 5})
    )
    out.append(
        auvtrack.scenarios.paper(reference=auvtrack.references.CircleReference(), duration=1.0)
    )
    # noise held over the controller period and coloured: the general draw, cut to the window
    held = auvtrack.SensorNoise(start=0.5, stop=1.5, hold="controller", correlation_time=0.05)
    out.append(
        auvtrack.scenarios.paper(
            duration=2.0, sensor_noise=held, seed=3, controller_options={"sample_time": 0.005}
        )
    )
    out.append(
        auvtrack.scenarios.paper(
            duration=20.0,
            time_step=0.05,
            controller_options={"feedback_gain": 600.0, "sample_time": 0.05},
            tau_max=(1e9, 1e9, 1e9),
        )
    )
    return out


def test_bit_identical_to_simulate_case_by_case_and_over_threads():
    scs = _mixed()
    one = auvtrack.simulate_batch(scs, threads=1, record=True)
    two = auvtrack.simulate_batch(scs, threads=2, record=True)
    assert one.status[-1] == "diverged" and set(one.status[:-1]) == {"ok"}
    np.testing.assert_array_equal(one.metrics, two.metrics)
    assert one.status == two.status and one.message == two.message
    for sc, a, b in zip(scs, one.results, two.results, strict=True):
        ref = auvtrack.simulate(sc)
        _assert_same_result(ref, a)
        _assert_same_result(ref, b)
    # metrics only: the same numbers without keeping any series
    bare = auvtrack.simulate_batch(scs, threads=2)
    assert bare.results is None
    np.testing.assert_array_equal(bare.metrics, one.metrics)


def test_parallel_copy_does_not_depend_on_numba_threads():
    scs = [auvtrack.scenarios.paper(sensor_noise=NOISE, seed=s, duration=2.0) for s in range(5)]
    runs = []
    for n in (1, 2):
        numba.set_num_threads(n)
        try:
            runs.append(auvtrack.simulate_batch(scs, threads=n).metrics)
        finally:
            numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    np.testing.assert_array_equal(runs[0], runs[1])
    # different seeds, different noise, different metrics
    assert len(set(runs[0][:, 0].tolist())) == 5


def test_rows_come_as_cases_finish():
    scs = [auvtrack.scenarios.paper(duration=d) for d in (0.5, 1.5, 1.0)]
    seen = {}
    res = auvtrack.simulate_batch(
        scs, threads=2, t0=0.0, on_case=lambda i, row: seen.setdefault(i, row)
    )
    assert sorted(seen) == [0, 1, 2]
    for i in range(3):
        assert seen[i] == res.row(i)
    assert [res.row(i)["t_stop"] for i in range(3)] == [0.5, 1.5, 1.0]


def test_t0_per_case_and_bad_input():
    sc = auvtrack.scenarios.paper(duration=2.0)
    res = auvtrack.simulate_batch([sc, sc], t0=[0.0, 1.0], threads=1)
    assert res.row(0)["iae_x"] == res.row(0)["iae0_x"]
    assert res.row(1)["iae_x"] < res.row(1)["iae0_x"]
    assert not math.isnan(res.row(1)["rms_y"])
    with pytest.raises(ConfigError, match="scenarios"):
        auvtrack.simulate_batch([])
    with pytest.raises(ConfigError, match="threads"):
        auvtrack.simulate_batch([sc], threads=0)
    with pytest.raises(ConfigError, match="t0"):
        auvtrack.simulate_batch([sc], t0=[1.0, 2.0])
    with pytest.raises(ConfigError, match="t0"):
        auvtrack.simulate_batch([sc], t0=-1.0)
    with pytest.raises(ConfigError, match=r"scenarios\[0\]"):
        auvtrack.simulate_batch([{"duration": 1}])


def test_a_batch_too_large_for_memory_is_refused_before_work():
    big = auvtrack.scenarios.paper(duration=1e7)
    with pytest.raises(ConfigError, match="scenarios: 1 cases need .* GiB"):
        auvtrack.simulate_batch([big], record=False)
    with pytest.raises(ConfigError, match="record=False"):
        auvtrack.simulate_batch(
            [auvtrack.scenarios.paper(duration=1e6, sensor_noise=True)] * 8, record=True
        )


def test_a_python_controller_runs_through_simulate_in_the_same_batch():
    from auvtrack import metrics
    from auvtrack.controllers.policy import PolicyController

    py = auvtrack.scenarios.paper(PolicyController(sample_time=0.01), duration=2.0, time_step=0.01)
    compiled = auvtrack.scenarios.paper(duration=2.0)
    res = auvtrack.simulate_batch([py, compiled], t0=0.5, threads=2, record=True)
    _assert_same_result(auvtrack.simulate(py), res.results[0])
    want = metrics.summary(auvtrack.simulate(py), 0.5)
    assert res.row(0)["iae_x"] == want["iae_x"] and res.status == ["ok", "ok"]


def _forced(**sections):
    """A short paper run in a plant of the environment package (config sections as dicts)."""
    from auvtrack.config import build_scenario

    cfg = {"simulation": {"duration": 2.0}, **sections}
    return build_scenario(cfg)


FORCED = {
    "current": {"current": {"speed": 0.2, "direction_deg": 90.0}},
    "gauss-markov current": {
        "current": {"speed": 0.2, "direction_deg": 45.0, "speed_std": 0.05, "time_constant": 5}
    },
    "waves + lag": {
        "waves": {"significant_height": 1.0, "peak_period": 4.0},
        "actuators": {"time_constant": [0.2, 0.2, 0.1], "rate_limit": [200.0, 200.0, 20.0]},
    },
    "cybership2 in a current": {
        "vehicle": {"preset": "cybership2"},
        "current": {"speed": 0.1, "direction_deg": 90.0},
        "controller": {"kind": "pid"},
    },
}


def test_bit_identical_to_simulate_in_currents_waves_and_with_actuators():
    scs = [_forced(**s) for s in FORCED.values()]
    # the same pair of kernels in several layouts, and a calm case between them
    scs.insert(2, auvtrack.scenarios.paper(duration=2.0))
    res = auvtrack.simulate_batch(scs, threads=2, record=True)
    for sc, got in zip(scs, res.results, strict=True):
        _assert_same_result(auvtrack.simulate(sc), got)
    bare = auvtrack.simulate_batch(scs, threads=1)
    np.testing.assert_array_equal(bare.metrics, res.metrics)
