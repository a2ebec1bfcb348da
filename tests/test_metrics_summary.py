"""The summary's faster sums give the bits of the straightforward numpy formulas.

:func:`auvtrack.metrics.summary` sums each column in sample order on contiguous columns
(``series._column_sums``) and shares intermediate values between its metrics. Here every
key it computes that way is recomputed with plain numpy (``np.trapezoid`` over the masked
samples, ``.sum(axis=0)``, ``np.max(axis=0)``, ``np.mean``), on real runs, and must be equal
to the last bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from auvtrack import metrics
from auvtrack.metrics import series
from auvtrack.scenarios import paper
from auvtrack.sim import simulate

T0 = 10.0
CHANNELS = ("x", "y", "psi")


def _wrapped_error(res) -> np.ndarray:
    e = res.eta - res.eta_d
    e[:, 2] = (e[:, 2] + np.pi) % (2 * np.pi) - np.pi
    return e


def _track(res, e) -> np.ndarray:
    v = res.eta_d_dot[:, :2]
    moving = v[:, 0] ** 2 + v[:, 1] ** 2 > 1e-18
    pi_p = np.where(moving, np.arctan2(v[:, 1], v[:, 0]), res.eta_d[:, 2])
    c, s = np.cos(pi_p), np.sin(pi_p)
    return np.column_stack([c * e[:, 0] + s * e[:, 1], -s * e[:, 0] + c * e[:, 1]])


def _steps(a: np.ndarray) -> np.ndarray:
    d = np.abs(np.diff(a, axis=0))
    return np.where(np.isfinite(d), d, 0.0)


def straightforward(res, t0: float) -> dict:
    """The keys :func:`metrics.summary` computes with its own sums, in plain numpy."""
    t, e = res.t, _wrapped_error(res)
    w, w0 = t >= t0 - 1e-12, t >= -1e-12  # the windows from t0 and from 0, as masks
    tw, ew = t[w], e[w]
    span = tw[-1] - tw[0]
    track = _track(res, e)[w]
    tm = np.asarray(res.settings["tau_max"], float)
    tc = float(res.settings["controller"].get("sample_time") or 0.0)
    out = {
        "iae": np.trapezoid(np.abs(ew), tw, axis=0),
        "iae0": np.trapezoid(np.abs(e[w0]), t[w0], axis=0),
        "ise": np.trapezoid(ew**2, tw, axis=0),
        "itae": np.trapezoid(tw[:, None] * np.abs(ew), tw, axis=0),
        "rms": np.sqrt(np.trapezoid(ew**2, tw, axis=0) / span),
        "peak": np.max(np.abs(ew), axis=0),
        "saturated": np.mean(np.abs(res.tau_cmd - res.tau) > 1e-9, axis=0),
        "command_variation": _steps(res.tau_cmd).sum(axis=0) / (t[-1] - t[0]),
        "command_variation_t0": _steps(res.tau_cmd[w]).sum(axis=0) / span,
        "command_rate_peak": np.max(
            _steps(res.tau_cmd) / np.maximum(np.diff(t), tc)[:, None], axis=0
        ),
    }
    row = {f"{k}_{c}": float(x) for k, v in out.items() for c, x in zip(CHANNELS, v, strict=True)}
    row["energy"] = float(np.trapezoid(np.sum(res.tau[w0] ** 2, axis=1), t[w0]))
    row["z_final"] = float(np.linalg.norm(e, axis=1)[-1])
    ratio = np.abs(res.tau_cmd) / tm
    row["command_peak_ratio"] = float(np.max(np.where(np.isfinite(ratio), ratio, 0.0)))
    for which, i in (("along", 0), ("cross", 1)):
        row[f"{which}_track_iae"] = float(np.trapezoid(np.abs(track), tw, axis=0)[i])
        row[f"{which}_track_rms"] = float(np.sqrt(np.trapezoid(track**2, tw, axis=0) / span)[i])
        row[f"{which}_track_peak"] = float(np.max(np.abs(track), axis=0)[i])
    return row


@pytest.fixture(scope="module")
def runs():
    """Real runs: the proposed controller calm (its transient saturates), PID with the
    Remark 6 sensor noise (a chattering command), B-ORL sampled every 10 ms."""
    return {
        "proposed": simulate(paper("proposed", duration=30.0)),
        "pid+noise": simulate(paper("pid", sensor_noise=True, seed=3, duration=30.0)),
        "b-orl 10 ms": simulate(
            paper("b-orl", duration=30.0, controller_options={"sample_time": 0.01})
        ),
    }


@pytest.mark.parametrize("name", ["proposed", "pid+noise", "b-orl 10 ms"])
@pytest.mark.parametrize("t0", [T0, 0.0, 17.3])
def test_summary_equals_the_straightforward_numpy_to_the_bit(runs, name, t0):
    res = runs[name]
    assert res.ok
    got = metrics.summary(res, t0)
    want = straightforward(res, t0)
    for key, value in want.items():
        assert got[key] == value, (key, got[key], value)
    assert got["iae_x"] > 0 and got["command_variation_y"] > 0


def test_summary_of_fortran_ordered_series_is_the_same(runs):
    """A Result read from a MATLAB file may hold column-major arrays: numpy then sums some
    columns pairwise, and the summary follows it (as it always has), within 1e-12."""
    res = runs["pid+noise"]
    copy = type(res)(**{**vars(res)})
    for name in ("eta", "eta_d", "tau", "tau_cmd"):
        setattr(copy, name, np.asfortranarray(getattr(res, name)))
    got, before = metrics.summary(copy, T0), metrics.summary(res, T0)
    assert list(got) == list(before)
    want = straightforward(copy, T0)
    for key, value in want.items():
        assert got[key] == value, key
        assert got[key] == pytest.approx(before[key], rel=1e-12), key


@pytest.mark.parametrize("order", ["C", "F"])
def test_column_sums_add_in_numpys_order(order):
    rng = np.random.default_rng(7)
    # magnitudes over ten decades: any other order of the additions shows in the last bits
    y = rng.normal(size=(20_001, 3)) * 10.0 ** rng.uniform(-5, 5, size=(20_001, 1))
    y = np.asarray(y, order=order)
    got = series._column_sums(y)
    want = y.sum(axis=0)
    np.testing.assert_array_equal(got, want)
    t = np.cumsum(rng.uniform(0.5, 1.5, size=y.shape[0])) * 1e-3
    np.testing.assert_array_equal(series._integral(t, y), np.trapezoid(y, t, axis=0))
    # numpy sums a C-ordered array's rows in order, not pairwise as a contiguous column
    # (which differs in the last bits here): the order _column_sums keeps
    pairwise = np.ascontiguousarray(y.T).sum(axis=1)
    assert np.array_equal(want, pairwise) == (order == "F")


def test_column_max_propagates_nan_like_numpy():
    y = np.arange(12.0).reshape(4, 3)
    y[2, 1] = np.nan
    np.testing.assert_array_equal(series._column_max(y), np.max(y, axis=0))


def test_an_unsorted_grid_keeps_the_masked_window(runs):
    """The window of a grid that is not sorted is the mask's samples, not a tail."""
    res = runs["proposed"]
    n = len(res.t)
    order = np.r_[np.arange(n // 2, n), np.arange(n // 2)]  # the second half first
    shuffled = type(res)(**{**vars(res)})
    for name in ("t", "eta", "eta_d", "eta_d_dot", "tau", "tau_cmd", "nu", "eta_d_ddot"):
        setattr(shuffled, name, getattr(res, name)[order])
    t, rows = series._window(shuffled, T0)
    assert not isinstance(rows, slice)
    np.testing.assert_array_equal(t, shuffled.t[shuffled.t >= T0 - 1e-12])
    e = _wrapped_error(shuffled)[rows]
    np.testing.assert_array_equal(
        metrics.iae(shuffled, T0), np.trapezoid(np.abs(e), shuffled.t[rows], axis=0)
    )
