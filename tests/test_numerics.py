"""The compiled helpers every kernel shares (auvtrack._numerics), against numpy."""

import math

import numpy as np
import pytest

from auvtrack._numerics import (
    body_to_inertial,
    divide,
    exact_inverse,
    inertial_velocity,
    nominal_force,
    rotate,
    rotate_back,
    saturation_excess,
    tracking_error,
    wrap_angle,
)


def _rot(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@pytest.mark.parametrize("psi", [0.0, 0.7, -2.9, 3.5])
def test_rotations_are_R_and_its_transpose(psi):
    a = np.array([0.8, -0.3, 0.05])
    c, s = math.cos(psi), math.sin(psi)
    tol = {"rtol": 1e-14, "atol": 1e-15}
    np.testing.assert_allclose(rotate(c, s, a[0], a[1]), (_rot(psi) @ a)[:2], **tol)
    np.testing.assert_allclose(rotate_back(c, s, a[0], a[1]), (_rot(psi).T @ a)[:2], **tol)
    np.testing.assert_allclose(inertial_velocity(c, s, a), _rot(psi) @ a, **tol)
    out = np.empty(3)
    body_to_inertial(psi, a, out)
    np.testing.assert_allclose(out, _rot(psi) @ a, **tol)


def test_nominal_force_inverts_delta_m_of_eq_6():
    psi = 0.4
    m = np.array([9.0, 25.8, 24.6612, 2.76])  # offset 1: a parameter vector's slot
    a = np.array([0.2, -1.1, 0.3])
    out = np.array(nominal_force(m, 1, math.cos(psi), math.sin(psi), a[0], a[1], a[2]))
    np.testing.assert_allclose(out, np.diag(m[1:]) @ _rot(psi).T @ a, rtol=1e-14)
    # eq. (6): delta_m = R M^-1 delta gives the acceleration back
    np.testing.assert_allclose(_rot(psi) @ (out / m[1:]), a, rtol=1e-14)


def test_saturation_excess_is_what_eq_2_cuts():
    limits = np.array([0.0, 80.0, 80.0, 5.0])
    tau = np.array([95.0, -30.0, -7.5])
    np.testing.assert_allclose(saturation_excess(tau, limits, 1), [-15.0, 0.0, 2.5])
    assert saturation_excess(np.array([80.0, -80.0, 5.0]), limits, 1) == (0.0, 0.0, 0.0)


def test_wrap_angle():
    assert wrap_angle(math.pi + 0.1) == pytest.approx(-math.pi + 0.1)
    assert wrap_angle(-0.2) == pytest.approx(-0.2)


def test_tracking_error_is_pose_minus_reference_with_the_yaw_wrapped():
    eta = np.array([1.5, -2.0, 3.0])
    ref = np.array([1.0, 0.5, -3.0, 0.2, -0.1, 0.05, 9.0, 9.0, 9.0])  # eta_d'' is not read
    e = tracking_error(eta, ref, 0.7, 0.3, -0.4)
    want_yaw = 6.0 - 2.0 * math.pi  # 3 - (-3) = 6 rad is -0.283 rad the short way round
    np.testing.assert_allclose(e, [0.5, -2.5, want_yaw, 0.5, 0.4, -0.45], rtol=0, atol=1e-15)


@pytest.mark.parametrize("d", [4.0, 0.25, 2.0**-1000, 3.61, 1.0e-310, 5.0e307])
def test_divide_is_the_division_bit_for_bit(d):
    """divide multiplies only by an exact inverse (d a power of two): x / d to the last bit."""
    inv = exact_inverse(d)
    assert (inv != 0.0) == (d in (4.0, 0.25, 2.0**-1000))
    rng = np.random.default_rng(0)
    xs = np.concatenate([rng.normal(size=200) * 10.0 ** rng.integers(-300, 300, 200), [0.0, -0.0]])
    xs = np.concatenate([xs, [5e-324, 1.7e308, -3e-310]])
    for x in map(float, xs):
        q = divide(x, d, inv)
        assert q == x / d or (math.isnan(q) and math.isnan(x / d))
        assert math.copysign(1.0, q) == math.copysign(1.0, x / d)
