"""The reproduction report: Markdown and one self-contained HTML page.

The report is built as a list of blocks (headings, paragraphs, lists, tables,
figures) rendered twice, so the two files say the same thing. Every number in
it comes from the run records, the controllers' ``settings()`` and the
scenario's ``describe()``; nothing is typed in by hand.
"""

from __future__ import annotations

import datetime as _dt
import time
from pathlib import Path

import numpy as np

from .._version import __version__
from ..controllers import CONTROLLERS
from ..io import write_text
from ..io.blocks import render_html, render_markdown
from ..scenarios import paper_noise
from ..vehicles import dynamics, paper_auv
from .findings import SAME_LAW_NOTE, in_short, same_law
from .reading import blocks as reading_blocks
from .reading import sensitivity_blocks as reading_sensitivity_blocks
from .runs import IAE_T0, RUNS
from .sections import table_block
from .tables import (
    TABLE_COLUMNS,
    fmt,
)
from .tuned import tuned_blocks


def _superscripts(term: str) -> str:
    """A basis term as the report prints it: u^2 as u²."""
    return term.replace("^2", "²").replace("^3", "³")


DAMPING_BASIS = tuple(map(_superscripts, dynamics.DAMPING_BASIS))
DISTURBANCE_BASIS = tuple(map(_superscripts, dynamics.DISTURBANCE_BASIS))

# The open points of docs/design.md §3: (open point, settings keys of the proposed controller, why)
OPEN_POINTS = (
    (
        "basis φ(s)",
        ("n_neurons", "rbf_low", "rbf_high", "rbf_width"),
        "12 Gaussian RBFs with centres c_j·[1,1,1], c_j evenly spaced on [low, high]: "
        "the usual choice in this family of papers",
    ),
    (
        "initial inertia estimate M̂(0)",
        ("initial_inertia",),
        "an order-of-magnitude guess that needs no model",
    ),
    ("κ in eq. 41", ("aux_threshold",), '"a small constant"'),
    (
        "eq. 41 when ‖χ‖ < κ",
        ("aux_below_threshold",),
        "as printed, χ would stay at 0 forever; 'start' uses χ̇ = −K_χ χ + 2Δδ so saturation "
        "can start it",
    ),
    (
        "integration of eq. 41",
        ("aux_update",),
        "the (2|sᵀΔδ| + 3ΔδᵀΔδ)/‖χ‖² term is stiff near ‖χ‖ = κ; explicit Euler overshoots there",
    ),
    (
        "exploration signal n(t)",
        ("exploration",),
        "the printed signal has two components: added to surge and sway, yaw none, whole run",
    ),
    (
        "velocity used in s",
        ("velocity_source",),
        "AUVs measure velocity (DVL); 'observer' gives output feedback",
    ),
    ("Q of the cost", ("q_eigenvalue",), "Remark 7: Q = I, so λ(Q) = 1"),
    (
        "ESO input δ_m (eq. 10)",
        ("eso_input",),
        "'intermediate': the law δ_m of eq. 29, held over the sample — the only δ_m the "
        "controller knows",
    ),
    (
        "compensation of f̂ and η̈_d in δ_m",
        ("feedforward",),
        "not in the paper: law (42) is used as printed (the ablation switches it on)",
    ),
    (
        "ESO initial state",
        ("eso_init",),
        "'measured': x̂₁ = first measured η, x̂₂ = R(ψ)ν measured; x̂₃ = 0",
    ),
    (
        "integration of the controller states",
        (),
        "forward Euler at the controller period (ESO, weights, M̂; χ as above)",
    ),
)


# --------------------------------------------------------------------------- blocks
def _vehicle_lines(veh) -> list[str]:
    lines = [
        f"name: {veh.name}",
        "inertia M = diag(" + ", ".join(fmt(m, 6) for m in veh.mass) + ") [kg, kg, kg m²]",
    ]
    for i in range(3):
        for j in range(3):
            coef = veh.damping[i, j]
            if np.any(coef != 0):
                terms = " + ".join(
                    f"{fmt(c, 6)}·{b}" if b != "1" else fmt(c, 6)
                    for c, b in zip(coef, DAMPING_BASIS, strict=True)
                    if c != 0
                )
                lines.append(f"d{i + 1}{j + 1} = {terms.replace('+ -', '− ')}")
    dist = []
    for i, name in enumerate(("surge", "sway", "yaw")):
        coef = veh.disturbance[i]
        terms = (
            " + ".join(
                f"{fmt(c, 6)}·{b}" if b != "1" else fmt(c, 6)
                for c, b in zip(coef, DISTURBANCE_BASIS, strict=True)
                if c != 0
            )
            or "0"
        )
        dist.append(f"{name}: {terms.replace('+ -', '− ')}")
    lines.append("disturbance d(ν): " + "; ".join(dist))
    lines.append(
        "input limits τ_max = [" + ", ".join(fmt(v) for v in veh.tau_max) + "] [N, N, N m] (eq. 2)"
    )
    return lines


def _kv_rows(d: dict, prefix="") -> list[list[str]]:
    rows = []
    for k, v in d.items():
        if isinstance(v, dict):
            rows += _kv_rows(v, prefix=f"{prefix}{k}.")
        elif isinstance(v, (list, tuple)):
            rows.append(
                [
                    f"{prefix}{k}",
                    "[" + ", ".join(fmt(x) if not isinstance(x, str) else x for x in v) + "]",
                ]
            )
        else:
            rows.append([f"{prefix}{k}", fmt(v) if not isinstance(v, str) else v])
    return rows


def _table_section(title: str, text: str, tables: dict, name: str) -> list[tuple]:
    """A report section: heading ``title``, paragraph ``text``, then the table ``name``."""
    return [("h2", title), ("p", text), table_block(tables[name], TABLE_COLUMNS[name])]


def build_blocks(
    *, tables, records, findings, figures, timing, duration, seed, runs=RUNS, reading=None
) -> list[tuple]:
    """The report as blocks: ("h1"|"h2"|"h3"|"p", text), ("ul", items),
    ("table", header, rows), ("img", path, caption). ``reading``: the result of
    :func:`.reading.analyse`, its section and captions."""
    B: list[tuple] = []
    now = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    B.append(("h1", "Reproduction of Li, Wang and Ma (2023), Section 4"))
    B.append(
        (
            "p",
            f"Generated by auvtrack {__version__} on {now}. Duration "
            f"{fmt(duration)} s per run, seed {seed}, IAE from t0 = {fmt(timing['t0'])} s "
            f"(eq. 48). Simulation wall time {timing['simulation_s']:.1f} s, total "
            f"{timing['total_s']:.1f} s. Controllers registered: "
            f"{', '.join(sorted(CONTROLLERS))}.",
        )
    )

    B.append(("h2", "Where our results agree with the paper, and where they do not"))
    short = in_short(tables)
    if short:
        B.append(("p", "In short: " + short))
    B.append(("ul", list(findings)))

    # ---- setup
    base = next((r for r in records.values() if r["status"] == "ok" and r["settings"]), None)
    B.append(("h2", "Setup"))
    veh = paper_auv()
    B.append(("h3", "Vehicle (eq. 1, Section 4)"))
    B.append(("ul", _vehicle_lines(veh)))
    if base is not None:
        s = base["settings"]
        ref = s["reference"]
        B.append(("h3", "Scenario"))
        items = [
            "reference: "
            + ref.get("kind", "?")
            + " — "
            + ", ".join(f"{k} = {fmt(v)}" for k, v in ref.items() if k != "kind")
            + " (x_d = speed·t, y_d = amplitude·sin(t/period), ψ_d = path tangent heading)",
            "initial pose η(0) = ["
            + ", ".join(fmt(v) for v in s["initial_position"])
            + "] [m, m, rad]; initial velocity ν(0) = ["
            + ", ".join(fmt(v) for v in s["initial_velocity"])
            + "]",
            "input limits τ_max = [" + ", ".join(fmt(v) for v in s["tau_max"]) + "]",
            f"plant integrator: RK4 with step {fmt(s['time_step'])} s; controller sample time "
            f"{fmt(s['controller'].get('sample_time', s['time_step']))} s (zero-order hold)",
            f"duration {fmt(s['duration'])} s; a run stops as diverged beyond "
            f"{fmt(s['divergence_bound'])} (position error or velocity)",
        ]
        noisy = next((r for r in records.values() if r["noise"] and r["settings"]), None)
        if noisy is not None and noisy["settings"].get("sensor_noise"):
            n = noisy["settings"]["sensor_noise"]
            items.append(
                f"sensor noise (Remark 6, Table 2 runs): Gaussian on η for {fmt(n['start'])} < t "
                f"< {fmt(n['stop'])} s, std ["
                + ", ".join(fmt(v) for v in n["eta_std"])
                + "] [m, m, rad], on ν ["
                + ", ".join(fmt(v) for v in n["nu_std"])
                + f"], seed {noisy['seed']}"
            )
        B.append(("ul", items))

    # ---- defaults
    B.append(("h2", "Defaults where the paper is silent"))
    B.append(
        (
            "p",
            "Each open point is a named option of the code; the values below are read "
            "from the proposed controller's settings() in this run (docs/design.md §3).",
        )
    )
    prop = records.get("proposed", {}).get("settings", {}).get("controller", {})
    rows = []
    for point, keys, why in OPEN_POINTS:
        val = "; ".join(f"{k} = {_kv_rows({k: prop[k]})[0][1]}" for k in keys if k in prop)
        rows.append([point, val or "fixed (not an option)", why])
    sn = paper_noise()
    rows.append(
        [
            "sensor noise magnitude (Remark 6)",
            "eta_std = [" + ", ".join(fmt(v) for v in sn.eta_std) + f"], window "
            f"{fmt(sn.start)}–{fmt(sn.stop)} s",
            "magnitude not given in the paper",
        ]
    )
    rows.append(
        [
            "sensor noise bandwidth (Remark 6)",
            f"hold = {sn.hold}; correlation_time = {fmt(sn.correlation_time)}",
            "not given in the paper: a new independent value every plant step (the "
            "section 'The paper, read closer' runs Table 2 under other readings)",
        ]
    )
    rows.append(
        [
            "IAE start t0 (eq. 48)",
            f"{fmt(IAE_T0)} s (t0 = 0 in the extra table)",
            '"t0 represents the adjustment time"',
        ]
    )
    if base is not None:
        rows.append(
            [
                "time step",
                f"{fmt(base['settings']['time_step'])} s (plant and controller)",
                "fine enough for the ESO and the weights",
            ]
        )
    B.append(("table", ["open point", "value used", "why"], rows))

    # ---- controllers
    B.append(("h2", "Controllers"))
    B.append(
        (
            "p",
            "L-ORL and B-ORL are reconstructions: the paper names them and cites their "
            "sources but prints no laws or gains. The classical baselines are ours. "
            "All share the vehicle, reference, initial state, saturation limits and "
            "time step.",
        )
    )
    seen = set()
    for spec in runs:
        rec = records.get(spec.name)
        variant = spec.group in ("matched", "ablation")
        if spec.group in ("sensitivity", "noise-scale", "noise-bandwidth", "inertia"):
            continue  # one change each, listed in their own tables
        if rec is None or spec.noise or (spec.controller in seen and not variant):
            continue
        seen.add(spec.controller)
        B.append(("h3", rec["label"]))
        if not variant:
            cls = CONTROLLERS[spec.controller] if spec.controller in CONTROLLERS else None
            B.append(("p", getattr(cls, "description", "") or "No description."))
        else:
            B.append(
                (
                    "p",
                    spec.note
                    + " Options: "
                    + ", ".join(f"{k} = {v}" for k, v in spec.options.items())
                    + ".",
                )
            )
        if rec["status"] in ("unavailable", "error"):
            B.append(("p", f"Not run: {rec['message']}"))
            continue
        ctrl = dict(rec["settings"].get("controller", {}))
        if variant:
            default = records.get(spec.controller, {}).get("settings", {}).get("controller", {})
            ctrl = {k: v for k, v in ctrl.items() if default.get(k) != v}
            B.append(("p", f"Settings that differ from the default {spec.controller} run:"))
        B.append(("table", ["setting", "value"], _kv_rows(ctrl)))

    # ---- tables
    B += _table_section(
        "Table 1: IAE without noise",
        f"IAE of eq. (48) from t0 = {fmt(timing['t0'])} s to the end, per channel; "
        "ratio = ours / paper. The last row (information-matched) has no paper "
        "value.",
        tables,
        "table1",
    )
    if tables.get("tuned"):
        B += tuned_blocks(tables["tuned"])
    B.append(("h2", "Table 2: IAE with sensor noise (Remark 6)"))
    B.append(table_block(tables["table2"], TABLE_COLUMNS["table2"]))
    B += _table_section(
        "Noise magnitude",
        "Remark 6 gives no magnitude for its sensor noise. The same 50–55 s window "
        "with the default standard deviations multiplied by 1, 3 and 10; change = "
        "IAE / IAE without noise − 1.",
        tables,
        "noise_scale",
    )
    B += _table_section(
        "IAE reductions claimed in Section 4",
        "The paper's percentages are (IAE_other − IAE_proposed) / IAE_proposed "
        "(e.g. (2.237 − 1.547) / 1.547 = 44.6 %); the column 'paper Table 1 by "
        "formula' recomputes them from its Table 1, 'ours' from our Table 1. The "
        "last two columns give the usual reduction relative to the other "
        "controller, (IAE_other − IAE_proposed) / IAE_other.",
        tables,
        "reductions",
    )
    B += _table_section(
        "Where the difference comes from (ablations, not in the paper)",
        f"IAE from t0 = {fmt(timing['t0'])} s. Each variant changes one thing; "
        "their settings are listed under Controllers.",
        tables,
        "ablation",
    )
    B += _table_section(
        "Sensitivity to the choices the paper leaves open",
        "The proposed controller with one open choice changed at a time; change = "
        "IAE / IAE of the default run − 1. The defaults are in the table 'Defaults "
        "where the paper is silent'.",
        tables,
        "sensitivity",
    )
    B += reading_sensitivity_blocks(reading, figures=figures)
    B += reading_blocks(reading, figures=figures)
    B += _table_section(
        "All controllers, all metrics",
        f"iae_* from t0 = {fmt(timing['t0'])} s, iae0_* from 0 s, ise (squared "
        "error integral), rms, peak |error| over [t0, end]; energy = ∫‖τ‖² dt of "
        "the applied input from 0 s; saturated_* = fraction of samples where the "
        "command exceeds the limit; wall = wall-clock time of the run (includes "
        "compilation for the first run of each controller in a cold process); verdict = "
        "tracked, or the first failure rule the run broke (a status of ok only says it "
        "finished)." + (" " + SAME_LAW_NOTE if same_law(records) else ""),
        tables,
        "table_extra",
    )

    # ---- figures
    B.append(("h2", "Figures"))
    captions = (reading or {}).get("captions", {})
    placed = {"fig07b_aux_system", "sensitivity_initial_inertia"}  # in their sections
    for path in figures:
        stem = Path(path).stem
        if reading and stem in placed:
            continue
        text = stem.replace("_", " ")
        B.append(("img", Path(path), f"{text}. {captions[stem]}" if stem in captions else text))

    # ---- runs
    B.append(("h2", "Runs"))
    rows = [
        [r["name"], r["status"], fmt(r["t_stop"]), fmt(r["wall_time_s"]), r["message"] or ""]
        for r in records.values()
    ]
    B.append(("table", ["run", "status", "t_stop [s]", "wall [s]", "message"], rows))
    B.append(("p", "Each run's metrics and settings are in runs/<name>.json."))
    return B


def write_report(
    out: Path,
    *,
    tables,
    markdown_tables,
    records,
    findings,
    figures,
    timing,
    duration,
    seed,
    start,
    runs=RUNS,
    reading=None,
) -> list[Path]:
    """Write ``report.md`` and ``report.html`` into ``out``; return their paths."""
    timing = dict(timing)
    timing["total_s"] = time.perf_counter() - start
    blocks = build_blocks(
        tables=tables,
        records=records,
        findings=findings,
        figures=figures,
        timing=timing,
        duration=duration,
        seed=seed,
        runs=runs,
        reading=reading,
    )
    md_path, html_path = out / "report.md", out / "report.html"
    write_text(md_path, render_markdown(blocks))
    write_text(html_path, render_html(blocks, "auvtrack: reproduction of Li, Wang and Ma (2023)"))
    return [md_path, html_path]


__all__ = ["write_report", "build_blocks"]
