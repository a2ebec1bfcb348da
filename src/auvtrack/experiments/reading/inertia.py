"""psi in Table 1 and the initial inertia estimate M_hat(0).

The paper does not give M_hat(0). The runs ``INERTIA_SCALES`` scale it: each channel's IAE
falls as its own m_hat_ii(0) grows while IAE x mean m_hat_ii stays nearly constant (the
loop gain is K_s m_hat_ii). :func:`inertia_fit` interpolates the scale at which each
channel meets the paper's Table 1, and :func:`fit_spec` is the run that checks the fit
of psi alone.
"""

from __future__ import annotations

import math

from ..runs import (
    CHANNELS,
    INERTIA_SCALES,
    PAPER_TABLE1,
    RUNS,
    RunSpec,
    _num,
    default_initial_inertia,
    find_run,
)
from ..tables import fmt
from .common import SYM, ok_record, pct, triple

__all__ = [
    "FIT_RUN",
    "inertia_sweep",
    "INERTIA_COLUMNS",
    "inertia_fit",
    "fit_spec",
    "inertia_texts",
]

FIT_RUN = "inertia-fit-psi"


def inertia_sweep(records: dict, runs=RUNS) -> list[dict]:
    """Each channel's IAE, mean m_hat_ii over [t0, end] and their product, per M_hat(0) scale."""
    m0 = default_initial_inertia()
    rows = []
    for k in INERTIA_SCALES:
        opts = {} if k == 1.0 else {"initial_inertia": tuple(float(v) for v in k * m0)}
        spec = find_run(runs, "proposed", opts)
        rec = ok_record(records, spec)
        if rec is None or rec.get("mean_m_hat") is None:
            continue
        row = {"scale": k, "run": spec.name}
        for i, c in enumerate(CHANNELS):
            row[f"m0_{c}"] = k * m0[i]
            row[f"iae_{c}"] = _num(rec["iae"][i])
            row[f"mean_m_{c}"] = rec["mean_m_hat"][i]
            row[f"invariant_{c}"] = row[f"iae_{c}"] * row[f"mean_m_{c}"]
        rows.append(row)
    return rows


INERTIA_COLUMNS = [("scale", "M̂(0) / default")] + [
    (f"{k}_{c}", f"{h}{SYM[c]}")
    for c in CHANNELS
    for k, h in (
        ("m0", "m̂(0) "),
        ("iae", "IAE "),
        ("mean_m", "mean m̂ "),
        ("invariant", "IAE × mean m̂ "),
    )
]


def inertia_fit(rows: list[dict]) -> dict:
    """Per channel, the M_hat(0) scale whose IAE equals the paper's Table 1 (log-log
    interpolation between the sweep points that bracket it); None outside the sweep."""
    out = {}
    rows = sorted(rows, key=lambda r: r["scale"])
    for i, c in enumerate(CHANNELS):
        target = PAPER_TABLE1["proposed"][i]
        k = [r["scale"] for r in rows]
        v = [r[f"iae_{c}"] for r in rows]
        found = None
        for j in range(len(rows) - 1):
            lo, hi = sorted((v[j], v[j + 1]))
            if lo <= target <= hi and v[j] != v[j + 1]:
                w = (math.log(target) - math.log(v[j])) / (math.log(v[j + 1]) - math.log(v[j]))
                found = math.exp(math.log(k[j]) + w * (math.log(k[j + 1]) - math.log(k[j])))
                break
        out[c] = found
    return out


def fit_spec(fit: dict) -> RunSpec | None:
    """The check of the fit: only m_hat_33(0) set to the value that fits the paper's ψ."""
    if fit.get("psi") is None:
        return None
    m0 = default_initial_inertia()
    return RunSpec(
        FIT_RUN,
        "proposed",
        False,
        {"initial_inertia": (float(m0[0]), float(m0[1]), float(fit["psi"] * m0[2]))},
        label="Proposed, m̂₃₃(0) fitted to Table 1's ψ",
        group="inertia",
        note="only m̂₃₃(0) changed, to the value the sweep interpolates for the "
        "paper's ψ IAE (a fit, not a reading of the paper)",
    )


def inertia_texts(rows, fit, fit_rec, base_rec) -> list[str]:
    if not rows:
        return []
    m0 = default_initial_inertia()
    inv = {c: [r[f"invariant_{c}"] for r in rows] for c in CHANNELS}
    s = (
        f"ψ in Table 1 and M̂(0): over M̂(0) = {fmt(rows[0]['scale'])} … "
        f"{fmt(rows[-1]['scale'])} × diag({triple(m0)}) (all entries scaled together, "
        f"{len(rows)} runs) each channel's IAE falls as its own m̂ᵢᵢ(0) grows, while "
        f"IAE × mean m̂ᵢᵢ over [t0, end] stays within "
        + ", ".join(f"{100 * (max(inv[c]) / min(inv[c]) - 1):.1f} %" for c in CHANNELS)
        + " (x, y, ψ; ψ: "
        + f"{fmt(min(inv['psi']))}–{fmt(max(inv['psi']))}): the loop gain "
        "is K_s m̂ᵢᵢ and the network term is small beside it."
    )
    parts = []
    for i, c in enumerate(CHANNELS):
        if fit.get(c) is not None:
            parts.append(
                f"{SYM[c]} by m̂{'₁₂₃'[i] * 2}(0) = {fmt(fit[c] * m0[i], 3)} "
                f"({fmt(fit[c], 3)}× default)"
            )
    if parts:
        s += (
            " The paper's Table 1 values are met on "
            + "; ".join(parts)
            + ". This match is a fit to Table 1, not a reading: the paper does not give M̂(0)."
        )
    if fit_rec is not None and base_rec is not None and fit_rec["status"] == "ok":
        ours = [_num(v) for v in fit_rec["iae"]]
        base = [_num(v) for v in base_rec["iae"]]
        s += (
            f" Check: only m̂₃₃(0) = {fmt(fit_rec['options']['initial_inertia'][2], 3)} gives "
            f"IAE {triple(ours, lambda v: fmt(v, 4))} (x, y, ψ; paper "
            f"{triple(PAPER_TABLE1['proposed'], lambda v: fmt(v, 4))}); x and y move by "
            f"{pct(100 * (ours[0] / base[0] - 1), 2)}, {pct(100 * (ours[1] / base[1] - 1), 2)}."
        )
    return [s]
