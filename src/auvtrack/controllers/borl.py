"""B-ORL: optimized backstepping with two actor-critic pairs (Wen, Ge, Chen, Tu and Wang,
"Adaptive tracking control of surface vessel using optimized backstepping technique",
IEEE Trans. Cybernetics 49(9), 2019), the paper's ref. [21].

The paper names this baseline but does not print its law; this is the
reconstruction of docs/design.md §4 on the transformed model (eq. 7),
eta' = omega, omega' = f(xi) + delta_m:

* step 1: z1 = eta - eta_d, virtual velocity alpha = eta_d' - gamma1 z1 - 1/2 W_a1^T S1(z1);
* step 2: z2 = omega - alpha, intermediate control
  delta_m = -z1 - gamma2 z2 - 1/2 W_a2^T S2(Z2) - f_hat + alpha', Z2 = [z1; z2];
* applied force delta = M_nom R^T delta_m (nominal inertia);
* simplified critic/actor laws for both pairs, RBF identifier for f driven by z2
  (inertial frame, or, as an option, the body-frame term rotated by R(psi)).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._numerics import inertial_velocity, rotate, rotate_back, tracking_error
from .base import Controller
from .identifier import (
    IDENTIFIER_OPTIONS,
    SHARED_HEAD,
    SHARED_OFFSETS,
    SHARED_TAIL,
    IdentifierBaseline,
    actor_critic_column,
    actor_critic_rates,
    actor_critic_update,
    command_from_delta_m,
    gaussian_basis,
    identifier_update,
    known_dynamics,
    net_output,
    networks,
    sum_squares,
)
from .options import INITIAL_WEIGHTS, Option, Options, basis_options


def _gamma_pair(position_gain: float, velocity_gain: float) -> tuple[float, float]:
    """gamma1 <= gamma2 with gamma1 + gamma2 = k_v and 1 + gamma1 gamma2 = k_p."""
    disc = (velocity_gain / 2.0) ** 2 - (position_gain - 1.0)
    if disc < 0.0:
        raise ValueError(
            f"no real gamma1, gamma2 give position gain {position_gain} and "
            f"velocity gain {velocity_gain}"
        )
    r = math.sqrt(disc)
    return velocity_gain / 2.0 - r, velocity_gain / 2.0 + r


DEFAULT_GAMMA1, DEFAULT_GAMMA2 = _gamma_pair(7.2, 6.0)


# --- options, declared once (constructor, settings, [controller] schema, docs) ----
OPTIONS = Options(
    Option(
        "virtual_gain",
        DEFAULT_GAMMA1,
        unit="1/s",
        symbol="gamma_1",
        equation="Wen et al. (2019)",
        doc="virtual control gain (step 1)",
        gt=0.0,
        le=1.0e3,
        search=(0.13, 13.0),
    ),
    Option(
        "feedback_gain",
        DEFAULT_GAMMA2,
        unit="1/s",
        symbol="gamma_2",
        equation="Wen et al. (2019)",
        doc="control gain (step 2)",
        gt=0.0,
        le=1.0e3,
        search=(0.47, 47.0),
    ),
    *actor_critic_rates("_1", "critic rate of pair 1 (over z1)", "actor rate of pair 1"),
    *actor_critic_rates("_2", "critic rate of pair 2 (over [z1; z2])", "actor rate of pair 2"),
    *basis_options(what="S1(z1) and S2([z1; z2])"),
    *INITIAL_WEIGHTS,
    Option(
        "virtual_derivative",
        "analytic",
        choices={"analytic": 1.0, "identifier": 0.0},
        doc='alpha\' in delta_m: "analytic" from measured signals and the actor law, '
        '"identifier" left to the identifier, as docs/design.md prints it',
    ),
    Option(
        "identifier_frame",
        "inertial",
        choices={"inertial": 0.0, "body": 1.0},
        equation="eq. (6)",
        doc='what the identifier learns: "inertial" f itself, from nu alone '
        "(docs/design.md), although the unknown part of f, -R(psi) M^-1 (C nu + D nu + d), "
        'depends on psi through R(psi); "body" the body-frame term -M^-1 (C nu + D nu + d), '
        "rotated: f_hat = R(psi) W_f^T S_f(nu), with W_f driven by R(psi)^T z2",
    ),
    *IDENTIFIER_OPTIONS.replace(identifier_gain={"default": 20.0, "search": (2.0, 200.0)}),
)

# --- parameter vector layout: offsets follow from the declaration -------------
PARAMS = OPTIONS.layout(
    "virtual_gain",
    "feedback_gain",
    "critic_rate_1",
    "actor_rate_1",
    "critic_rate_2",
    "actor_rate_2",
    *SHARED_HEAD,
    "virtual_derivative",
    "identifier_frame",
    *SHARED_TAIL,
)
P_G1 = PARAMS.offset("virtual_gain")  # gamma1, virtual control gain (step 1)
P_G2 = PARAMS.offset("feedback_gain")  # gamma2, control gain (step 2)
P_GC1 = PARAMS.offset("critic_rate_1")  # critic rate gamma_c1
P_GA1 = PARAMS.offset("actor_rate_1")  # actor rate gamma_a1
P_GC2 = PARAMS.offset("critic_rate_2")  # critic rate gamma_c2
P_GA2 = PARAMS.offset("actor_rate_2")  # actor rate gamma_a2
P_ADOT = PARAMS.offset("virtual_derivative")  # 1: analytic alpha_dot; 0: identifier
P_ID_BODY = PARAMS.offset("identifier_frame")  # 1: f_hat = R(psi) W_f^T S_f(nu)
# the shared entries (identifier.SHARED_OFFSETS); the actor-critic basis is S1 and S2
P_GF, P_SIGMA, P_ID, P_MODEL, P_ROT, P_WIDTH, P_FWIDTH, P_N, P_NF, P_VP, P_CENTRES = map(
    PARAMS.offset, SHARED_OFFSETS
)


@njit(cache=True)
def borl_step(p, x, t, dt, eta_m, nu_m, ref, tau_cmd, diag):
    """One sample of B-ORL; see :class:`BORLController`. State layout:
    [W_c1, W_a1, W_c2, W_a2] (each N x 3) then W_f (NF x 3), all row major."""
    n, nf, centres, fcentres = networks(p, P_N, P_NF, P_CENTRES)
    oc1 = 0
    oa1 = 3 * n
    oc2 = 6 * n
    oa2 = 9 * n
    of = 12 * n
    g1 = p[P_G1]
    g2 = p[P_G2]
    width = p[P_WIDTH]
    psi = eta_m[2]
    cp = math.cos(psi)
    sp = math.sin(psi)

    # one scratch allocation per sample, sliced into the working vectors
    work = np.empty(15 + 3 * n + nf)
    zz = work[0:6]  # Z2 = [z1; z2]
    zd1 = work[6:9]  # z1' = omega - eta_d'
    fk = work[9:12]  # known part of f, inertial frame
    phi1 = work[12 : 12 + n]
    phi2 = work[12 + n : 12 + 2 * n]
    dphi1 = work[12 + 2 * n : 12 + 3 * n]  # S1_j' = grad S1_j . z1'
    phif = work[12 + 3 * n : 12 + 3 * n + nf]
    fid = work[12 + 3 * n + nf : 15 + 3 * n + nf]  # identifier output, inertial frame

    # eq. (6): omega = R(psi) nu from the measured velocity
    om0, om1, om2 = inertial_velocity(cp, sp, nu_m)
    # Wen et al. (2019) step 1 / docs/design.md §4: z1 = eta - eta_d
    # (yaw wrapped, docs/design.md §2)
    zz[0], zz[1], zz[2], zd1[0], zd1[1], zd1[2] = tracking_error(eta_m, ref, om0, om1, om2)
    ss1 = gaussian_basis(zz, 3, centres, width, phi1)
    # Wen et al. (2019) step 1 / docs/design.md §4: alpha = eta_d' - gamma1 z1 - 1/2 W_a1^T S1(z1)
    a0 = ref[3] - g1 * zz[0] - 0.5 * net_output(x, oa1, n, 3, phi1, 0)
    a1 = ref[4] - g1 * zz[1] - 0.5 * net_output(x, oa1, n, 3, phi1, 1)
    a2 = ref[5] - g1 * zz[2] - 0.5 * net_output(x, oa1, n, 3, phi1, 2)
    # step 2: z2 = omega - alpha
    zz[3] = om0 - a0
    zz[4] = om1 - a1
    zz[5] = om2 - a2
    gaussian_basis(zz, 6, centres, width, phi2)

    # identifier f_hat = W_f^T S_f(nu) (docs/design.md §4), plus the known part of f (eq. 6)
    known_dynamics(p, P_VP, p[P_ROT] > 0.5, p[P_MODEL] > 0.5, psi, nu_m, fk)
    use_id = p[P_ID] > 0.5
    body = p[P_ID_BODY] > 0.5
    fid[0] = fid[1] = fid[2] = 0.0
    if use_id:
        gaussian_basis(nu_m, 3, fcentres, p[P_FWIDTH], phif)
        for k in range(3):
            fid[k] = net_output(x, of, nf, 3, phif, k)
        if body:
            # eq. (6): the unknown part of f is -R(psi) M^-1 (C nu + D nu + d), R(psi) times a
            # function of nu only; the identifier learns that body-frame term, R(psi) rotates it
            fid[0], fid[1] = rotate(cp, sp, fid[0], fid[1])

    # alpha' (analytic): eta_d'' - gamma1 z1' - 1/2 (W_a1'^T S1 + W_a1^T S1'),
    # with W_a1'^T S1 = -||S1||^2 g_k from the actor law and S1_j' = grad S1_j . z1'
    use_adot = p[P_ADOT] > 0.5
    if use_adot:
        w2 = width * width
        for j in range(n):
            dj = 0.0
            for i in range(3):
                dj += (zz[i] - centres[j]) * zd1[i]
            dphi1[j] = (-2.0 / w2) * phi1[j] * dj
    # BORLController.diagnostics: s = z2 at 0..2, f_hat at 3..5, delta_m at 6..8,
    # ||W_a|| at 9, ||W_c|| at 10
    for k in range(3):
        adot = 0.0
        if use_adot:
            _, _, gk = actor_critic_column(x, oc1, oa1, n, 3, phi1, k, p[P_GC1], p[P_GA1])
            wsdot = net_output(x, oa1, n, 3, dphi1, k)
            adot = ref[6 + k] - g1 * zd1[k] - 0.5 * (-ss1 * gk + wsdot)
        fh = fid[k]
        # Wen et al. (2019) step 2 / docs/design.md §4:
        # delta_m = -z1 - gamma2 z2 - 1/2 W_a2^T S2(Z2) - f_hat (+ alpha', see the class docs)
        diag[6 + k] = (
            -zz[k] - g2 * zz[3 + k] - 0.5 * net_output(x, oa2, n, 3, phi2, k) - fh - fk[k] + adot
        )
        diag[3 + k] = fh + fk[k]  # 0 when neither identifier nor known terms are on
        diag[k] = zz[3 + k]
    command_from_delta_m(p, P_VP, cp, sp, diag, tau_cmd)  # docs/design.md §4: M_nom R^T delta_m
    diag[9] = math.sqrt(sum_squares(x, oa1, 3 * n) + sum_squares(x, oa2, 3 * n))
    diag[10] = math.sqrt(sum_squares(x, oc1, 3 * n) + sum_squares(x, oc2, 3 * n))

    # Wen et al. (2019) simplified laws, both actor-critic pairs (docs/design.md §4)
    actor_critic_update(x, oc1, oa1, n, 3, phi1, p[P_GC1], p[P_GA1], dt)
    actor_critic_update(x, oc2, oa2, n, 3, phi2, p[P_GC2], p[P_GA2], dt)
    # docs/design.md §4: W_f' = Gamma (S_f z2^T - sigma W_f); in the body frame z2 is rotated by
    # R(psi)^T, since z2^T R(psi) W_f~^T S_f = (R^T z2)^T W_f~^T S_f in the Lyapunov derivative
    if use_id:
        z0, z1 = zz[3], zz[4]
        if body:
            z0, z1 = rotate_back(cp, sp, zz[3], zz[4])
        identifier_update(x, of, nf, phif, z0, z1, zz[5], p[P_GF], p[P_SIGMA], dt)


class BORLController(IdentifierBaseline, Controller):
    """B-ORL: optimized backstepping with two actor-critic pairs and an RBF identifier.

    A reconstruction of Wen et al. (2019) as docs/design.md §4 specifies it
    (the paper, Li, Wang and Ma 2023, names it but does not print its law). On
    the transformed model (eq. 7):

    * z1 = eta - eta_d; alpha = eta_d' - gamma1 z1 - 1/2 W_a1^T S1(z1);
    * z2 = R nu - alpha; delta_m = -z1 - gamma2 z2 - 1/2 W_a2^T S2([z1; z2]) - f_hat + alpha';
    * delta = M_nom R^T delta_m;
    * critic W_ci' = -gamma_ci S_i S_i^T W_ci, actor
      W_ai' = -S_i S_i^T (gamma_ai (W_ai - W_ci) + gamma_ci W_ci), i = 1, 2;
    * identifier f_hat = W_f^T S_f(nu), W_f' = Gamma (S_f z2^T - sigma W_f); with
      ``identifier_frame = "body"``, f_hat = R(psi) W_f^T S_f(nu) and
      W_f' = Gamma (S_f (R(psi)^T z2)^T - sigma W_f).

    ``f_hat`` above is the identifier plus whatever part of f the controller is
    told (``kinematic_term``, ``nominal_coriolis_damping``). alpha' is computed
    analytically from measured signals and the actor law (``virtual_derivative``
    = "analytic"), as standard backstepping does; docs/design.md §4 leaves it out of the
    printed law, and "identifier" reproduces that (the identifier then has to
    absorb -alpha' along with f).

    Linear part after cancellation: z1' = -gamma1 z1 + z2, z2' = -z1 - gamma2 z2, i.e.
    e'' = -(1 + gamma1 gamma2) e - (gamma1 + gamma2) e'. The equal-bandwidth rule of
    docs/design.md §4 (position gain 7.2, velocity gain 6, as the proposed K_s s term)
    gives gamma1 + gamma2 = 6 and gamma1 gamma2 = 6.2: gamma1 = 3 - sqrt(2.8) = 1.3267,
    gamma2 = 3 + sqrt(2.8) = 4.6733 (the slower pole on the outer loop).

    Defaults: gamma_c = 1, gamma_a = 2 for both pairs are this library's choice (Wen et
    al.'s values are for a different vessel), with gamma_a > gamma_c so the actor settles
    between 0 and the critic (see :mod:`auvtrack.controllers.identifier`); time constant
    1 / (gamma ||S||^2), about 0.8 s (S1) and 1.2 s (S2) near zero error; learning stalls
    (||S||^2 < 0.03) for errors of about 2 and more. The basis is the proposed
    controller's. Gamma = 20: a sweep 3 ... 40 on the paper scenario, summed IAE from
    10 s falls from 0.25 to 0.08 and is flat beyond 20; sigma = 0.01 as the paper's
    Omega_i. S_f: 12 RBFs on [-3, 3], width 2 (covers the speeds of the paper's run,
    about 1 m/s). The options are declared once in ``OPTIONS`` (see docs/controllers.md).
    """

    name = "b-orl"
    label = "B-ORL"
    color = "tab:green"
    description = (
        "Reconstruction (the paper cites ref. [21], Wen et al. 2019, but prints no law): "
        "optimised backstepping. Two backstepping steps on the transformed model, each "
        "with its own actor-critic pair (four networks): a virtual velocity from the "
        "position error, then the intermediate control from the velocity error, the "
        "simplified critic/actor laws of that family, the nominal inertia to map it to "
        "forces, and an RBF identifier for the unknown dynamics. Gains give the same "
        "linear bandwidth as the proposed K_s s term (the equal-bandwidth rule): "
        "γ1 + γ2 = 6 and 1 + γ1γ2 = 7.2. One choice beyond the printed design, an option: "
        "the intermediate control adds the derivative α̇ of the virtual control, computed "
        "analytically (virtual_derivative = analytic; 'identifier' leaves it to the "
        "identifier), without which the equal-bandwidth rule does not hold."
    )
    kernel = borl_step
    networks = (("_1", 3), ("_2", 3))  # state: W_c1, W_a1, W_c2, W_a2 (N x 3 each), W_f
    options = OPTIONS
    params = PARAMS
