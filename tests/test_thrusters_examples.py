"""examples/cybership2_allocation.toml: CyberShip II on its thrusters tracks the paper's
path (scaled), as docs/guidance.md reports."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import auvtrack
from auvtrack import metrics
from auvtrack.config import build, load_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "cybership2_allocation.toml"


@pytest.fixture(scope="module")
def run():
    sc = build(load_config(EXAMPLE))
    return sc, auvtrack.simulate(sc)


def test_the_example_runs_through_the_cybership2_layout(run):
    sc, res = run
    assert sc.environment.thrusters is not None and sc.environment.thrusters.r == 5
    np.testing.assert_allclose(sc.tau_max, [2.0, 1.633, 1.056], atol=5e-4)
    assert res.thrusters["thrust"].shape == (res.t.size, 5)


def test_the_example_tracks_with_little_saturation(run):
    _, res = run
    s = metrics.summary(res, 10.0)
    assert res.status == "ok" and s["verdict"] == "tracked"
    # the numbers docs/guidance.md gives (PID, default gains), to their printed digits
    assert s["iae_x"] == pytest.approx(0.231, abs=5e-4)
    assert s["rms_x"] < 0.02 and s["rms_y"] < 0.005
    assert max(s["saturated_x"], s["saturated_y"], s["saturated_psi"]) < 0.15
    # after the transient the thrusters give what is asked: the allocation error is small
    m = res.t >= 10.0
    err = res.environment["allocation_error"][m]
    rms = np.sqrt(np.trapezoid(err**2, res.t[m], axis=0) / (res.t[m][-1] - res.t[m][0]))
    assert np.all(rms < 0.1)
