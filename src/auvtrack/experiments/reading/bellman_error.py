"""Fig. 10: the Bellman error beside -gamma J_hat, and the critic weights' time constant.

Past the transient the terms in s are small and the Bellman error e_c of eq. (32) is the
critic's -gamma W_c^T phi: it follows -gamma J_hat and decays as slowly as the critic's
weights, not with the fast convergence to zero the paper describes.
"""

from __future__ import annotations

import math

import numpy as np

from ..tables import fmt

__all__ = ["exp_fit", "bellman", "bellman_text"]


def exp_fit(t, y):
    """a + b exp(−(t − t[0]) / tau) by least squares: (a, b, tau) or NaNs."""
    # deferred: scipy.optimize takes most of a second to import and only this fit needs it
    from scipy.optimize import curve_fit

    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size < 4 or not np.all(np.isfinite(y)):
        return (float("nan"),) * 3
    span = float(t[-1] - t[0])

    def model(tt, a, b, tau):
        return a + b * np.exp(-(tt - t[0]) / tau)

    try:
        with np.errstate(over="ignore", invalid="ignore"):  # trial steps may overflow
            (a, b, tau), _ = curve_fit(
                model, t, y, p0=(y[-1], y[0] - y[-1], span / 3.0), maxfev=4000
            )
    except (RuntimeError, ValueError):
        return (float("nan"),) * 3
    if not (0.0 < tau < 100.0 * span):
        return (float("nan"),) * 3
    return float(a), float(b), float(tau)


def bellman(res, *, t0: float = 10.0, times=(10.0, 60.0, 90.0)) -> dict:
    """e_c at ``times``, beside −γĴ; fitted time constants of ‖Ŵ_c‖ and e_c over [t0, end]."""
    gamma = float(res.settings["controller"]["discount"])
    t_end = float(res.t[-1])
    times = [t for t in times if t <= t_end + 1e-9] or [t_end]
    at = []
    for tt in times:
        k = int(np.argmin(np.abs(res.t - tt)))
        at.append(
            {
                "t": float(res.t[k]),
                "e_c": float(res.e_c[k]),
                "minus_gamma_J": float(-gamma * res.J_hat[k]),
            }
        )
    m = res.t >= min(t0, t_end)
    step = max(int(np.sum(m) // 2000), 1)
    tt = res.t[m][::step]
    x = -gamma * res.J_hat[m]
    e = res.e_c[m]
    c = float(np.dot(x, e) / np.dot(x, x)) if np.dot(x, x) > 0 else float("nan")
    _, _, tau_w = exp_fit(tt, res.wc_norm[m][::step])
    _, _, tau_e = exp_fit(tt, e[::step])
    return {
        "discount": gamma,
        "at": at,
        "slope": c,
        "t0": float(min(t0, t_end)),
        "corr": float(np.corrcoef(x, e)[0, 1]) if np.std(x) > 0 and np.std(e) > 0 else float("nan"),
        "tau_wc": tau_w,
        "tau_ec": tau_e,
    }


def bellman_text(b: dict) -> str:
    if not b:
        return ""
    pts = "; ".join(
        f"{fmt(p['e_c'], 3)} at {fmt(p['t'])} s (−γĴ = {fmt(p['minus_gamma_J'], 3)})"
        for p in b["at"]
    )
    s = (
        f"Fig. 10: the Bellman error e_c is {pts}, γ = {fmt(b['discount'])}. Over "
        f"[{fmt(b['t0'])} s, end] e_c ≈ {fmt(b['slope'], 3)} × (−γĴ) (correlation "
        f"{fmt(b['corr'], 4)}): the terms in s are small there and e_c is the critic's "
        f"−γŴ_cᵀφ, so it decays with the critic's weights"
    )
    if math.isfinite(b["tau_wc"]):
        s += f" (‖Ŵ_c‖ − its limit decays with a fitted time constant of {fmt(b['tau_wc'], 3)} s"
        s += f", e_c with {fmt(b['tau_ec'], 3)} s)" if math.isfinite(b["tau_ec"]) else ")"
    return s + ", not the fast convergence to zero the paper describes."
