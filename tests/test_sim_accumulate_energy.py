"""One energy: the compiled loop's running sum (simulate_batch, sweeps, campaigns) and the
summary of simulate's Result integrate the same applied input, what the vehicle gets."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import auvtrack
from auvtrack import metrics
from auvtrack.actuators import ActuatorDynamics
from auvtrack.config.inert import InputWarning
from auvtrack.environment import Environment
from auvtrack.thrusters import Thruster, ThrusterLayout


def _otter(**simulation):
    cfg = {
        "simulation": {"duration": 20.0, "time_step": 0.01, **simulation},
        "vehicle": {"preset": "otter"},
        "thrusters": {"preset": "otter"},
        "reference": {"kind": "line", "speed": 0.5},
        "initial": {"position": [0.0, 0.5], "heading_deg": 0.0},
        "controller": {"kind": "pid"},
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InputWarning)  # the Otter's sway, said elsewhere
        return auvtrack.config.build(cfg)


def _instant_layout() -> ThrusterLayout:
    # no dynamics: the loop's sum must allocate the held command itself; limits the
    # paper's PID exceeds, so the allocation clips and redistributes
    common = dict(forward_limit=30.0, reverse_limit=30.0)
    return ThrusterLayout(
        (
            Thruster("surge", l_x=0.0, l_y=0.0, **common),  # type: ignore[arg-type]
            Thruster("bow", l_x=1.0, l_y=0.0, kind="tunnel", **common),  # type: ignore[arg-type]
            Thruster("stern", l_x=-1.0, l_y=0.0, kind="tunnel", **common),  # type: ignore[arg-type]
        )
    )


CASES = {
    "thruster lag": lambda: auvtrack.scenarios.paper(
        "pid",
        duration=20.0,
        environment=Environment(actuators=ActuatorDynamics(time_constant=0.2, rate_limit=100.0)),
    ),
    "otter with thrusters": _otter,
    "instant thrusters": lambda: auvtrack.scenarios.paper(
        "pid", duration=10.0, environment=Environment(actuators=_instant_layout())
    ),
    "diverged otter": lambda: _otter(divergence_bound=0.52),
}


@pytest.mark.parametrize("case", list(CASES))
def test_batch_energy_is_the_summary_of_simulate(case):
    sc = CASES[case]()
    res = auvtrack.simulate(sc)
    want = metrics.summary(res, 0.0)["energy"]
    got = auvtrack.simulate_batch([sc], threads=1, t0=0.0).row(0)["energy"]
    assert res.status == ("diverged" if case.startswith("diverged") else "ok"), res.message
    assert np.isfinite(want) and want > 0.0
    assert got == pytest.approx(want, rel=1e-12, abs=0.0)
    # and it is the integral of the applied input, not of the saturated command, which
    # differs here (the lag, the thrusters' states, the allocation's clipping)
    tau_sat = res.environment["tau_sat"]
    finite = np.all(np.isfinite(tau_sat), axis=1)
    of_command = np.trapezoid(np.sum(tau_sat[finite] ** 2, axis=1), res.t[finite])
    assert abs(of_command - want) > 1e-6 * want


def test_the_paper_run_energy_is_the_saturated_command():
    # no actuator dynamics: the applied input is the saturated command, as before
    sc = auvtrack.scenarios.paper("pid", duration=5.0)
    res = auvtrack.simulate(sc)
    got = auvtrack.simulate_batch([sc], threads=1, t0=0.0).row(0)["energy"]
    want = np.trapezoid(np.sum(res.tau**2, axis=1), res.t)
    assert got == pytest.approx(want, rel=1e-12)
