"""A bench's files: the leaderboard tables, the heat-map and one self-contained report page.

``leaderboard.csv`` (one row per vehicle, scenario and controller), ``overall.csv``
(median rank per controller), ``leaderboard.md``, ``heatmap.png``, and ``report.md`` /
``report.html`` (the figure embedded, rendered by :mod:`auvtrack.io.blocks` like a
campaign's report). Every number comes from the rows of ``results.parquet``.
"""

from __future__ import annotations

import datetime as _dt
import math
from pathlib import Path

from .._version import __version__
from ..io import fmt, render_html, render_markdown, write_csv, write_text
from ..plots import LABELS
from .figures import write_heatmap
from .leaderboard import leaderboard
from .suite import SCENARIOS, SUITE_VERSION, VEHICLES, loop_available

__all__ = ["write_report", "budget_text", "cell_table", "overall_table"]

CELL_HEADER = [
    "rank",
    "controller",
    "runs",
    "failed",
    "IAE sum from t0, mean [95 % CI]",
    "paired − best [95 % CI]",
    "worst",
    "IAE sum from 0",
    "energy [N² s]",
    "saturated (largest channel)",
    "µs per control step",
    "tuning trials (options × per option × seeds)",
]


_CHATTER = {
    "command_variation_t0_x": "chattering X after t0 [N/s]",
    "command_variation_t0_y": "chattering Y after t0 [N/s]",
    "command_variation_t0_psi": "chattering N after t0 [N m/s]",
}
"""Headers of the command's total variation per second over the scored window (metric
``command_variation_t0_*``, what the tuner bounds; leaderboard.csv has the whole run's too)."""


def budget_text(trials, dimensions, seeds) -> str:
    """A tuning budget in words: ``"38 (19 × 1 × 2)"``, the trials of every study and how
    they come about (searched options × trials per option × seeds); "—" when unknown."""
    if trials is None:
        return "—"
    if not dimensions or not seeds or trials % (dimensions * seeds):
        return str(trials)  # a fixed count per study, or a study stopped early
    return f"{trials} ({dimensions} × {trials // (dimensions * seeds)} × {seeds})"


def _name(label: str) -> str:
    return LABELS.get(label, label)


def _rank(r: float) -> str:
    return f"{r:g}"


def cell_table(cell: list[dict]) -> tuple[list, list]:
    """Header and rows of one (vehicle, scenario) leaderboard."""
    extra = [k for k in _CHATTER if cell and k in cell[0]]
    rows = []
    for e in cell:
        paired = (
            "—"
            if e["controller"] == e["vs_best"]
            else f"{fmt(e['diff_to_best'])} [{fmt(e['diff_ci_low'])}, {fmt(e['diff_ci_high'])}]"
        )
        rows.append(
            [
                _rank(e["rank"]),
                _name(e["controller"]),
                str(e["runs"]),
                str(e["failed"]),
                f"{fmt(e['score'])} [{fmt(e['score_ci_low'])}, {fmt(e['score_ci_high'])}]",
                paired,
                "diverged" if math.isinf(e["worst"]) else fmt(e["worst"]),
                fmt(e["iae0_sum"]),
                fmt(e["energy"]),
                f"{100 * e['saturated_max']:.1f} %" if math.isfinite(e["saturated_max"]) else "—",
                fmt(e["us_per_step"]),
                budget_text(e.get("tune_trials"), e.get("tune_dimensions"), e.get("tune_seeds")),
                *(fmt(e[k]) for k in extra),
            ]
        )
    return CELL_HEADER + [_CHATTER.get(k, k) for k in extra], rows


def overall_table(overall: list[dict]) -> tuple[list, list]:
    """Header and rows of the overall leaderboard (median rank over the cells)."""
    header = [
        "controller",
        "median rank",
        "mean rank",
        "best",
        "worst",
        "cells won",
        "failed",
        "tuning trials",
    ]
    rows = [
        [
            _name(e["controller"]),
            _rank(e["median_rank"]),
            f"{e['mean_rank']:.2f}",
            _rank(e["best_rank"]),
            _rank(e["worst_rank"]),
            f"{e['wins']} of {e['cells']}",
            str(e["failed"]),
            _trials_range(e.get("tune_trials_min"), e.get("tune_trials_max")),
        ]
        for e in overall
    ]
    return header, rows


def _trials_range(lo, hi) -> str:
    if lo is None:
        return "—"
    return str(lo) if lo == hi else f"{lo}–{hi}"


def _flat(board: dict) -> list[dict]:
    return [
        {"suite_version": VEHICLES[v].version, "vehicle": v, "scenario": s, **e}
        for (v, s), cell in board["cells"].items()
        for e in cell
    ]


def write_report(result, out: Path | str | None = None) -> dict:
    """Write the leaderboard, the heat-map and the report of a :class:`~.runner.BenchResult`.

    Returns ``{"files": [...], "board": leaderboard, "overall_table": (header, rows)}``.
    """
    out = Path(out or result.out)
    board = leaderboard(result.rows, result.controllers, seed=result.size.seed)
    files = [
        write_csv(out / "leaderboard.csv", _flat(board)),
        write_csv(out / "overall.csv", board["overall"]),
    ]
    oh, orows = overall_table(board["overall"])
    md = [("h2", "Overall: median rank over the scenarios"), ("table", oh, orows)]
    for (v, s), cell in board["cells"].items():
        md += [("h3", f"{s} on {v}"), ("table", *cell_table(cell))]
    files.append(write_text(out / "leaderboard.md", render_markdown(md)))
    heatmap = write_heatmap(board, result.controllers, out)
    files.append(heatmap)
    blocks = _blocks(result, board, heatmap)
    files.append(write_text(out / "report.md", render_markdown(blocks)))
    files.append(write_text(out / "report.html", render_html(blocks, "auvtrack bench")))
    return {"files": files, "board": board, "overall_table": (oh, orows)}


def _spread_text(tuned: dict) -> str:
    """The spread of the seeds' best training costs of one tuned controller."""
    if tuned.get("seed_median") is None:
        return "n/a"  # no seed had a feasible trial, or a bench of an older version
    n = tuned.get("seeds", 1)
    return (
        f"{fmt(tuned['seed_median'])} [{fmt(tuned['seed_min'])}, {fmt(tuned['seed_max'])}] "
        f"({n} seed{'s' if n != 1 else ''})"
    )


def _value(value) -> str:
    """A ``[tune]`` value as the report writes it: a number by ``:g``, anything else (an
    objective "q90", a profile) as it is."""
    is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return f"{value:g}" if is_number else str(value)


def _described(text: str, vehicle: str) -> str:
    """A scenario's description (written for the paper AUV) on ``vehicle``: with its scales
    when they are not 1, since its numbers (a 10 m radius, a figure in 90 s) are not this
    vehicle's."""
    v = VEHICLES.get(vehicle)
    if not text or v is None or (v.scale, v.time_scale) == (1.0, 1.0):
        return text
    return f"{text} (the paper AUV's; here lengths x {v.scale:g}, times x {v.time_scale:g})"


def _run_lengths(size) -> str:
    """How long a run lasts: ``size.duration`` on each vehicle's time axis (times its T),
    by vehicle when they differ ("90 s (paper), 180 s (cybership2)")."""
    lengths = {v: size.duration * VEHICLES[v].time_scale for v in size.vehicles}
    if len(set(lengths.values())) == 1:
        return f"{fmt(next(iter(lengths.values())))} s"
    return ", ".join(f"{fmt(d)} s ({v})" for v, d in lengths.items())


def _blocks(result, board: dict, heatmap: Path) -> list[tuple]:
    size = result.size
    now = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    described = {s.name: s.description for s in SCENARIOS}
    halves = ", ".join(f"{v} {VEHICLES[v].version}" for v in size.vehicles)
    B: list[tuple] = [
        ("h1", f"auvtrack bench, suite {SUITE_VERSION} ({size.name}; vehicle halves: {halves})")
    ]
    B.append(
        (
            "p",
            f"Generated by auvtrack {__version__} on {now}. {len(result.rows)} held-out runs: "
            f"{len(size.vehicles)} vehicle(s) x {len(result.scenarios)} scenarios x "
            f"{len(result.controllers)} controllers x {size.eval_samples} samples of "
            f"{_run_lengths(size)}. Wall time of this invocation {result.wall_s:.0f} s "
            f"({result.ran} runs scored in it)."
            + (" A slice of the suite (AUVTRACK_BENCH_SCENARIOS)." if result.sliced else ""),
        )
    )
    B.append(("h2", "Protocol"))
    B.append(
        (
            "ul",
            [
                f"Each controller tuned per vehicle: Optuna TPE, {size.describe()} (each "
                "study's trial 0 = its defaults; the best of the seeds' best feasible trials "
                f"is scored) on {size.train_samples} training samples of the paper path "
                "with ±20 % mass and damping error and the initial-state spread, drawn from the "
                "tuner's training stream; cost IAE x + y + ψ + 1e-6 × energy; a trial is "
                "infeasible when it breaks one of the tuner's constraints (peak command, "
                "saturated time, chattering after t0, a failed sample, the controller's "
                "stability conditions). The trials each controller got are in the tables.",
                f"Scored on {size.eval_samples} held-out samples of every scenario, drawn from "
                "the evaluation stream (disjoint from the training samples); sample i is the "
                "same draw for every controller (paired).",
                "Rank in a scenario: fewer failures first, then the lower mean IAE x + y + ψ "
                "from t0 (eq. 48); ties share their mean rank. Overall: the median rank over "
                "the scenarios.",
                "Paired − best: the mean difference to the scenario's best controller on the "
                "same samples, 95 % bootstrap interval (BCa). Worst: the largest IAE sum.",
                "µs per control step: the controller's compiled kernel alone, timed over 2000 "
                "calls along the path, the cost of a call from Python (a no-op kernel of the "
                "same signature) subtracted; best of 5.",
                "Loop: "
                + (
                    "; ".join(
                        f"{v.name} the {v.profile} profile"
                        for v in VEHICLES.values()
                        if v.name in size.vehicles
                    )
                    + "."
                    if loop_available()
                    else "ideal (the realistic profile of issue 16 §1 is not in this auvtrack yet)."
                ),
            ],
        )
    )
    B.append(("h2", "Overall"))
    B.append(("table", *overall_table(board["overall"])))
    B.append(("img", heatmap, "Each controller's score relative to the best of each scenario"))
    for (v, s), cell in board["cells"].items():
        B.append(("h3", f"{s} on {v}: {_described(described.get(s, ''), v)}"))
        B.append(("table", *cell_table(cell)))
    if result.left_out:
        B.append(("h2", "Scenarios left out"))
        B.append(("ul", [f"{k}: {why}" for k, why in result.left_out.items()]))
    B.append(("h2", "Tuned options"))
    rows = []
    for vehicle, per in result.tuned.items():
        for label, t in per.items():
            if label in result.controllers:
                opts = ", ".join(
                    f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                    for k, v in t["options"].items()
                )
                rows.append(
                    [
                        vehicle,
                        _name(label),
                        budget_text(t["trials"], t.get("dimensions"), t.get("seeds")),
                        str(t.get("feasible_trials", "")),
                        "n/a" if t["training_cost"] is None else fmt(t["training_cost"]),
                        _spread_text(t),
                        t.get("tuning", "tuned"),
                        opts or "defaults",
                    ]
                )
    header = [
        "vehicle",
        "controller",
        "trials (options × per option × seeds)",
        "feasible",
        "training cost",
        "best per seed: median [min, max]",
        "tuning",
        "options",
    ]
    B.append(("table", header, rows))
    B.append(
        (
            "p",
            "Vehicles: "
            + "; ".join(
                f"{v.name} (lengths x {v.scale:g}, times x {v.time_scale:g}"
                + "".join(f", tune.{k} = {_value(val)}" for k, val in v.tune.items())
                + ")"
                for v in VEHICLES.values()
                if v.name in size.vehicles
            )
            + ". Files: results.parquet (one row per suite version, vehicle, scenario, "
            "controller and sample), leaderboard.csv, overall.csv, tuned.json, heatmap.png.",
        )
    )
    return B
