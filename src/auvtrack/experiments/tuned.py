"""Table 1 with every controller tuned equally (``auvtrack reproduce --tuned``).

The paper compares its controller with hand-picked gains against baselines
whose gains it does not print. This table gives each registered controller the
same tuning budget instead: Optuna TPE, the same number of trials, the same
cost (IAE x + y + psi from t0 = 10 s plus a control-effort term, see
:mod:`auvtrack.campaign.tune`) and the same constraints (peak command, time
saturated, chattering, no failure, the proposed controller's stability
conditions: a tuned row never breaks them), on the paper's calm scenario of
Table 1 under its ideal loop. The
tuned gains are then run on that same scenario, so the table says how well
each controller *can* do on Table 1's run; it is an in-sample number, and
``auvtrack tune --all CONFIG`` with an ``[uncertainty]`` table gives the
held-out comparison under uncertainty. The paper-gains row of each controller
is kept beside it.
"""

from __future__ import annotations

from pathlib import Path

from ..campaign.tune import tune_all
from ..campaign.tuning.record import record_of
from ..campaign.tuning.settings import TuneSettings
from ..plots import LABELS
from .runs import CHANNELS, IAE_T0, PAPER_TABLE1
from .sections import table_block
from .tables import fmt, write_table

__all__ = ["tuned_table", "TUNED_COLUMNS", "tuned_blocks"]

_LIMITS = TuneSettings()
"""The default constraints the text of the tuned table states."""

_EFFORT = ("iae0_sum", "command_peak_ratio", "command_variation_sum", "saturated_max")
TUNED_COLUMNS = (
    [("method", "Method"), ("gains", "gains")]
    + [
        (f"iae_{c}", f"IAE {lab} [{unit}]")
        for c, lab, unit in zip(CHANNELS, ("x", "y", "ψ"), ("m s", "m s", "rad s"), strict=True)
    ]
    + [
        ("iae_sum", "IAE sum"),
        ("iae0_sum", "IAE sum from 0"),
        ("energy", "energy [N² s]"),
        ("command_peak_ratio", "peak |τ|/τmax"),
        ("command_variation_sum", "TV τ [/s]"),
        ("saturated_max", "saturated"),
        ("trials", "trials"),
        ("options", "tuned options"),
    ]
)


def tuned_table(
    out: Path, *, duration: float, seed: int, trials: int, workers: int | None = None, progress=None
) -> tuple[list[dict], str]:
    """Tune every registered controller on the paper scenario and tabulate its IAE.

    Returns the rows (paper gains and tuned, per controller, plus the paper's own
    Table 1 values) and the Markdown table; writes ``table_tuned.csv``/``.md`` and
    the studies under ``out/tuned/``.
    """
    t0 = IAE_T0 if duration > IAE_T0 + 1.0 else 0.0
    data = {
        "simulation": {"duration": duration, "seed": seed},
        "metrics": {"t0": t0},
        "campaign": {"seed": seed},
        # Table 1's run is the paper's ideal loop; the constraints of [tune] (their defaults)
        # keep every tuned row within the limits a vehicle can fly
        "tune": {"samples": 1, "seed": seed, "profile": "ideal"},
    }
    res = tune_all(
        data, trials, Path(out) / "tuned", workers=workers, eval_samples=1, progress=progress
    )
    by = {(r["controller"], r["sample"]): r for r in res["evaluation"].rows}
    rows = []
    for label, tr in res["tuned"].items():
        study = tr["study"]
        default = next((t for t in study.trials if t.number == 0), None)
        name = LABELS.get(label, label)
        tuned = by.get((label, 0))
        if default is not None:
            attrs = record_of(default)
            rows.append(
                {
                    "method": name,
                    "gains": "paper / default",
                    **{f"iae_{c}": attrs.get(f"iae_{c}_mean") for c in CHANNELS},
                    "iae_sum": attrs.get("iae_sum_mean"),
                    "energy": attrs.get("energy_mean"),
                    # what the study recorded of the effort columns (None: not recorded)
                    **{k: attrs.get(f"{k}_mean") for k in _EFFORT},
                    "trials": "",
                    "options": "",
                }
            )
        if tuned is None:  # no trial within the constraints: said, not run
            rows.append({"method": name, "gains": "tuned: no feasible trial", "trials": ""})
        else:
            rows.append(
                {
                    "method": name,
                    "gains": "tuned",
                    "trials": len(study.trials),
                    **{f"iae_{c}": tuned[f"iae_{c}"] for c in CHANNELS},
                    "iae_sum": tuned["iae_sum"],
                    "energy": tuned["energy"],
                    **{k: tuned.get(k) for k in _EFFORT},
                    "options": ", ".join(f"{k} = {fmt(v)}" for k, v in tr["best"].items()),
                }
            )
        if label in PAPER_TABLE1:
            rows.append(
                {
                    "method": name,
                    "gains": "paper's Table 1 (printed)",
                    **{f"iae_{c}": v for c, v in zip(CHANNELS, PAPER_TABLE1[label], strict=True)},
                    "iae_sum": sum(PAPER_TABLE1[label]),
                    "trials": "",
                    "options": "",
                }
            )
    md = write_table(Path(out), "table_tuned", rows, TUNED_COLUMNS)
    return rows, md


def tuned_blocks(rows: list[dict], trials_note: str = "") -> list[tuple]:
    """Report blocks of the tuned-equally table (for ``experiments.report``)."""
    return [
        ("h2", "Table 1 with each controller tuned equally"),
        (
            "p",
            "Every registered controller tuned by Optuna TPE with the same number of trials and "
            "the same cost (IAE x + y + ψ from t0 plus 1e-6 × control energy) on the calm paper "
            "scenario, within the same constraints (peak command at most "
            f"{_LIMITS.max_command_ratio:g} τ_max, a channel saturated at most "
            f"{_LIMITS.max_saturated_time:.0%} of the run, chattering at most "
            f"{_LIMITS.max_command_variation:g} τ_max per second after t0, no failed run, the "
            "proposed controller's stability conditions), then run with its best feasible gains; "
            "the paper-gains row (trial 0 of each study: the controller's defaults) and the "
            "paper's printed Table 1 are kept beside it. Tuned and evaluated on the same run: how"
            " well each controller can do on Table 1, not a held-out result (auvtrack tune --all "
            "with [uncertainty] gives that)." + trials_note,
        ),
        table_block(rows, TUNED_COLUMNS),
    ]
