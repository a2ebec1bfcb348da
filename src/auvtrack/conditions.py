"""Design conditions of the proposed controller: ESO (Theorem 1) and Theorem 2.

Checks the gains of a configuration against the sufficient conditions the
paper states for its stability results (Li, Wang and Ma 2023):

* eq. (15): beta1 beta2 > beta3 (channel by channel, diagonal gains);
* A(e) of eq. (12) Hurwitz, so that a positive definite Gamma solves eq. (13);
* Theorem 2: Lambda > I; K_s > (7 + 2 rho^2 + ||Lambda||_F^2) / 2 with
  rho = ||R(psi) M^-1||_F = ||M^-1||_F (R orthogonal) from the nominal inertia M
  of the vehicle; K_chi > 5/2 I; l_a >= l_c^2 (Appendix B, before eq. B.7).

The remaining parts of Theorem 2 (l_a > l_c^2 + phi_bar/16 W*^T W*, the bound on
l_c) and eq. (14) (lambda > gamma_fdot) involve the unknown ideal weights W* or
the unknown bound on f_dot and cannot be checked from the gains;
:data:`UNCHECKABLE` lists them.

The conditions are read from a controller and an inertia, not from a config (this module is
below :mod:`auvtrack.config`, docs/design.md §1): :func:`auvtrack.config.check_conditions`
checks the proposed controller of a config.
"""

from __future__ import annotations

import numpy as np

from .observers import ExtendedStateObserver
from .observers.eso import error_matrix

__all__ = ["gain_conditions", "all_pass", "UNCHECKABLE"]

UNCHECKABLE = (
    "eq. (14) λ > γ_ḟ: needs the unknown bound on the derivative of f",
    "Theorem 2, l_a > l_c² + (φ̄/16) W*ᵀW*: needs the unknown ideal weights W*",
    "Theorem 2, l_c > (1/16) sup W*ᵀ (∂φ/∂sᵀ)(∂ᵀφ/∂s) W*: needs W*",
)


def _row(key, condition, source, lhs, relation, rhs, passed, note=""):
    lhs = np.atleast_1d(np.asarray(lhs, dtype=float))
    rhs = np.atleast_1d(np.asarray(rhs, dtype=float))
    return {
        "id": key,
        "condition": condition,
        "source": source,
        "lhs": lhs.tolist(),
        "relation": relation,
        "rhs": rhs.tolist(),
        "passed": bool(passed),
        "note": note,
    }


def gain_conditions(controller, mass) -> list[dict]:
    """Evaluate the checkable conditions for a proposed controller on a vehicle of inertia ``mass``.

    Parameters
    ----------
    controller : auvtrack.controllers.ProposedController
        Read for its gains: ``eso_beta1``, ``eso_beta2``, ``eso_beta3`` (eq. 10),
        ``filter_gain`` (Λ), ``feedback_gain`` (K_s), ``aux_gain`` (K_χ),
        ``actor_rate`` (l_a) and ``critic_rate`` (l_c).
    mass : array_like, shape (3,)
        Diagonal of the vehicle's inertia M [kg, kg, kg m²], the ρ of Theorem 2.

    Returns
    -------
    list of dict
        One per condition, with keys ``id``, ``condition`` (text), ``source``
        (equation), ``lhs`` and ``rhs`` (lists of floats, one per channel or a
        single value), ``relation`` (">", "≥", "<"), ``passed`` (bool) and ``note``.

    See Also
    --------
    auvtrack.config.check_conditions : the same for the proposed controller of a config.
    """
    ctrl = controller
    rows = []

    # Theorem 1: ESO
    b1, b2, b3 = ctrl.eso_beta1, ctrl.eso_beta2, ctrl.eso_beta3
    eso = ExtendedStateObserver(b1, b2, b3)
    rows.append(_row("eso_eq15", "β1 β2 > β3", "eq. (15)", b1 * b2, ">", b3, eso.condition_eq15()))
    max_re = float(np.max(np.linalg.eigvals(error_matrix(b1, b2, b3)).real))
    rows.append(
        _row(
            "eso_hurwitz",
            "A(e) Hurwitz: max Re λ < 0",
            "eq. (12)",
            max_re,
            "<",
            0.0,
            eso.is_hurwitz(),
        )
    )

    # Theorem 2
    lam = ctrl.filter_gain
    rows.append(_row("lambda", "Λ > I", "Theorem 2", lam, ">", np.ones(3), bool(np.all(lam > 1.0))))
    mass = np.asarray(mass, dtype=float)
    rho2 = float(np.sum(1.0 / mass**2))  # ||R M^-1||_F^2 = ||M^-1||_F^2
    lam_f2 = float(np.sum(lam**2))  # ||Lambda||_F^2, Lambda diagonal
    bound = (7.0 + 2.0 * rho2 + lam_f2) / 2.0
    rows.append(
        _row(
            "k_s",
            "K_s > (7 + 2ϱ² + ‖Λ‖_F²) / 2",
            "Theorem 2",
            ctrl.feedback_gain,
            ">",
            bound,
            ctrl.feedback_gain > bound,
            note=f"ϱ = ‖M⁻¹‖_F = {np.sqrt(rho2):.4f} "
            f"(M = diag{tuple(mass.tolist())}), "
            f"‖Λ‖_F² = {lam_f2:.4g}",
        )
    )
    kchi = ctrl.aux_gain
    rows.append(
        _row(
            "k_chi",
            "K_χ > 5/2 I",
            "Theorem 2",
            kchi,
            ">",
            np.full(3, 2.5),
            bool(np.all(kchi > 2.5)),
        )
    )
    la, lc = ctrl.actor_rate, ctrl.critic_rate
    rows.append(_row("l_a", "l_a ≥ l_c²", "eq. (B.7)", la, "≥", lc**2, la >= lc**2))
    return rows


def all_pass(rows: list[dict]) -> bool:
    """True when every condition of :func:`gain_conditions` holds."""
    return all(r["passed"] for r in rows)
