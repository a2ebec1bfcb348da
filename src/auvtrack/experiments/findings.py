"""Plain statements of where our numbers agree with the paper, computed from the tables."""

from __future__ import annotations

import math

import numpy as np

from ..plots import LABELS
from .runs import CHANNELS, PAPER_CONTROLLERS, PAPER_TABLE1, PAPER_TABLE2, RUNS
from .tables import fmt


# --------------------------------------------------------------------------- findings
def _iae(row: dict, key: str = "iae") -> list[float]:
    """``row[f"{key}_{c}"]`` per channel (x, y, psi)."""
    return [row[f"{key}_{c}"] for c in CHANNELS]


def _ratio(row: dict, base: dict) -> list[float]:
    """IAE / IAE of ``base`` per channel."""
    return [v / b for v, b in zip(_iae(row), _iae(base), strict=True)]


def _change(row: dict, base: dict) -> list[float]:
    """100 (IAE / IAE of ``base`` - 1) [%] per channel."""
    return [100 * (r - 1) for r in _ratio(row, base)]


def _listed(values, spec: str) -> str:
    """``values`` formatted by ``spec`` (a str.format field such as "{:+.1f} %"), joined by ", "."""
    return ", ".join(spec.format(v) for v in values)


def _order(values: dict) -> list[str]:
    return [k for k, v in sorted(values.items(), key=lambda kv: kv[1])]


def findings(tables: dict, records: dict) -> list[str]:
    """Plain-language statements of agreement and disagreement, computed from the tables."""
    out = []
    t1 = {r["run"]: r for r in tables["table1"]}
    t2 = {r["run"].replace("+noise", ""): r for r in tables["table2"]}
    durations = {r["duration"] for r in records.values()}
    if any(abs(d - 90.0) > 1e-9 for d in durations):
        out.append(
            f"The runs last {', '.join(fmt(d) for d in sorted(durations))} s, not the "
            f"paper's 90 s, so the IAE values below cover a different window and their "
            f"ratios to the paper's are not a test of agreement."
        )
    bad = [r for r in records.values() if r["status"] != "ok"]
    if not bad:
        out.append(f"All {len(records)} runs finished without diverging.")
    for r in bad:
        if r["status"] == "diverged":
            out.append(
                f"Run {r['name']} diverged at t = {r['t_stop']:.2f} s "
                f"({r['message']}); its IAE is left blank."
            )
        else:
            out.append(f"Run {r['name']} did not run ({r['status']}: {r['message']}).")
    for c_i, c in enumerate(CHANNELS):
        ours = {
            LABELS[k]: t1[k][f"iae_{c}"]
            for k in PAPER_CONTROLLERS
            if k in t1 and math.isfinite(t1[k][f"iae_{c}"])
        }
        if len(ours) < 2:
            continue
        theirs = {LABELS[k]: PAPER_TABLE1[k][c_i] for k in PAPER_CONTROLLERS if LABELS[k] in ours}
        o, p = _order(ours), _order(theirs)
        verdict = "matches" if o == p else "does not match"
        out.append(
            f"Channel {c}: our ordering {' < '.join(o)} {verdict} the paper's "
            f"{' < '.join(p)} (Table 1, smaller IAE is better)."
        )
    for name, tab in (("Table 1", tables["table1"]), ("Table 2", tables["table2"])):
        cells = [
            (r["method"], c, r[f"ratio_{c}"])
            for r in tab
            for c in CHANNELS
            if math.isfinite(r[f"ratio_{c}"])
        ]
        if not cells:
            continue
        inside = [x for x in cells if 0.75 <= x[2] <= 1.25]
        outside = [x for x in cells if not 0.75 <= x[2] <= 1.25]
        s = f"{name}: {len(inside)} of {len(cells)} IAE values are within ±25 % of the paper's"
        if inside:
            s += " (" + ", ".join(f"{m} {c} {v:.2f}" for m, c, v in inside) + ")"
        if outside:
            s += "; outside: " + ", ".join(f"{m} {c} ratio {v:.2f}" for m, c, v in outside)
        out.append(s + ".")
    red = [r for r in tables["reductions"] if math.isfinite(r["ours_pct"])]
    if red:
        same = [r for r in red if np.sign(r["ours_pct"]) == np.sign(r["paper_text_pct"])]
        largest = max(abs(r["paper_text_pct"] - r["paper_table_pct"]) for r in tables["reductions"])
        s = (
            f"Reductions: the paper's six percentages all equal (IAE_other − IAE_proposed) / "
            f"IAE_proposed of its Table 1 (largest difference "
            f"{largest:.2f} "
            f"points). With our numbers {len(same)} of {len(red)} have the paper's sign "
            f"(the proposed controller better)"
        )
        diff = [r for r in red if r not in same]
        if diff:
            s += "; opposite sign: " + ", ".join(
                f"{r['channel']} vs {r['versus']} ({r['ours_pct']:.1f} %)" for r in diff
            )
        out.append(s + ".")
    for k in PAPER_CONTROLLERS:
        if k in t1 and k in t2:
            a = [t2[k][f"iae_{c}"] / t1[k][f"iae_{c}"] - 1 for c in CHANNELS]
            b = [PAPER_TABLE2[k][i] / PAPER_TABLE1[k][i] - 1 for i in range(3)]
            if all(math.isfinite(v) for v in a):
                out.append(
                    f"Sensor noise changed the {LABELS[k]} IAE by "
                    + _listed((100 * v for v in a), "{:+.1f} %")
                    + " (x, y, ψ); the paper's Table 2 vs Table 1: "
                    + _listed((100 * v for v in b), "{:+.1f} %")
                    + "."
                )
    ns = [
        r
        for r in tables.get("noise_scale", [])
        if r["method"] == LABELS["proposed"] and r["scale"] > 1 and r["status"] == "ok"
    ]
    if ns:
        out.append(
            "Noise magnitude (not given in the paper): the proposed IAE changes by "
            + "; ".join(f"×{r['scale']:g}: " + _listed(_iae(r, "change"), "{:+.1f} %") for r in ns)
            + " (x, y, ψ) against no noise; the paper's Table 2 against Table 1: "
            + ", ".join(
                f"{100 * (PAPER_TABLE2['proposed'][i] / PAPER_TABLE1['proposed'][i] - 1):+.1f} %"
                for i in range(3)
            )
            + "."
        )
    best2 = []
    for c in CHANNELS:
        vals = {
            r["method"]: r[f"iae_{c}"] for r in tables["table2"] if math.isfinite(r[f"iae_{c}"])
        }
        if len(vals) >= 2:
            best2.append(f"{c}: {_order(vals)[0]}")
    if best2:
        out.append(
            "With sensor noise the best controller per channel is "
            + "; ".join(best2)
            + " (the paper: Proposed on every channel)."
        )
    if "proposed-matched" in t1 and "proposed" in t1:
        m, p = t1["proposed-matched"], t1["proposed"]
        if all(math.isfinite(m[f"iae_{c}"]) and math.isfinite(p[f"iae_{c}"]) for c in CHANNELS):
            s = (
                "Information-matched row: starting the proposed controller from M̂(0) = M "
                "changes its IAE by "
                + _listed(_change(m, p), "{:+.1f} %")
                + " (x, y, ψ) relative to the default M̂(0)"
            )
            for k in ("l-orl", "b-orl"):
                if k in t1 and all(math.isfinite(t1[k][f"iae_{c}"]) for c in CHANNELS):
                    better = [c for c in CHANNELS if m[f"iae_{c}"] < t1[k][f"iae_{c}"]]
                    s += (
                        f"; with the same model information as {LABELS[k]} it is better on "
                        f"{len(better)} of 3 channels"
                        + (f" ({', '.join(better)})" if better else "")
                    )
            out.append(s + ".")
    ex = {r["run"]: r for r in tables["table_extra"]}
    for c in CHANNELS:
        vals = {
            LABELS[k]: ex[k][f"iae0_{c}"]
            for k in PAPER_CONTROLLERS
            if k in ex and math.isfinite(ex[k][f"iae0_{c}"])
        }
        if len(vals) >= 2:
            paper_order = _order(
                {
                    LABELS[k]: PAPER_TABLE1[k][CHANNELS.index(c)]
                    for k in PAPER_CONTROLLERS
                    if LABELS[k] in vals
                }
            )
            o = _order(vals)
            out.append(
                f"From t0 = 0 (transient included), channel {c}: "
                + " < ".join(f"{k} {vals[k]:.3g}" for k in o)
                + (
                    " — the same ordering as the paper's Table 1."
                    if o == paper_order
                    else f" — the paper's Table 1 ordering is {' < '.join(paper_order)}."
                )
            )
    ab = {r["run"]: r for r in tables.get("ablation", [])}
    if "proposed-compensated" in ab and "proposed" in ab:
        c_, p_ = ab["proposed-compensated"], ab["proposed"]
        if all(math.isfinite(c_[f"iae_{c}"]) for c in CHANNELS):
            s = (
                "Ablation: adding the compensation −Λη̇_e − f̂ + η̈_d to the proposed law "
                "(no model information) gives IAE "
                + _listed(_iae(c_), "{:.3g}")
                + " (x, y, ψ), "
                + _listed(_change(c_, p_), "{:+.0f} %")
                + " against the printed law"
            )
            for k in ("l-orl", "b-orl"):
                if k in ab and all(math.isfinite(ab[k][f"iae_{c}"]) for c in CHANNELS):
                    better = [c for c in CHANNELS if c_[f"iae_{c}"] < ab[k][f"iae_{c}"]]
                    s += f"; better than {LABELS[k]} on {len(better)} of 3 channels"
            if all(c_[f"iae_{c}"] < 0.5 * p_[f"iae_{c}"] for c in CHANNELS):
                s += (
                    ". The compensation alone removes more than half of the proposed "
                    "controller's IAE on every channel, so most of its gap to the baselines "
                    "comes from this term missing in eq. (42), not from model knowledge"
                )
            out.append(s + ".")
    for k in ("l-orl", "b-orl"):
        nk = f"{k}-no-identifier"
        if nk in ab and k in ab and all(math.isfinite(ab[nk][f"iae_{c}"]) for c in CHANNELS):
            out.append(
                f"Ablation: {LABELS[k]} without its identifier gives IAE "
                + _listed(_iae(ab[nk]), "{:.3g}")
                + " (x, y, ψ), "
                + _listed(_ratio(ab[nk], ab[k]), "{:.1f}×")
                + " its default; the proposed controller's is "
                + _listed(_iae(ab["proposed"]), "{:.3g}")
                + "."
            )
    sens = [r for r in tables.get("sensitivity", []) if r["status"] == "ok"]
    if sens:
        big = [r for r in sens if any(abs(r[f"change_{c}"]) > 10 for c in CHANNELS)]
        s = (
            f"Sensitivity: of {len(sens)} single changes to choices the paper leaves open, "
            f"{len(big)} move an IAE by more than 10 %"
        )
        if big:
            s += ": " + "; ".join(
                f"{r['option']} = {r['value']} ("
                + ", ".join(f"{c} {r[f'change_{c}']:+.0f} %" for c in CHANNELS)
                + ")"
                for r in big
            )
        out.append(s + ".")
    failed = [r for r in tables.get("sensitivity", []) if r["status"] != "ok"]
    for r in failed:
        out.append(f"Sensitivity run {r['option']} = {r['value']} ended {r['status']}.")
    for k in (spec.name for spec in RUNS if spec.group == "classical"):
        if k in ex and ex[k]["status"] == "ok" and "proposed" in ex:
            ratios = _ratio(ex[k], ex["proposed"])
            out.append(
                f"{ex[k]['method']} (classical, no paper value): IAE "
                + _listed(_iae(ex[k]), "{:.4g}")
                + " (x, y, ψ), i.e. "
                + ", ".join(f"{fmt(v, 3)}×" for v in ratios)
                + " the proposed controller's."
            )
    if "backstepping" in ex and "smc" in ex and same_law(records):
        out.append(SAME_LAW_NOTE)
    return out


SAME_LAW_NOTE = (
    "Backstepping and SMC print the same IAE by construction, not by chance: their gains "
    "follow the equal-bandwidth rule (γ1 + γ2 = Λ + K + η/φ and 1 + γ1 γ2 = Λ (K + η/φ) on "
    "every channel), so the SMC law inside its boundary layer, |s| ≤ φ, is term for term "
    "the nominal backstepping law (e'' = −(1 + γ1 γ2) e − (γ1 + γ2) e' + Δf for both). "
    "They differ only while |s| > φ, where the switching term is capped at η: on this run "
    "in the first seconds, before t0, so their metrics from t0 agree to about four digits "
    "and those from 0 s (iae0_*) show the difference. A thinner layer (smc "
    "boundary_layer) or other gains make SMC a different controller."
)
"""What the report says where the backstepping and SMC rows are, when :func:`same_law`."""


def same_law(records: dict, *, rtol: float = 1e-9) -> bool:
    """Whether the backstepping and SMC runs of ``records`` have equal-bandwidth gains, so
    that SMC inside its boundary layer is the backstepping law (see :data:`SAME_LAW_NOTE`).

    Backstepping's delta_m = eta_d'' - gamma1 e' - f_nom - e - gamma2 (e' + gamma1 e) and
    SMC's delta_m = eta_d'' - Lambda e' - f_nom - K_eff (Lambda e + e') with K_eff =
    K + eta / phi while |s| <= phi: the same law when their coefficients of e and e' agree,
    1 + gamma1 gamma2 = Lambda K_eff and gamma1 + gamma2 = Lambda + K_eff.
    """

    def gains(name: str) -> dict:
        rec = records.get(name) or {}
        return (rec.get("settings") or {}).get("controller") or {}

    bs, smc = gains("backstepping"), gains("smc")
    try:
        g1, g2 = float(bs["virtual_gain"]), float(bs["feedback_gain"])
        chans = zip(
            smc["surface_gain"],
            smc["feedback_gain"],
            smc["switching_gain"],
            smc["boundary_layer"],
            strict=True,
        )
        for lam, k, eta, phi in chans:
            k_eff = k + eta / phi
            if not (
                math.isclose(1 + g1 * g2, lam * k_eff, rel_tol=rtol)
                and math.isclose(g1 + g2, lam + k_eff, rel_tol=rtol)
            ):
                return False
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        return False  # a run without these settings (not run, or other controllers)
    return True


def in_short(tables: dict) -> str:
    """Three sentences for the top of the report: the proposed row, the ordering, the cause."""
    t1 = {r["run"]: r for r in tables["table1"]}
    parts = []
    prop = t1.get("proposed")
    if prop and all(math.isfinite(prop[f"ratio_{c}"]) for c in CHANNELS):
        parts.append(
            "Our proposed controller gives "
            + _listed(_iae(prop, "ratio"), "{:.2f}×")
            + " the paper's Table 1 IAE (x, y, ψ)."
        )
    matches = 0
    counted = 0
    for i, c in enumerate(CHANNELS):
        ours = {
            k: t1[k][f"iae_{c}"]
            for k in PAPER_CONTROLLERS
            if k in t1 and math.isfinite(t1[k][f"iae_{c}"])
        }
        if len(ours) == len(PAPER_CONTROLLERS):
            counted += 1
            theirs = {k: PAPER_TABLE1[k][i] for k in PAPER_CONTROLLERS}
            matches += _order(ours) == _order(theirs)
    if counted:
        parts.append(
            f"The ordering of the three controllers matches the paper's on {matches} "
            f"of {counted} channels."
        )
    ab = {r["run"]: r for r in tables.get("ablation", [])}
    comp = ab.get("proposed-compensated")
    if prop and comp and all(math.isfinite(comp[f"iae_{c}"]) for c in CHANNELS):
        parts.append(
            "Adding the compensation that law (42) lacks changes the proposed "
            "controller's IAE by "
            + _listed(_change(comp, prop), "{:+.0f} %")
            + " (see the ablations)."
        )
    return " ".join(parts)
