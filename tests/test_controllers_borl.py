"""B-ORL (optimized backstepping, Wen et al. 2019; docs/design.md §4)."""

import math

import numpy as np
import pytest
from conftest import kernel_step

import auvtrack
from auvtrack import ConfigError
from auvtrack.controllers import BORLController, make_controller

ETA = np.array([0.3, -0.2, 0.1])
NU = np.array([0.9, 0.1, -0.05])
REF = np.array([0.1, 0.05, 0.2, 1.0, 0.3, 0.02, 0.01, -0.04, 0.003])


def _step(ctrl, x=None, eta=ETA, nu=NU, ref=REF):
    x = ctrl.initial_state(eta, nu) if x is None else x
    tau, diag = kernel_step(ctrl, x, eta, nu, ref)
    return tau, diag, x


def test_default_gains_follow_the_equal_bandwidth_rule():
    c = BORLController()
    # linear part e'' = -(1 + g1 g2) e - (g1 + g2) e' must be e'' = -7.2 e - 6 e'
    assert c.virtual_gain + c.feedback_gain == pytest.approx(6.0)
    assert 1.0 + c.virtual_gain * c.feedback_gain == pytest.approx(7.2)
    assert c.virtual_gain == pytest.approx(3.0 - math.sqrt(2.8))


def test_law_without_networks_is_the_linear_backstepping_law():
    c = BORLController(
        initial_critic_weight=0.0, initial_actor_weight=0.0, identifier=False, kinematic_term=False
    )
    tau, diag, _ = _step(c)
    g1, g2 = c.virtual_gain, c.feedback_gain
    psi = ETA[2]
    R = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
    e = ETA - REF[0:3]
    ed = R @ NU - REF[3:6]
    dm = REF[6:9] - (1 + g1 * g2) * e - (g1 + g2) * ed
    np.testing.assert_allclose(diag["delta_m"], dm, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(tau, np.array([25.8, 24.6612, 2.76]) * (R.T @ dm), rtol=1e-12)
    np.testing.assert_allclose(diag["s"], ed + g1 * e, rtol=1e-12)  # z2
    np.testing.assert_array_equal(diag["f_hat"], 0.0)  # no identifier, nothing known
    assert "J_hat" not in diag and "e_c" not in diag  # no Bellman error in this family


def test_both_actor_laws_pull_toward_their_critics():
    c = BORLController(critic_rate_1=1.0, actor_rate_1=3.0, critic_rate_2=1.0, actor_rate_2=3.0)
    n = c.basis.size
    lay = c.state_layout()
    x = c.initial_state(ETA, NU)
    rng = np.random.default_rng(3)
    x[lay["w_actor_1"]] = rng.normal(size=3 * n)
    x[lay["w_actor_2"]] = rng.normal(size=3 * n)
    # S depends on the error only: hold the inputs and step repeatedly
    gaps = []
    for _ in range(200):
        gaps.append(
            [
                np.linalg.norm(x[lay["w_actor_1"]] - x[lay["w_critic_1"]]),
                np.linalg.norm(x[lay["w_actor_2"]] - x[lay["w_critic_2"]]),
            ]
        )
        _step(c, x)
    gaps = np.array(gaps)
    assert np.all(np.diff(gaps, axis=0) <= 1e-15)
    assert np.all(gaps[-1] < gaps[0] - 1e-4)


def test_identifier_is_driven_by_z2():
    c = BORLController(initial_critic_weight=0.0, initial_actor_weight=0.0)
    _, diag, x = _step(c)
    lay = c.state_layout()
    wf = x[lay["w_identifier"]].reshape(-1, 3)
    z2 = diag["s"]
    # one Euler step from W_f = 0: W_f = dt Gamma S_f z2^T, rank one with columns along z2
    col_ratio = wf[0] / z2
    np.testing.assert_allclose(col_ratio, col_ratio[0], rtol=1e-10)
    assert col_ratio[0] > 0


@pytest.mark.parametrize(
    "option, value",
    [
        ("virtual_gain", -1.0),
        ("feedback_gain", float("nan")),
        ("critic_rate_1", -0.1),
        ("identifier", "yes"),
        ("identifier_gain", -1.0),
        ("identifier_frame", "world"),
        ("identifier_neurons", 0),
        ("identifier_rbf_width", 0.0),
        ("virtual_derivative", "magic"),
        ("nominal_inertia", (1.0, 2.0)),
        ("nominal_coriolis_damping", 1),
        ("n_neurons", 2.5),
        ("tau_max", (80.0, -1.0, 5.0)),
        ("sample_time", 0.0),
    ],
)
def test_bad_options_name_the_option(option, value):
    with pytest.raises(ConfigError, match=option):
        BORLController(**{option: value})


def test_settings_rebuild_and_registry():
    c = make_controller(
        "b-orl", identifier_gain=7.0, nominal_coriolis_damping=True, identifier_frame="body"
    )
    twin = BORLController(**c.settings())
    np.testing.assert_array_equal(twin.params_vector(), c.params_vector())
    assert c.settings()["identifier_gain"] == 7.0


def test_short_paper_run():
    res = auvtrack.simulate(auvtrack.scenarios.paper(controller="b-orl", duration=5.0))
    assert res.status == "ok"
    assert res.controller == "b-orl"
    assert np.isfinite(res.wa_norm).all() and np.isfinite(res.f_hat).all()
    assert np.abs(res.tau).max() <= 80.0
    # the initial 5.4 m offset is mostly gone after 5 s
    z = auvtrack.metrics.comprehensive_error(res)
    assert z[0] > 5.0 and z[-1] < 2.0


@pytest.mark.slow
@pytest.mark.parametrize("noise", [False, True])
def test_paper_run_90s(noise):
    res = auvtrack.simulate(auvtrack.scenarios.paper(controller="b-orl", sensor_noise=noise))
    assert res.status == "ok"
    z = auvtrack.metrics.comprehensive_error(res)
    assert z[-1] < 0.01  # observed 0.0005
    assert z[res.t > 10.0].max() < 0.1  # observed 0.018
    assert np.abs(res.nu).max() < 10.0
    iae = auvtrack.metrics.iae(res, 10.0)
    assert np.all(iae < 0.2)  # observed [0.040 0.025 0.016] clean, [0.048 0.036 0.016] noisy


def _rot(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _basis(z, centres, w):
    return np.exp(-((z[:, None] - centres[None, :]) ** 2).sum(0) / w**2)


@pytest.mark.parametrize("frame", ["inertial", "body"])
def test_one_step_against_a_numpy_rederivation_with_analytic_alpha_dot(frame):
    """Random weights, identifier and nominal C, D on, yaw near the wrap: delta_m, tau, z2,
    f_hat and every weight after one step against numpy; alpha' (analytic in the kernel)
    against a central finite difference of alpha(z1, W_a1) along z1' and the actor law.
    ``frame = "body"``: f_hat = R(psi) W_f^T S_f(nu), W_f driven by R(psi)^T z2."""
    from auvtrack.vehicles import paper_auv

    veh = paper_auv()
    m = veh.mass

    def cd(nu):
        u, v, r = nu
        return (
            np.array([-m[1] * v * r, m[0] * u * r, (m[1] - m[0]) * u * v])
            + veh.damping_matrix(nu) @ nu
        )

    rng = np.random.default_rng(1)
    eta = np.array([0.3, -0.2, 3.1])
    nu = np.array([0.9, 0.1, -0.05])
    ref = np.array([0.1, 0.05, -3.0, 1.0, 0.3, 0.02, 0.01, -0.04, 0.003])
    dt = 1e-3
    c = BORLController(nominal_coriolis_damping=True, identifier_frame=frame)
    n, nf = c.basis.size, c.identifier_basis.size
    x = rng.normal(size=c.initial_state(eta, nu).size) * 0.3
    x0 = x.copy()
    tau, diag = kernel_step(c, x, eta, nu, ref, dt=dt)

    def w_(off, rows):
        return x0[off : off + 3 * rows].reshape(rows, 3)

    wc1, wa1, wc2, wa2, wf = w_(0, n), w_(3 * n, n), w_(6 * n, n), w_(9 * n, n), w_(12 * n, nf)
    ctr, wid = c.basis.centres, c.basis.width
    rot = _rot(eta[2])
    z1 = eta - ref[:3]
    z1[2] = (z1[2] + np.pi) % (2 * np.pi) - np.pi
    s1 = _basis(z1, ctr, wid)

    def alpha(z, wa):
        return ref[3:6] - c.virtual_gain * z - 0.5 * wa.T @ _basis(z, ctr, wid)

    z2 = rot @ nu - alpha(z1, wa1)
    s2 = _basis(np.concatenate([z1, z2]), ctr, wid)
    sf = _basis(nu, c.identifier_basis.centres, c.identifier_basis.width)
    f_known = rot @ np.array([-nu[2] * nu[1], nu[2] * nu[0], 0]) - rot @ (cd(nu) / m)
    body = frame == "body"
    f_hat = (rot @ (wf.T @ sf) if body else wf.T @ sf) + f_known
    z1_dot = rot @ nu - ref[3:6]
    wa1_dot = -np.outer(s1, s1) @ (c.actor_rate_1 * (wa1 - wc1) + c.critic_rate_1 * wc1)
    h = 1e-6
    alpha_dot = (
        alpha(z1 + h * z1_dot, wa1 + h * wa1_dot) - alpha(z1 - h * z1_dot, wa1 - h * wa1_dot)
    ) / (2 * h) + ref[6:9]
    dm = -z1 - c.feedback_gain * z2 - 0.5 * wa2.T @ s2 - f_hat + alpha_dot
    np.testing.assert_allclose(diag["delta_m"], dm, atol=1e-8)
    np.testing.assert_allclose(tau, m * (rot.T @ dm), rtol=1e-9, atol=1e-7)
    np.testing.assert_allclose(diag["s"], z2, atol=1e-12)
    np.testing.assert_allclose(diag["f_hat"], f_hat, atol=1e-12)
    after = [
        wc1 - dt * c.critic_rate_1 * np.outer(s1, s1) @ wc1,
        wa1 + dt * wa1_dot,
        wc2 - dt * c.critic_rate_2 * np.outer(s2, s2) @ wc2,
        wa2 - dt * np.outer(s2, s2) @ (c.actor_rate_2 * (wa2 - wc2) + c.critic_rate_2 * wc2),
        wf
        + dt
        * c.identifier_gain
        * (np.outer(sf, rot.T @ z2 if body else z2) - c.identifier_leakage * wf),
    ]
    np.testing.assert_allclose(x, np.concatenate([a.ravel() for a in after]), atol=1e-12)
    assert diag["wa_norm"] == pytest.approx(np.sqrt((wa1**2).sum() + (wa2**2).sum()))
    assert diag["wc_norm"] == pytest.approx(np.sqrt((wc1**2).sum() + (wc2**2).sum()))


def test_state_is_two_actor_critic_pairs_then_the_identifier():
    c = BORLController(n_neurons=5, identifier_neurons=4, initial_critic_weight=0.3)
    lay = c.state_layout()
    assert lay == {
        "w_critic_1": slice(0, 15),
        "w_actor_1": slice(15, 30),
        "w_critic_2": slice(30, 45),
        "w_actor_2": slice(45, 60),
        "w_identifier": slice(60, 72),
    }
    x = c.initial_state(ETA, NU)
    assert x.shape == (72,)
    np.testing.assert_array_equal(x[0:15], 0.3)
    np.testing.assert_array_equal(x[30:45], 0.3)
    np.testing.assert_array_equal(x[15:30], c.initial_actor_weight)
    np.testing.assert_array_equal(x[45:60], c.initial_actor_weight)
    np.testing.assert_array_equal(x[60:], 0.0)  # f_hat(0) = 0
