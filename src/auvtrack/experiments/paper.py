"""The experiment of Section 4 of Li, Wang and Ma (2023): runs, tables, figures, report.

:func:`reproduce` runs

- the three controllers of the paper (proposed, L-ORL, B-ORL) without noise (Table 1)
  and with the sensor noise of Remark 6 (Table 2);
- the classical baselines (PID, backstepping) without noise;
- an information-matched row: the proposed controller started from
  M̂(0) = the nominal inertia M, the model information L-ORL and B-ORL receive;

and writes the tables (CSV and Markdown), Figs. 2-11 and a report (Markdown and
one self-contained HTML page) into the output folder. Every run's metrics are
written to ``runs/<name>.json`` as soon as it finishes.

The paper's "IAE reduction" percentages are ``(IAE_other - IAE_proposed) /
IAE_proposed``: with Table 1, ``(2.237 - 1.547) / 1.547 = 44.6 %`` and
``(5.498 - 1.547) / 1.547 = 255.4 %``; all six claimed values follow from this
formula (checked in the reductions table). The usual reduction relative to the
other controller, ``(IAE_other - IAE_proposed) / IAE_other``, is given beside it.
"""

from __future__ import annotations

import csv
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import metrics
from ..controllers import CONTROLLERS
from ..plots import LABELS, paper_figures, save, comprehensive_error_figure
from ..scenarios import paper
from ..sim import simulate
from ..vehicles import paper_auv

CHANNELS = ("x", "y", "psi")
IAE_T0 = 10.0
PAPER_CONTROLLERS = ("proposed", "l-orl", "b-orl")

# Table 1 and Table 2 of the paper: IAE from t0 over x [m s], y [m s], psi [rad s].
PAPER_TABLE1 = {"proposed": (1.547, 1.169, 0.2477), "l-orl": (2.237, 1.795, 0.8466),
                "b-orl": (5.498, 2.098, 0.2907)}
PAPER_TABLE2 = {"proposed": (1.724, 1.382, 0.3429), "l-orl": (2.389, 1.991, 0.8964),
                "b-orl": (5.908, 2.411, 0.3757)}
# The "IAE reductions" claimed in the text of Section 4 [%], by (channel, other controller).
PAPER_REDUCTIONS = {("x", "l-orl"): 44.6, ("x", "b-orl"): 255.4, ("y", "l-orl"): 53.6,
                    ("y", "b-orl"): 79.5, ("psi", "l-orl"): 241.8, ("psi", "b-orl"): 17.4}


@dataclass(frozen=True)
class RunSpec:
    """One run of the experiment.

    name : file stem and key ("proposed+noise"); controller : registered name;
    noise : Remark 6 noise on; options : controller keyword options;
    label : display name; group : "paper", "noise", "classical", "matched" or
    "ablation"; note : what a variant changes and why (matched and ablation rows).
    """

    name: str
    controller: str
    noise: bool = False
    options: dict = field(default_factory=dict)
    label: str = ""
    group: str = "paper"
    note: str = ""


def _matched_inertia() -> tuple:
    return tuple(float(m) for m in paper_auv().mass)


RUNS = (
    RunSpec("proposed", "proposed", label="Proposed"),
    RunSpec("l-orl", "l-orl", label="L-ORL"),
    RunSpec("b-orl", "b-orl", label="B-ORL"),
    RunSpec("proposed+noise", "proposed", True, label="Proposed", group="noise"),
    RunSpec("l-orl+noise", "l-orl", True, label="L-ORL", group="noise"),
    RunSpec("b-orl+noise", "b-orl", True, label="B-ORL", group="noise"),
    RunSpec("pid", "pid", label="PID", group="classical"),
    RunSpec("backstepping", "backstepping", label="Backstepping", group="classical"),
    RunSpec("proposed-matched", "proposed", False, {"initial_inertia": _matched_inertia()},
            label="Proposed, M̂(0) = M (information-matched)", group="matched",
            note="The proposed controller with its inertia estimate started from the "
                 "vehicle's nominal inertia, i.e. the model information L-ORL and B-ORL "
                 "receive."),
    RunSpec("proposed-compensated", "proposed", False,
            {"feedforward": True, "eso_input": "applied"},
            label="Proposed + compensation (ablation, not in the paper)", group="ablation",
            note="Law (42) applies −K_s s − ½∇φᵀŴ_a only: the ESO estimate f̂ and the "
                 "reference acceleration enter the critic's Bellman error but never the force. "
                 "This variant adds the certainty-equivalent term −Λη̇_e − f̂ + η̈_d to δ_m and "
                 "feeds the ESO the input the vehicle actually received, R M̂⁻¹ sat(δ_c) "
                 "(with the printed ESO input, compensation winds up under saturation). Same "
                 "M̂(0), no model information."),
    RunSpec("l-orl-no-identifier", "l-orl", False, {"identifier": False},
            label="L-ORL without identifier (ablation)", group="ablation",
            note="L-ORL with its RBF identifier switched off: nominal inertia and "
                 "feedback-linearisation only."),
    RunSpec("b-orl-no-identifier", "b-orl", False, {"identifier": False},
            label="B-ORL without identifier (ablation)", group="ablation",
            note="B-ORL with its RBF identifier switched off."),
)
# One change at a time to a choice the paper leaves open (DESIGN.md section 3), for the
# proposed controller: (option, value, why this alternative)
SENSITIVITY = (
    ("exploration", False, "no exploration signal n(t)"),
    ("aux_below_threshold", "hold", "eq. (41) as printed below kappa: chi stays 0"),
    ("aux_update", "euler", "explicit Euler for eq. (41)"),
    ("velocity_source", "observer", "s from the ESO velocity x2_hat (output feedback)"),
    ("eso_input", "applied", "ESO fed R M_hat^-1 sat(delta_c)"),
    ("initial_inertia", (5.0, 5.0, 0.5), "M_hat(0) halved"),
    ("initial_inertia", (20.0, 20.0, 2.0), "M_hat(0) doubled"),
    ("rbf_width", 1.0, "narrower basis"),
    ("rbf_width", 4.0, "wider basis"),
    ("aux_threshold", 0.1, "kappa ten times larger"),
    ("sample_time", 0.01, "controller sampled every 10 ms (plant still at 1 ms)"),
)
RUNS = RUNS + tuple(
    RunSpec(f"sensitivity-{i:02d}", "proposed", False, {opt: val},
            label=f"{opt} = {val}", group="sensitivity", note=why)
    for i, (opt, val, why) in enumerate(SENSITIVITY))
SENSITIVITY_COLUMNS = [("option", "option"), ("value", "value"), ("why", "alternative"),
                       ("status", "status")] + [
    (k, f"{h} {lab}") for c, lab in zip(CHANNELS, ("x", "y", "ψ"))
    for k, h in ((f"iae_{c}", "IAE"), (f"change_{c}", "change [%]"))]


def _sensitivity(records: dict) -> list[dict]:
    base = records.get("proposed")
    rows = []
    for spec in RUNS:
        rec = records.get(spec.name)
        if spec.group != "sensitivity" or rec is None:
            continue
        (opt, val), = spec.options.items()
        row = {"run": spec.name, "option": opt, "value": str(list(val) if isinstance(val, tuple)
                                                             else val),
               "why": spec.note, "status": rec["status"]}
        for i, c in enumerate(CHANNELS):
            v = _num(rec["iae"][i])
            b = _num(base["iae"][i]) if base else float("nan")
            row[f"iae_{c}"] = v
            row[f"change_{c}"] = 100 * (v / b - 1) if math.isfinite(v) and math.isfinite(b) \
                else float("nan")
        rows.append(row)
    return rows


ABLATION_ROWS = ("proposed", "proposed-matched", "proposed-compensated", "l-orl",
                 "l-orl-no-identifier", "b-orl", "b-orl-no-identifier")


# --------------------------------------------------------------------------- helpers
def _clean(obj):
    """JSON-friendly copy: numpy to Python, NaN/inf to None."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def _num(v) -> float:
    return float("nan") if v is None else float(v)


def _write_csv(path: Path, rows: list[dict]) -> None:
    cols = list(rows[0]) if rows else []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if isinstance(r.get(k), float) and not math.isfinite(r[k])
                            else r.get(k, "")) for k in cols})


def fmt(v, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; "—" for missing."""
    if v is None or v == "":
        return "—"
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return str(v)
    v = float(v)
    if not math.isfinite(v):
        return "—"
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}" if abs(v) < 10 ** digits else f"{v:.0f}"


def md_table(rows: list[dict], columns: list[tuple[str, str]]) -> str:
    """A Markdown table of ``rows`` with ``columns`` = [(key, header)]."""
    head = "| " + " | ".join(h for _, h in columns) + " |"
    sep = "|" + "|".join("---" for _ in columns) + "|"
    body = ["| " + " | ".join(fmt(r.get(k)) for k, _ in columns) + " |" for r in rows]
    return "\n".join([head, sep, *body])


# --------------------------------------------------------------------------- runs
def run_one(spec: RunSpec, *, duration: float, seed: int, t0: float) -> tuple[dict, object]:
    """Simulate one spec; returns (record, Result or None). Never raises for a bad run."""
    rec = {"name": spec.name, "label": spec.label, "controller": spec.controller,
           "noise": spec.noise, "options": spec.options, "group": spec.group, "seed": seed,
           "duration": duration, "t0": t0}
    if spec.controller not in CONTROLLERS:
        rec.update(status="unavailable", message=f"controller {spec.controller!r} is not "
                   f"registered (have {sorted(CONTROLLERS)})", t_stop=0.0, wall_time_s=0.0,
                   iae=[None] * 3, metrics={}, settings={})
        return rec, None
    start = time.perf_counter()
    try:
        sc = paper(spec.controller, sensor_noise=spec.noise, seed=seed, duration=duration,
                   controller_options=dict(spec.options) or None)
        res = simulate(sc)
    except Exception as exc:  # a broken controller must not stop the reproduction
        rec.update(status="error", message=f"{type(exc).__name__}: {exc}", t_stop=0.0,
                   wall_time_s=time.perf_counter() - start, iae=[None] * 3, metrics={},
                   settings={})
        return rec, None
    wall = time.perf_counter() - start
    summ = metrics.summary(res, t0)
    ok = res.ok
    iae = [summ.get(f"iae_{c}") for c in CHANNELS] if ok else [None] * 3
    rec.update(status=res.status, message=res.message, t_stop=float(res.t_stop),
               wall_time_s=wall, iae=iae, metrics=summ, settings=res.settings)
    return rec, res


def _write_record(out: Path, rec: dict) -> Path:
    path = out / "runs" / f"{rec['name']}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_clean(rec), indent=2))
    return path


# --------------------------------------------------------------------------- tables
def _iae_table(records: dict, names: list[tuple[str, str]], paper_values: dict) -> list[dict]:
    rows = []
    for run_name, ctrl in names:
        rec = records.get(run_name)
        if rec is None:
            continue
        row = {"method": rec["label"], "run": run_name, "status": rec["status"],
               "t_stop": rec["t_stop"]}
        pv = paper_values.get(ctrl) if ctrl else None
        for i, c in enumerate(CHANNELS):
            ours = _num(rec["iae"][i])
            row[f"iae_{c}"] = ours
            ref = pv[i] if pv else float("nan")
            row[f"paper_{c}"] = ref
            row[f"ratio_{c}"] = ours / ref if math.isfinite(ours) and math.isfinite(ref) \
                else float("nan")
        rows.append(row)
    return rows


def _reductions(table1: list[dict]) -> list[dict]:
    by = {r["run"]: r for r in table1}
    prop = by.get("proposed")
    rows = []
    for c_i, c in enumerate(CHANNELS):
        for other in ("l-orl", "b-orl"):
            p_prop, p_other = PAPER_TABLE1["proposed"][c_i], PAPER_TABLE1[other][c_i]
            o_prop = prop[f"iae_{c}"] if prop else float("nan")
            o_other = by[other][f"iae_{c}"] if other in by else float("nan")
            rows.append({
                "channel": c, "versus": LABELS[other],
                "paper_text_pct": PAPER_REDUCTIONS[(c, other)],
                "paper_table_pct": 100 * (p_other - p_prop) / p_prop,
                "ours_pct": 100 * (o_other - o_prop) / o_prop,
                "paper_conventional_pct": 100 * (p_other - p_prop) / p_other,
                "ours_conventional_pct": 100 * (o_other - o_prop) / o_other,
            })
    return rows


EXTRA_KEYS = ([f"iae_{c}" for c in CHANNELS] + [f"iae0_{c}" for c in CHANNELS]
              + [f"ise_{c}" for c in CHANNELS] + [f"rms_{c}" for c in CHANNELS]
              + [f"peak_{c}" for c in CHANNELS] + ["energy"]
              + [f"saturated_{c}" for c in CHANNELS])


def _extra(records: dict) -> list[dict]:
    rows = []
    for spec in RUNS:
        rec = records.get(spec.name)
        if rec is None:
            continue
        row = {"run": spec.name, "method": rec["label"] + (" + noise" if spec.noise else ""),
               "status": rec["status"], "t_stop": rec["t_stop"],
               "wall_time_s": rec["wall_time_s"]}
        m = rec.get("metrics") or {}
        for k in EXTRA_KEYS:
            row[k] = _num(m.get(k)) if rec["status"] == "ok" else float("nan")
        rows.append(row)
    return rows


TABLE1_COLUMNS = [("method", "Method"), ("status", "status")] + [
    (f"{k}_{c}", f"{h} {lab}" + (f" [{unit}]" if k != "ratio" else ""))
    for c, lab, unit in zip(CHANNELS, ("x", "y", "ψ"), ("m s", "m s", "rad s"))
    for k, h in (("iae", "ours"), ("paper", "paper"), ("ratio", "ratio"))]
REDUCTION_COLUMNS = [("channel", "channel"), ("versus", "vs"),
                     ("paper_text_pct", "paper text [%]"),
                     ("paper_table_pct", "paper Table 1 by formula [%]"),
                     ("ours_pct", "ours [%]"),
                     ("paper_conventional_pct", "paper, (other−prop)/other [%]"),
                     ("ours_conventional_pct", "ours, (other−prop)/other [%]")]
ABLATION_COLUMNS = [("method", "Method"), ("status", "status")] + [
    (f"iae_{c}", f"IAE {lab} [{unit}]")
    for c, lab, unit in zip(CHANNELS, ("x", "y", "ψ"), ("m s", "m s", "rad s"))]
EXTRA_COLUMNS = ([("method", "Method"), ("status", "status")]
                 + [(k, k) for k in EXTRA_KEYS] + [("wall_time_s", "wall [s]")])


def write_table(out: Path, stem: str, rows: list[dict], columns) -> str:
    """Write ``stem``.csv (every key) and ``stem``.md (``columns``); return the Markdown."""
    _write_csv(out / f"{stem}.csv", rows)
    md = md_table(rows, columns)
    (out / f"{stem}.md").write_text(md + "\n")
    return md


# --------------------------------------------------------------------------- findings
def _order(values: dict) -> list[str]:
    return [k for k, v in sorted(values.items(), key=lambda kv: kv[1])]


def findings(tables: dict, records: dict) -> list[str]:
    """Plain-language statements of agreement and disagreement, computed from the tables."""
    out = []
    t1 = {r["run"]: r for r in tables["table1"]}
    t2 = {r["run"].replace("+noise", ""): r for r in tables["table2"]}
    durations = {r["duration"] for r in records.values()}
    if any(abs(d - 90.0) > 1e-9 for d in durations):
        out.append(f"The runs last {', '.join(fmt(d) for d in sorted(durations))} s, not the "
                   f"paper's 90 s, so the IAE values below cover a different window and their "
                   f"ratios to the paper's are not a test of agreement.")
    bad = [r for r in records.values() if r["status"] != "ok"]
    if not bad:
        out.append(f"All {len(records)} runs finished without diverging.")
    for r in bad:
        if r["status"] == "diverged":
            out.append(f"Run {r['name']} diverged at t = {r['t_stop']:.2f} s "
                       f"({r['message']}); its IAE is left blank.")
        else:
            out.append(f"Run {r['name']} did not run ({r['status']}: {r['message']}).")
    for c_i, c in enumerate(CHANNELS):
        ours = {LABELS[k]: t1[k][f"iae_{c}"] for k in PAPER_CONTROLLERS
                if k in t1 and math.isfinite(t1[k][f"iae_{c}"])}
        if len(ours) < 2:
            continue
        theirs = {LABELS[k]: PAPER_TABLE1[k][c_i] for k in PAPER_CONTROLLERS
                  if LABELS[k] in ours}
        o, p = _order(ours), _order(theirs)
        verdict = "matches" if o == p else "does not match"
        out.append(f"Channel {c}: our ordering {' < '.join(o)} {verdict} the paper's "
                   f"{' < '.join(p)} (Table 1, smaller IAE is better).")
    for name, tab in (("Table 1", tables["table1"]), ("Table 2", tables["table2"])):
        cells = [(r["method"], c, r[f"ratio_{c}"]) for r in tab for c in CHANNELS
                 if math.isfinite(r[f"ratio_{c}"])]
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
        s = (f"Reductions: the paper's six percentages all equal (IAE_other − IAE_proposed) / "
             f"IAE_proposed of its Table 1 (largest difference "
             f"{max(abs(r['paper_text_pct'] - r['paper_table_pct']) for r in tables['reductions']):.2f} "
             f"points). With our numbers {len(same)} of {len(red)} have the paper's sign "
             f"(the proposed controller better)")
        diff = [r for r in red if r not in same]
        if diff:
            s += "; opposite sign: " + ", ".join(
                f"{r['channel']} vs {r['versus']} ({r['ours_pct']:.1f} %)" for r in diff)
        out.append(s + ".")
    for k in PAPER_CONTROLLERS:
        if k in t1 and k in t2:
            a = [t2[k][f"iae_{c}"] / t1[k][f"iae_{c}"] - 1 for c in CHANNELS]
            b = [PAPER_TABLE2[k][i] / PAPER_TABLE1[k][i] - 1 for i in range(3)]
            if all(math.isfinite(v) for v in a):
                out.append(f"Sensor noise changed the {LABELS[k]} IAE by "
                           + ", ".join(f"{100 * v:+.1f} %" for v in a)
                           + " (x, y, ψ); the paper's Table 2 vs Table 1: "
                           + ", ".join(f"{100 * v:+.1f} %" for v in b) + ".")
    best2 = []
    for c in CHANNELS:
        vals = {r["method"]: r[f"iae_{c}"] for r in tables["table2"]
                if math.isfinite(r[f"iae_{c}"])}
        if len(vals) >= 2:
            best2.append(f"{c}: {_order(vals)[0]}")
    if best2:
        out.append("With sensor noise the best controller per channel is " + "; ".join(best2)
                   + " (the paper: Proposed on every channel).")
    if "proposed-matched" in t1 and "proposed" in t1:
        m, p = t1["proposed-matched"], t1["proposed"]
        if all(math.isfinite(m[f"iae_{c}"]) and math.isfinite(p[f"iae_{c}"]) for c in CHANNELS):
            s = ("Information-matched row: starting the proposed controller from M̂(0) = M "
                 "changes its IAE by " + ", ".join(
                     f"{100 * (m[f'iae_{c}'] / p[f'iae_{c}'] - 1):+.1f} %" for c in CHANNELS)
                 + " (x, y, ψ) relative to the default M̂(0)")
            for k in ("l-orl", "b-orl"):
                if k in t1 and all(math.isfinite(t1[k][f"iae_{c}"]) for c in CHANNELS):
                    better = [c for c in CHANNELS if m[f"iae_{c}"] < t1[k][f"iae_{c}"]]
                    s += (f"; with the same model information as {LABELS[k]} it is better on "
                          f"{len(better)} of 3 channels" + (f" ({', '.join(better)})"
                                                            if better else ""))
            out.append(s + ".")
    ex = {r["run"]: r for r in tables["table_extra"]}
    for c in CHANNELS:
        vals = {LABELS[k]: ex[k][f"iae0_{c}"] for k in PAPER_CONTROLLERS
                if k in ex and math.isfinite(ex[k][f"iae0_{c}"])}
        if len(vals) >= 2:
            theirs = _order({LABELS[k]: PAPER_TABLE1[k][CHANNELS.index(c)]
                             for k in PAPER_CONTROLLERS if LABELS[k] in vals})
            o = _order(vals)
            out.append(f"From t0 = 0 (transient included), channel {c}: "
                       + " < ".join(f"{k} {vals[k]:.3g}" for k in o)
                       + (" — the same ordering as the paper's Table 1." if o == theirs else
                          f" — the paper's Table 1 ordering is {' < '.join(theirs)}."))
    ab = {r["run"]: r for r in tables.get("ablation", [])}
    if "proposed-compensated" in ab and "proposed" in ab:
        c_, p_ = ab["proposed-compensated"], ab["proposed"]
        if all(math.isfinite(c_[f"iae_{c}"]) for c in CHANNELS):
            s = ("Ablation: adding the compensation −Λη̇_e − f̂ + η̈_d to the proposed law "
                 "(no model information) gives IAE " + ", ".join(
                     f"{c_[f'iae_{c}']:.3g}" for c in CHANNELS) + " (x, y, ψ), "
                 + ", ".join(f"{100 * (c_[f'iae_{c}'] / p_[f'iae_{c}'] - 1):+.0f} %"
                             for c in CHANNELS) + " against the printed law")
            for k in ("l-orl", "b-orl"):
                if k in ab and all(math.isfinite(ab[k][f"iae_{c}"]) for c in CHANNELS):
                    better = [c for c in CHANNELS if c_[f"iae_{c}"] < ab[k][f"iae_{c}"]]
                    s += f"; better than {LABELS[k]} on {len(better)} of 3 channels"
            if all(c_[f"iae_{c}"] < 0.5 * p_[f"iae_{c}"] for c in CHANNELS):
                s += (". The compensation alone removes more than half of the proposed "
                      "controller's IAE on every channel, so most of its gap to the baselines "
                      "comes from this term missing in eq. (42), not from model knowledge")
            out.append(s + ".")
    for k in ("l-orl", "b-orl"):
        nk = f"{k}-no-identifier"
        if nk in ab and k in ab and all(math.isfinite(ab[nk][f"iae_{c}"]) for c in CHANNELS):
            out.append(f"Ablation: {LABELS[k]} without its identifier gives IAE " + ", ".join(
                f"{ab[nk][f'iae_{c}']:.3g}" for c in CHANNELS) + " (x, y, ψ), "
                + ", ".join(f"{ab[nk][f'iae_{c}'] / ab[k][f'iae_{c}']:.1f}×" for c in CHANNELS)
                + " its default; the proposed controller's is " + ", ".join(
                    f"{ab['proposed'][f'iae_{c}']:.3g}" for c in CHANNELS) + ".")
    sens = [r for r in tables.get("sensitivity", []) if r["status"] == "ok"]
    if sens:
        big = [r for r in sens if any(abs(r[f"change_{c}"]) > 10 for c in CHANNELS)]
        s = (f"Sensitivity: of {len(sens)} single changes to choices the paper leaves open, "
             f"{len(big)} move an IAE by more than 10 %")
        if big:
            s += ": " + "; ".join(
                f"{r['option']} = {r['value']} (" + ", ".join(
                    f"{c} {r[f'change_{c}']:+.0f} %" for c in CHANNELS) + ")" for r in big)
        out.append(s + ".")
    failed = [r for r in tables.get("sensitivity", []) if r["status"] != "ok"]
    for r in failed:
        out.append(f"Sensitivity run {r['option']} = {r['value']} ended {r['status']}.")
    for k in ("pid", "backstepping"):
        if k in ex and ex[k]["status"] == "ok" and "proposed" in ex:
            ratios = [ex[k][f"iae_{c}"] / ex["proposed"][f"iae_{c}"] for c in CHANNELS]
            out.append(f"{ex[k]['method']} (classical, no paper value): IAE "
                       + ", ".join(f"{ex[k][f'iae_{c}']:.4g}" for c in CHANNELS)
                       + " (x, y, ψ), i.e. " + ", ".join(f"{fmt(v, 3)}×" for v in ratios)
                       + " the proposed controller's.")
    return out


# --------------------------------------------------------------------------- main
def _progress(enabled: bool, total: int):
    if not enabled:
        return None
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn)

    return Progress(TextColumn("[bold]reproduce[/] {task.description}"), BarColumn(),
                    MofNCompleteColumn(), TimeElapsedColumn())


def reproduce(out: Path, *, duration: float = 90.0, progress: bool = True, seed: int = 0) -> dict:
    """Run the paper's experiment and write tables, figures and a report into ``out``.

    Parameters
    ----------
    out : Path
        Output folder (created). Receives ``table1``, ``table2``, ``reductions``,
        ``table_extra``, ``ablation``, ``sensitivity`` (``.csv`` and ``.md``), ``fig02_*.png`` ... ``fig11_*.png``,
        ``report.md``, ``report.html`` and ``runs/<name>.json``.
    duration : float
        Simulated time of each run [s]; the paper's is 90 s.
    progress : bool
        Show a progress bar over the runs.
    seed : int
        Seed of every run (the sensor noise of Remark 6).

    Returns
    -------
    dict
        ``table1``, ``table2``, ``reductions``, ``table_extra``, ``ablation`` (lists of row
        dicts), ``runs`` (run records by name), ``findings`` (statements),
        ``files`` (paths written) and ``elapsed_s``.
    """
    from .report import write_report

    start = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = IAE_T0 if duration > IAE_T0 + 1.0 else 0.0
    records, results = {}, {}
    bar = _progress(progress, len(RUNS))
    task = None
    if bar is not None:
        bar.start()
        task = bar.add_task("", total=len(RUNS))
    try:
        for spec in RUNS:
            if bar is not None:
                bar.update(task, description=spec.name)
            rec, res = run_one(spec, duration=duration, seed=seed, t0=t0)
            records[spec.name] = rec
            _write_record(out, rec)
            if res is not None and spec.group in ("paper", "noise", "classical"):
                results[spec.name] = res
            if bar is not None:
                bar.advance(task)
    finally:
        if bar is not None:
            bar.stop()
    sim_time = time.perf_counter() - start

    tables = {
        "table1": _iae_table(records, [("proposed", "proposed"), ("l-orl", "l-orl"),
                                       ("b-orl", "b-orl"), ("proposed-matched", None)],
                             PAPER_TABLE1),
        "table2": _iae_table(records, [("proposed+noise", "proposed"),
                                       ("l-orl+noise", "l-orl"), ("b-orl+noise", "b-orl")],
                             PAPER_TABLE2),
    }
    tables["ablation"] = _iae_table(records, [(n, None) for n in ABLATION_ROWS], {})
    tables["sensitivity"] = _sensitivity(records)
    tables["reductions"] = _reductions(tables["table1"])
    tables["table_extra"] = _extra(records)
    md = {"table1": write_table(out, "table1", tables["table1"], TABLE1_COLUMNS),
          "table2": write_table(out, "table2", tables["table2"], TABLE1_COLUMNS),
          "reductions": write_table(out, "reductions", tables["reductions"], REDUCTION_COLUMNS),
          "table_extra": write_table(out, "table_extra", tables["table_extra"], EXTRA_COLUMNS),
          "ablation": write_table(out, "ablation", tables["ablation"], ABLATION_COLUMNS),
          "sensitivity": write_table(out, "sensitivity", tables["sensitivity"],
                                     SENSITIVITY_COLUMNS)}

    def pick(group_names):
        return {records[n]["label"]: results[n] for n in group_names if n in results}

    nominal = pick(["proposed", "l-orl", "b-orl"])
    noisy = pick(["proposed+noise", "l-orl+noise", "b-orl+noise"])
    figs = paper_figures(nominal, noisy, out)
    everyone = pick(["proposed", "l-orl", "b-orl", "pid", "backstepping"])
    if everyone:
        figs.append(save(comprehensive_error_figure(
            everyone, title="All controllers: comprehensive tracking error z (no noise)"),
            out / "extra_all_controllers_z.png"))
    results.clear()
    stated = findings(tables, records)
    timing = {"simulation_s": sim_time, "total_s": None, "t0": t0}
    files = write_report(out, tables=tables, markdown_tables=md, records=records,
                         findings=stated, figures=figs, timing=timing, duration=duration,
                         seed=seed, start=start)
    elapsed = time.perf_counter() - start
    return {**tables, "runs": records, "findings": stated,
            "files": [*figs, *files], "elapsed_s": elapsed}


__all__ = ["reproduce", "RUNS", "RunSpec", "PAPER_TABLE1", "PAPER_TABLE2", "PAPER_REDUCTIONS",
           "findings", "run_one", "IAE_T0", "SENSITIVITY"]
