"""The auxiliary system (41) as printed cannot grow.

For ||chi|| >= kappa, eq. (41) gives d||chi||^2/dt <= -(lambda_min(K_chi) - 1)||chi||^2 - ...,
negative for the paper's K_chi = 30 I, and below kappa chi' = 0: from chi(0) = 0 chi stays 0.
:func:`aux_rate` evaluates the rate along a recorded run, :func:`aux_bound` the bound, and
:func:`aux_analysis` sets the paper run beside the same run with chi held at 0 (Fig. 7b).
"""

from __future__ import annotations

import numpy as np

from ...metrics import iae
from ..tables import fmt
from .common import triple

__all__ = ["AUX_OFF_OPTIONS", "aux_rate", "aux_bound", "aux_analysis", "aux_texts"]

AUX_OFF_OPTIONS = {"aux_below_threshold": "hold"}
"""Eq. (41) as printed below kappa: chi' = 0, so from chi(0) = 0 chi stays 0 (the auxiliary
system off); the proposed controller has no other switch and needs none."""


def aux_rate(s, delta_delta, chi, aux_gain, aux_threshold) -> np.ndarray:
    """½ d‖χ‖²/dt = χᵀχ̇ of eq. (41) as printed, at every sample; (n,).

    Parameters
    ----------
    s, delta_delta, chi : (n, 3)
        Filter error (eq. 4), saturation excess Δδ = δ − δ_c (eq. 40) [N, N, N m] and χ.
    aux_gain : (3,)
        Diagonal of K_χ.
    aux_threshold : float
        κ; below it eq. (41) gives χ̇ = 0, so the rate is 0.
    """
    s, dd, chi = (np.asarray(a, dtype=float) for a in (s, delta_delta, chi))
    n2 = np.sum(chi * chi, axis=1)
    above = n2 >= aux_threshold**2
    a = np.where(
        above,
        (2.0 * np.abs(np.sum(s * dd, axis=1)) + 3.0 * np.sum(dd * dd, axis=1))
        / np.where(above, n2, 1.0),
        0.0,
    )
    chi_dot = -np.asarray(aux_gain, dtype=float) * chi - a[:, None] * chi + 2.0 * dd  # eq. (41)
    return np.where(above, np.sum(chi * chi_dot, axis=1), 0.0)


def aux_bound(s, delta_delta, chi, aux_gain) -> np.ndarray:
    """−(λ_min(K_χ) − 1)‖χ‖² − 2|sᵀΔδ| − 2‖Δδ‖², the bound on :func:`aux_rate` above κ."""
    s, dd, chi = (np.asarray(a, dtype=float) for a in (s, delta_delta, chi))
    return (
        -(float(np.min(aux_gain)) - 1.0) * np.sum(chi * chi, axis=1)
        - 2.0 * np.abs(np.sum(s * dd, axis=1))
        - 2.0 * np.sum(dd * dd, axis=1)
    )


def aux_analysis(res, res_off=None, *, t0: float = 10.0) -> dict:
    """χ along a run of the proposed controller, and the same run with χ held at 0 (IAE
    from ``t0``)."""
    ctrl = res.settings["controller"]
    k_chi = np.asarray(ctrl["aux_gain"], dtype=float)
    kappa = float(ctrl["aux_threshold"])
    dt = float(ctrl["sample_time"])
    dd = res.tau - res.tau_cmd  # eq. (40), recorded at each sample
    norm = np.linalg.norm(res.chi, axis=1)
    rate = aux_rate(res.s, dd, res.chi, k_chi, kappa)
    bound = aux_bound(res.s, dd, res.chi, k_chi)
    above = norm >= kappa
    sat = np.any(dd != 0.0, axis=1)
    k = int(np.argmax(norm))
    nxt = np.flatnonzero(above[:-1])
    out = {
        "aux_gain": k_chi.tolist(),
        "aux_threshold": kappa,
        "dt": dt,
        "mode": ctrl.get("aux_below_threshold"),
        "saturated_samples": int(sat.sum()),
        "last_saturated_t": float(res.t[sat][-1]) if sat.any() else float("nan"),
        "max_excess": np.abs(dd).max(axis=0).tolist(),
        "peak": float(norm[k]),
        "t_peak": float(res.t[k]),
        "above_samples": int(above.sum()),
        "last_above_t": float(res.t[above][-1]) if above.any() else float("nan"),
        "max_rate_above": float(rate[above].max()) if above.any() else float("nan"),
        "bound_holds": bool(
            np.all(rate[above] <= bound[above] + 1e-9 * (1 + np.abs(bound[above])))
        ),
        "decreases_next": int(np.sum(norm[nxt + 1] < norm[nxt])),
        "above_with_next": int(nxt.size),
        "step_before_peak": (
            float(2.0 * dt * np.linalg.norm(dd[k - 1])) if k > 0 else float("nan")
        ),
        "norm_before_peak": float(norm[k - 1]) if k > 0 else float("nan"),
    }
    if res_off is not None and res_off.ok and res.ok:
        a, b = iae(res, t0), iae(res_off, t0)
        out["off_chi_max"] = float(np.nanmax(np.abs(res_off.chi)))
        out["off_iae_change"] = (100.0 * (b / a - 1.0)).tolist()
        out["off_cmd_diff"] = float(np.max(np.abs(res.tau_cmd - res_off.tau_cmd)))
        out["off_tau_diff"] = float(np.max(np.abs(res.tau - res_off.tau)))
    return out


def aux_texts(a: dict) -> list[str]:
    """The derivation and the measured numbers of :func:`aux_analysis`."""
    if not a:
        return []
    km = min(a["aux_gain"])
    s = (
        "The auxiliary system (41) as printed cannot grow. For ‖χ‖ ≥ κ, ½ d‖χ‖²/dt = χᵀχ̇ = "
        "−χᵀK_χχ − 2|sᵀΔδ| − 3ΔδᵀΔδ + 2χᵀΔδ ≤ −(λ_min(K_χ) − 1)‖χ‖² − 2|sᵀΔδ| − 2‖Δδ‖², "
        f"using 2χᵀΔδ ≤ ‖χ‖² + ‖Δδ‖²; with K_χ = {fmt(km)} I this is negative, and below κ "
        "eq. (41) gives χ̇ = 0, so from χ(0) = 0 χ stays 0 and the term χ in law (42) does "
        f"nothing. In the paper run the command saturates in {a['saturated_samples']} samples "
        f"(the last at t = {fmt(a['last_saturated_t'])} s, largest excess |Δδ| = "
        f"{triple(a['max_excess'])} N, N, N m); our default below κ "
        f"('{a['mode']}', χ̇ = −K_χχ + 2Δδ) lets it start χ, which is at or above κ = "
        f"{fmt(a['aux_threshold'])} in {a['above_samples']} samples (the last at t = "
        f"{fmt(a['last_above_t'])} s). ‖χ‖ peaks at {fmt(a['peak'])} at t = {fmt(a['t_peak'])} s, "
        f"one step 2·dt·‖Δδ‖ = {fmt(a['step_before_peak'])} from {fmt(a['norm_before_peak'])} "
        f"the sample before. Eq. (41) evaluated on the recorded s, Δδ and χ gives "
        f"½ d‖χ‖²/dt < 0 at every one of the {a['above_samples']} samples above κ "
        f"(largest {fmt(a['max_rate_above'])})"
        + (", never above the bound" if a["bound_holds"] else ", but above the bound somewhere")
        + f", and ‖χ‖ falls at the next sample {a['decreases_next']} of "
        f"{a['above_with_next']} times."
    )
    if "off_iae_change" in a:
        s += (
            f" With χ held at 0 (eq. 41 as printed, max |χ| = {fmt(a['off_chi_max'])}) the "
            f"IAE changes by {triple(a['off_iae_change'], lambda v: f'{v:+.1e} %')} (x, y, ψ) "
            f"and the command by at most {fmt(a['off_cmd_diff'])} N (Fig. 7b)."
        )
    return [s]
