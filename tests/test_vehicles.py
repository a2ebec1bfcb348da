import numpy as np
import pytest

import auvtrack
from auvtrack import ConfigError
from auvtrack.vehicles import Vehicle, paper_auv

NU = np.array([0.8, -0.3, 0.2])


def test_paper_parameters_and_limits():
    veh = paper_auv()
    np.testing.assert_array_equal(veh.mass_matrix(), np.diag([25.8, 24.6612, 2.76]))
    np.testing.assert_array_equal(veh.tau_max, [80.0, 80.0, 5.0])


def test_damping_matrix_against_hand_values():
    u, v, r = NU
    expected = np.array([
        [0.7225 + 1.3274 * abs(u) + 5.8664 * v * v, 0.0, 0.0],
        [0.0, 0.8612 + 36.2823 * abs(v) + 8.05 * abs(r), -0.1079 + 0.845 * abs(v) + 3.45 * abs(r)],
        [0.0, -0.1052 - 5.0437 * abs(v) - 0.13 * abs(r), 1.9 - 0.08 * abs(v) + 0.75 * abs(r)],
    ])
    np.testing.assert_allclose(paper_auv().damping_matrix(NU), expected, rtol=0, atol=1e-14)
    # the numbers themselves, computed by hand: d11 = 0.7225 + 1.06192 + 0.527976
    assert paper_auv().damping_matrix(NU)[0, 0] == pytest.approx(2.312396, abs=1e-12)


def test_coriolis_is_the_papers_and_skew_symmetric():
    u, v, _ = NU
    c = paper_auv().coriolis(NU)
    expected = np.array([[0, 0, -24.6612 * v], [0, 0, 25.8 * u], [24.6612 * v, -25.8 * u, 0]])
    np.testing.assert_allclose(c, expected, atol=1e-14)
    np.testing.assert_allclose(c, -c.T, atol=1e-14)


def test_disturbance_against_hand_values():
    u, v, r = NU
    np.testing.assert_allclose(paper_auv().disturbance_force(NU),
                               [0.0, 0.01 * u * u + 0.5, -0.1 * r ** 3 + np.sin(v)], atol=1e-14)


def test_derivatives_are_eq1():
    veh = paper_auv()
    eta = np.array([1.0, -2.0, 0.7])
    tau = np.array([10.0, -5.0, 1.5])
    eta_dot, nu_dot = veh.derivatives(eta, NU, tau)
    np.testing.assert_allclose(eta_dot, veh.rotation(0.7) @ NU, atol=1e-14)
    rhs = tau - veh.coriolis(NU) @ NU - veh.damping_matrix(NU) @ NU - veh.disturbance_force(NU)
    np.testing.assert_allclose(nu_dot, np.linalg.solve(veh.mass_matrix(), rhs), atol=1e-13)


def test_rotation_is_orthogonal():
    r = Vehicle.rotation(1.1)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-15)
    assert np.linalg.det(r) == pytest.approx(1.0)


@pytest.mark.parametrize("field,kwargs", [
    ("vehicle.mass", {"mass": [1.0, -1.0, 1.0]}),
    ("vehicle.mass", {"mass": [1.0, 1.0]}),
    ("vehicle.tau_max", {"tau_max": [1.0, 0.0, 1.0]}),
    ("vehicle.damping", {"damping": np.zeros((3, 3))}),
    ("vehicle.disturbance", {"disturbance": np.full((3, 13), np.nan)}),
])
def test_bad_vehicle_data_names_the_field(field, kwargs):
    base = dict(mass=[1.0, 1.0, 1.0], damping=np.zeros((3, 3, 7)), disturbance=np.zeros((3, 13)),
                tau_max=[1.0, 1.0, 1.0])
    base.update(kwargs)
    with pytest.raises(ConfigError, match=field):
        Vehicle(**base)


def test_vehicle_is_data_a_second_vehicle_runs_in_the_same_loop():
    heavy = Vehicle(mass=2 * paper_auv().mass, damping=paper_auv().damping,
                    disturbance=np.zeros((3, 13)), tau_max=[160.0, 160.0, 10.0], name="heavy")
    res = auvtrack.simulate(auvtrack.scenarios.paper(vehicle=heavy, duration=5.0))
    assert res.ok
    assert np.isfinite(res.eta).all()
