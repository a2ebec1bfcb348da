"""The thrusters' own series in a Result: allocated force, state and force produced, saved
by `auvtrack run` with the allocation error; checked against the layout by hand."""

from __future__ import annotations

import csv
import json
import math
import warnings

import numpy as np
import pytest

import auvtrack
from auvtrack.cli import main
from auvtrack.config.inert import InputWarning
from auvtrack.signals import THRUSTER_SERIES
from auvtrack.thrusters import Thruster, ThrusterLayout, layout


def _config(name: str, duration: float = 40.0, **simulation) -> dict:
    return {
        "simulation": {"duration": duration, "time_step": 0.01, **simulation},
        "vehicle": {"preset": name},
        "thrusters": {"preset": name},
        "reference": {"kind": "line", "speed": 0.5},
        "initial": {"position": [0.0, 0.5], "heading_deg": 0.0},
        "controller": {"kind": "pid"},
    }


def _build(cfg: dict):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)  # the Otter's sway, said elsewhere
        return auvtrack.config.build(cfg)


@pytest.fixture(scope="module")
def otter_run():
    return auvtrack.simulate(_build(_config("otter")))


def test_the_recorded_forces_through_b_are_the_applied_tau(otter_run):
    res, lay = otter_run, layout("otter")
    assert res.status == "ok", res.message
    assert list(res.thrusters) == list(THRUSTER_SERIES)
    n = res.t.size
    for key in THRUSTER_SERIES:
        assert res.thrusters[key].shape == (n, 2)
    f = res.thrusters["thrust"]
    # tau = B f, by hand: both propellers push ahead, 0.395 m either side of the centre line
    np.testing.assert_allclose(res.tau[:, 0], f[:, 0] + f[:, 1], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(res.tau[:, 1], 0.0)
    np.testing.assert_allclose(res.tau[:, 2], 0.395 * (f[:, 0] - f[:, 1]), rtol=0, atol=1e-12)
    # the allocated forces produce the saturated command but for the allocation error
    b = lay.configuration
    np.testing.assert_allclose(
        res.thrusters["thrust_cmd"] @ b.T + res.environment["allocation_error"],
        res.environment["tau_sat"],
        rtol=0,
        atol=1e-12,
    )
    assert np.all(res.thrusters["thrust_cmd"] <= lay.upper + 1e-12)
    assert np.all(res.thrusters["thrust_cmd"] >= lay.lower - 1e-12)


def test_a_thrusters_steady_force_is_its_thrust_curve(otter_run):
    res, lay = otter_run, layout("otter")
    n = res.thrusters["thruster_state"]
    f = res.thrusters["thrust"]
    for j, t in enumerate(lay.thrusters):
        # f = k n|n| at every sample (k_pos ahead, k_neg astern) ...
        k = np.where(n[:, j] >= 0, t.k_pos, t.k_neg)
        np.testing.assert_allclose(f[:, j], k * n[:, j] * np.abs(n[:, j]), rtol=1e-12, atol=0)
    # ... and on the straight line, settled after 40 s (400 T_n), the shaft speed is the
    # curve's inverse of the allocated force: the force produced is the one asked for
    end = res.thrusters["thrust_cmd"][-1]
    assert np.all(end > 1.0)  # both propellers push ahead against the drag at 0.5 m/s
    np.testing.assert_allclose(f[-1], end, rtol=1e-6)
    np.testing.assert_allclose(n[-1], np.sqrt(end / lay.thrusters[0].k_pos), rtol=1e-6)


def test_columns_name_each_thruster_with_its_unit(otter_run):
    res = otter_run
    cols, units = res.columns(), res.units
    for key, unit in (("thrust_cmd", "N"), ("thruster_state", "rad/s"), ("thrust", "N")):
        for side, j in (("port", 0), ("starboard", 1)):
            np.testing.assert_array_equal(cols[f"{key}_{side}"], res.thrusters[key][:, j])
            assert units[f"{key}_{side}"] == unit
    assert res.descriptions["thrust_port"].startswith("force each thruster produces")


def test_a_force_lag_and_an_instant_thruster_in_one_layout():
    # a surge thruster with a force lag (state: its force, unit N) and two instant sway
    # thrusters (their allocated force acts at once; their state stays 0)
    side = dict(l_y=0.0, kind="tunnel", forward_limit=40, reverse_limit=40)
    lay = ThrusterLayout(
        (
            Thruster("surge", 0.0, 0.0, forward_limit=60, reverse_limit=60, time_constant=0.2),
            Thruster("bow", l_x=1.0, **side),  # type: ignore[arg-type]
            Thruster("stern", l_x=-1.0, **side),  # type: ignore[arg-type]
        )
    )
    sc = auvtrack.scenarios.paper(
        "pid", duration=3.0, environment=auvtrack.environment.Environment(actuators=lay)
    )
    res = auvtrack.simulate(sc)
    assert res.status == "ok", res.message
    thr = res.thrusters
    assert res.thruster_info["thruster_state"].units == ("N", "N", "N")
    np.testing.assert_array_equal(thr["thruster_state"][:, 1:], 0.0)
    np.testing.assert_array_equal(thr["thrust"][:, 1:], thr["thrust_cmd"][:, 1:])
    np.testing.assert_array_equal(thr["thrust"][:, 0], thr["thruster_state"][:, 0])
    np.testing.assert_allclose(thr["thrust"] @ lay.configuration.T, res.tau, rtol=0, atol=1e-12)
    # the lagged surge force lags its command: 0 at t = 0 while the command is not
    assert thr["thrust"][0, 0] == 0.0 and abs(thr["thrust_cmd"][0, 0]) > 1.0


def test_a_run_without_thrusters_has_none():
    res = auvtrack.simulate(auvtrack.scenarios.paper("pid", duration=1.0))
    assert res.thrusters == {} and res.thruster_info == {}
    assert "thrusters" not in res.meta()
    assert not any(c.startswith("thrust") for c in res.columns())


def test_a_diverged_run_with_thrusters_still_gives_its_result():
    # the stop's last row has no command: NaN allocation there, the states' force kept
    res = auvtrack.simulate(_build(_config("cybership2", 5.0, divergence_bound=0.3)))
    assert res.status == "diverged"
    assert np.all(np.isnan(res.thrusters["thrust_cmd"][-1]))
    assert np.all(np.isnan(res.environment["allocation_error"][-1]))
    assert np.all(np.isfinite(res.thrusters["thrust"][-1]))  # every CS2 thruster lags
    np.testing.assert_allclose(
        res.thrusters["thrust"][-1] @ layout("cybership2").configuration.T, res.tau[-1], atol=1e-15
    )


def test_auvtrack_run_saves_them_with_the_allocation_error(capsys, tmp_path):
    cfg = tmp_path / "otter.toml"
    cfg.write_text(
        "[simulation]\nduration = 2.0\ntime_step = 0.01\n"
        '[vehicle]\npreset = "otter"\n[thrusters]\npreset = "otter"\n'
        '[reference]\nkind = "line"\nspeed = 0.5\n'
        "[initial]\nposition = [0.0, 0.5]\nheading_deg = 0.0\n"
        '[controller]\nkind = "pid"\n'
    )
    out = tmp_path / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)
        code = main(["run", str(cfg), "--out", str(out), "--save", "npz,csv", "--no-figures"])
    assert code == 0, capsys.readouterr().err
    back = auvtrack.Result.load_npz(out / "timeseries.npz")
    assert list(back.thrusters) == list(THRUSTER_SERIES)
    assert back.thruster_info["thrust"].channels == ("port", "starboard")
    np.testing.assert_allclose(
        back.thrusters["thrust"] @ layout("otter").configuration.T, back.tau, rtol=0, atol=1e-12
    )
    assert "allocation_error" in back.environment
    with np.load(out / "timeseries.npz") as z:
        meta = json.loads(str(z["meta"]))
    assert meta["thrusters"]["thruster_state"]["units"] == ["rad/s", "rad/s"]
    with (out / "timeseries.csv").open() as fh:
        header = next(csv.reader(fh))
    for col in ("thrust_cmd_port", "thruster_state_starboard", "thrust_port", "allocation_error_N"):
        assert col in header, col


def test_response_by_hand():
    # one force-lag thruster ahead and one instant one astern on the centre line, both
    # surge: the allocation splits X equally (unit weights), the residual is what exceeds
    lay = ThrusterLayout(
        (
            Thruster("a", l_x=1.0, l_y=0.0, forward_limit=10, reverse_limit=5, time_constant=1.0),
            Thruster("b", l_x=-1.0, l_y=0.0, forward_limit=10, reverse_limit=5),
        )
    )
    tau = np.array([[8.0, 0.0, 0.0], [30.0, 0.0, 0.0], [math.nan] * 3])
    states = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    commanded, produced, residual = lay.response(states, tau)
    np.testing.assert_array_equal(commanded[:2], [[4.0, 4.0], [10.0, 10.0]])
    np.testing.assert_array_equal(residual[:2], [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]])
    np.testing.assert_array_equal(produced[:2], [[1.0, 4.0], [2.0, 10.0]])
    assert np.isnan(commanded[2]).all() and np.isnan(residual[2]).all()
    assert produced[2, 0] == 3.0 and np.isnan(produced[2, 1])


def test_simulate_batch_records_the_same_thruster_series(otter_run):
    sc = _build(_config("otter"))
    got = auvtrack.simulate_batch([sc], threads=1, record=True).results[0]
    assert list(got.thrusters) == list(THRUSTER_SERIES)
    for key in THRUSTER_SERIES:
        np.testing.assert_array_equal(got.thrusters[key], otter_run.thrusters[key])
    assert got.thruster_info == otter_run.thruster_info
