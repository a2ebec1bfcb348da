import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

import auvtrack
from auvtrack.metrics import comprehensive_error, iae

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))


def test_paper_run_is_bounded_and_tracks(paper_result):
    res = paper_result
    assert res.status == "ok"
    assert res.t.shape == (90001,) and res.eta.shape == (90001, 3)
    assert res.t[-1] == pytest.approx(90.0)
    assert np.isfinite(res.eta).all() and np.isfinite(res.tau).all()
    z = comprehensive_error(res)
    assert z[0] == pytest.approx(np.linalg.norm([-2.0, 5.0, -np.pi / 8 - np.arctan(4 / 7)]))
    assert z[-5000:].max() < 0.05  # last 5 s within 5 cm / rad
    assert np.all(np.abs(res.tau) <= [80, 80, 5])


def test_paper_iae_is_near_table1(paper_result):
    """Table 1 (t0 = 10 s): 1.547, 1.169, 0.2477. We accept 40 %: the paper leaves
    several choices open (docs/design.md §3) and the report states ours."""
    ours = iae(paper_result, 10.0)
    np.testing.assert_allclose(ours, [1.547, 1.169, 0.2477], rtol=0.4)


def test_matches_the_hand_written_loop(paper_result):
    from handwritten import simulate_handwritten

    eta, tau = simulate_handwritten(90.0)
    np.testing.assert_allclose(paper_result.eta, eta, rtol=0, atol=1e-9)
    np.testing.assert_allclose(paper_result.tau, tau, rtol=0, atol=1e-7)


def test_bit_identical_repeats():
    sc = auvtrack.scenarios.paper(sensor_noise=True, duration=56.0, seed=4)
    a, b = auvtrack.simulate(sc), auvtrack.simulate(sc)
    for name, arr in a.series().items():
        np.testing.assert_array_equal(
            arr, getattr(b, name) if hasattr(b, name) else b.series()[name], err_msg=name
        )
    assert list(a.diagnostics) == list(b.diagnostics)
    for name, arr in a.diagnostics.items():
        np.testing.assert_array_equal(arr, b.diagnostics[name], err_msg=name)
    assert a.seed == 4


def test_divergence_is_reported_with_its_time():
    # a 50 ms sample period with K_s = 600 is far beyond the discrete stability limit
    sc = auvtrack.scenarios.paper(
        duration=20.0,
        time_step=0.05,
        controller_options={"feedback_gain": 600.0, "sample_time": 0.05},
        tau_max=(1e9, 1e9, 1e9),
    )
    res = auvtrack.simulate(sc)
    assert res.status == "diverged"
    assert 0 < res.t_stop < 20.0
    assert "t =" in res.message
    assert len(res.t) < 401
    assert np.isfinite(res.eta[:-1]).all()


def test_record_every_decimates_the_same_run():
    full = auvtrack.simulate(auvtrack.scenarios.paper(duration=3.0))
    dec = auvtrack.simulate(auvtrack.scenarios.paper(duration=3.0, record_every=10))
    np.testing.assert_array_equal(dec.t, full.t[::10])
    np.testing.assert_array_equal(dec.eta, full.eta[::10])
    np.testing.assert_array_equal(dec.e_c, full.e_c[::10])


def test_progress_is_reported_in_chunks():
    seen = []
    res = auvtrack.simulate(
        auvtrack.scenarios.paper(duration=12.0), progress=seen.append, chunk_seconds=2.0
    )
    assert res.ok
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= 6
    whole = auvtrack.simulate(auvtrack.scenarios.paper(duration=12.0))
    np.testing.assert_array_equal(res.eta, whole.eta)


def test_zero_order_hold_at_a_slower_controller():
    sc = auvtrack.scenarios.paper(duration=10.0, controller_options={"sample_time": 0.01})
    res = auvtrack.simulate(sc)
    assert res.ok
    # the command changes only at controller samples
    changes = np.flatnonzero(np.any(np.diff(res.tau_cmd, axis=0) != 0, axis=1)) + 1
    assert np.all(changes % 10 == 0)
    assert comprehensive_error(res)[-1] < 0.2


def test_observer_velocity_option_runs():
    res = auvtrack.simulate(
        auvtrack.scenarios.paper(duration=30.0, controller_options={"velocity_source": "observer"})
    )
    assert res.ok
    assert comprehensive_error(res)[-1] < 0.3


def test_record_every_keeps_the_final_sample():
    full = auvtrack.simulate(auvtrack.scenarios.paper(duration=2.0))
    dec = auvtrack.simulate(auvtrack.scenarios.paper(duration=2.0, record_every=7))
    assert dec.t[-1] == pytest.approx(2.0) and dec.t[-2] == pytest.approx(1.995)
    np.testing.assert_array_equal(dec.eta[-1], full.eta[-1])
    np.testing.assert_array_equal(dec.eta[:-1], full.eta[:-1:7])
    sparse = auvtrack.simulate(auvtrack.scenarios.paper(duration=1.0, record_every=100000))
    np.testing.assert_array_equal(sparse.t, [0.0, 1.0])


def test_a_run_too_large_for_memory_is_refused_before_work():
    with pytest.raises(auvtrack.ConfigError, match="simulation.duration.*GiB"):
        auvtrack.simulate(auvtrack.scenarios.paper(duration=1e7))


def test_the_size_check_counts_three_series_per_thruster(monkeypatch):
    import importlib

    sim_mod = importlib.import_module("auvtrack.sim.simulate")  # the module, not the function
    base = dict(duration=100.0, time_step=0.001, n_diag=0, n_inputs=3, n_extra=0)
    n = sim_mod.check_run_size(**base)
    # the least memory (in 64 KiB steps) that holds a run without thrusters: two thrusters
    # (6 series of n + 2 rows, 4.8 MB) no longer fit in it
    lo, hi = 0, 2**20
    while hi - lo > 1:
        mid = (lo + hi) // 2
        monkeypatch.setattr(sim_mod, "_physical_memory", lambda m=mid: 2 * m * 2**16)
        try:
            sim_mod.check_run_size(**base)
            hi = mid
        except auvtrack.ConfigError:
            lo = mid
    plain = hi * 2**16
    monkeypatch.setattr(sim_mod, "_physical_memory", lambda: 2 * plain)
    sim_mod.check_run_size(**base)
    with pytest.raises(auvtrack.ConfigError, match="GiB"):
        sim_mod.check_run_size(**base, n_thrusters=2)
    monkeypatch.setattr(sim_mod, "_physical_memory", lambda: 2 * (plain + 6 * (n + 2) * 8))
    sim_mod.check_run_size(**base, n_thrusters=2)


def test_a_kernel_writing_past_its_diagnostics_is_named():
    from auvtrack.controllers import ProposedController

    class Short(ProposedController):
        name = "short"
        diagnostics = (("s", 3), ("f_hat", 3))  # the kernel writes 19 entries

    sc = auvtrack.scenarios.paper(duration=0.01)
    sc = dataclasses.replace(sc, controller=Short())
    with pytest.raises(RuntimeError, match=r"short: the kernel writes diag\[6\]"):
        auvtrack.simulate(sc)
    with pytest.raises(RuntimeError, match="past the 6 entries"):
        Short().step(0.0, [0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0])
