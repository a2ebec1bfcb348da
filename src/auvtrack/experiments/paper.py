"""The experiment of Section 4 of Li, Wang and Ma (2023): runs, tables, figures, report.

:func:`reproduce` runs

- the three controllers of the paper (proposed, L-ORL, B-ORL) without noise (Table 1)
  and with the sensor noise of Remark 6 (Table 2);
- the classical baselines (PID, backstepping) without noise;
- an information-matched row: the proposed controller started from
  M̂(0) = the nominal inertia M, the model information L-ORL and B-ORL receive;
- ablations (the proposed law with the compensation eq. 42 lacks, the baselines
  without their identifiers) and the proposed controller with each choice the
  paper leaves open changed one at a time (``SENSITIVITY``);
- the paper read closer (:mod:`.reading`): Table 2 under several readings of the
  noise's bandwidth, the proposed controller over a sweep of M̂(0) and the fit of
  Table 1's ψ, the auxiliary system (41), Fig. 10 and step (B.11) of the proof;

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

import time
from collections.abc import Sequence
from pathlib import Path

from .._validation import scalar, steps
from ..controllers import CONTROLLERS
from ..io import FolderLock
from ..plots import LABELS, comprehensive_error_figure, paper_figures, save
from . import reading
from .findings import findings
from .pool import RunPool
from .report import write_report
from .runs import (
    ABLATION_ROWS,
    CHANNELS,
    IAE_T0,
    PAPER_CONTROLLERS,
    PAPER_REDUCTIONS,
    PAPER_TABLE1,
    PAPER_TABLE2,
    RUNS,
    SENSITIVITY,
    RunSpec,
    _write_record,
    run_one,
)
from .tables import (
    TABLE_COLUMNS,
    _extra,
    _iae_table,
    _noise_scale,
    _reductions,
    _sensitivity,
    fmt,
    md_table,
    write_table,
)
from .tuned import tuned_table

PAPER_TIME_STEP = 0.001  # [s], docs/design.md §3


# --------------------------------------------------------------------------- main
def _paper_figures(records: dict, results: dict, runs, out: Path) -> list[Path]:
    """Figs. 2-11 and the all-controllers figure of the kept Results (paper, noise and
    classical groups, by run name)."""

    def pick(group_names):
        return {records[n]["label"]: results[n] for n in group_names if n in results}

    nominal = pick(["proposed", "l-orl", "b-orl"])
    noisy = pick(["proposed+noise", "l-orl+noise", "b-orl+noise"])
    figs = paper_figures(nominal, noisy, out)
    everyone = pick([spec.name for spec in runs if spec.group in ("paper", "classical")])
    if everyone:
        figs.append(
            save(
                comprehensive_error_figure(
                    everyone, title="All controllers: comprehensive tracking error z (no noise)"
                ),
                out / "extra_all_controllers_z.png",
            )
        )
    return figs


def _load_controllers(runs) -> None:
    """Import the controller class of every run here. The figures' colours are those of the
    classes this process has loaded (:data:`auvtrack.plots.style.COLORS`); with the runs in
    worker processes, nothing else would load them."""
    for kind in dict.fromkeys(spec.controller for spec in runs):
        try:
            CONTROLLERS.get(kind)
        except Exception:  # noqa: BLE001, S110 - the run itself records why it cannot run
            pass


def _progress(enabled: bool, total: int):
    if not enabled:
        return None
    from rich.progress import (  # deferred: only when a progress bar is asked for
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    return Progress(
        TextColumn("[bold]reproduce[/] {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
    )


def reproduce(
    out: Path,
    *,
    duration: float = 90.0,
    progress: bool = True,
    seed: int = 0,
    runs: Sequence[RunSpec] = RUNS,
    tuned_trials: int | None = None,
    workers: int | None = None,
) -> dict:
    """Run the paper's experiment and write tables, figures and a report into ``out``.

    Parameters
    ----------
    out : Path
        Output folder (created). Receives ``table1``, ``table2``, ``reductions``,
        ``table_extra``, ``ablation``, ``sensitivity``, ``noise_scale``, ``noise_bandwidth``,
        ``inertia_sweep`` (``.csv`` and ``.md``), ``fig02_*.png`` ... ``fig11_*.png``,
        ``fig07b_aux_system.png``, ``sensitivity_initial_inertia.png``, ``report.md``,
        ``report.html`` and ``runs/<name>.json``.
    duration : float
        Simulated time of each run [s]; the paper's is 90 s.
    progress : bool
        Show a progress bar over the runs.
    seed : int
        Seed of every run (the sensor noise of Remark 6).
    runs : sequence of RunSpec
        The runs; default :data:`RUNS`, the whole experiment.
    tuned_trials : int, optional
        Also tune every controller with this many trials and add the "tuned equally"
        table beside Table 1 (:mod:`auvtrack.experiments.tuned`).
    workers : int, optional
        Worker processes of the runs (:class:`~.pool.RunPool`: the runs are independent,
        each record is written as its run finishes) and of the tuning. Default: the runs
        one after another in this process, the tuning on all CPUs. The workers are
        spawned and import the caller's main module, so a script that asks for more than
        one needs ``if __name__ == "__main__":``; ``auvtrack reproduce`` uses all CPUs.

    Returns
    -------
    dict
        ``table1``, ``table2``, ``reductions``, ``table_extra``, ``ablation``,
        ``sensitivity``, ``noise_scale``, ``noise_bandwidth``, ``inertia_sweep`` (lists of row
        dicts), ``runs`` (run records by name), ``findings`` (statements), ``reading``
        (:func:`.reading.analyse`), ``files`` (every path written: tables, figures, report,
        run records) and ``elapsed_s``.
    """
    duration = scalar("duration", duration, positive=True)
    steps("duration", duration, PAPER_TIME_STEP, step_name="the paper's time step")
    start = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with FolderLock(out, field="out", what="auvtrack reproduce"):  # one writer at a time
        return _reproduce(
            out,
            duration=duration,
            progress=progress,
            seed=seed,
            runs=runs,
            start=start,
            tuned_trials=tuned_trials,
            workers=workers,
        )


_FIGURE_GROUPS = ("paper", "noise", "classical")
"""The groups whose Results the paper's figures draw."""


def _reproduce(
    out: Path,
    *,
    duration: float,
    progress: bool,
    seed: int,
    runs,
    start: float,
    tuned_trials: int | None,
    workers: int | None,
):
    t0 = IAE_T0 if duration > IAE_T0 + 1.0 else 0.0
    runs = tuple(runs)
    keep = [spec.group in _FIGURE_GROUPS or reading.keeps(spec) for spec in runs]
    # the paper's figures are drawn here as soon as their runs are in, while the workers
    # run the rest
    awaited = {i for i, spec in enumerate(runs) if spec.group in _FIGURE_GROUPS}
    got: dict = {}
    record_files: list = [None] * len(runs)
    _load_controllers(runs)
    figs: list[Path] | None = None
    bar = _progress(progress, len(runs))
    task = None
    if bar is not None:
        bar.start()
        task = bar.add_task("", total=len(runs))

    def on_done(i: int, rec: dict) -> None:
        # as each run finishes (a thread of the pool's): its record on disk, the bar on
        record_files[i] = _write_record(out, rec)
        if bar is not None:
            bar.update(task, description=rec["name"], advance=1)

    def arrived() -> tuple[dict, dict]:
        recs = {runs[i].name: got[i][0] for i in sorted(got)}
        res = {runs[i].name: got[i][1] for i in sorted(got) if runs[i].group in _FIGURE_GROUPS}
        return recs, {k: v for k, v in res.items() if v is not None}

    # one worker unless asked: a spawned worker re-imports the caller's main module, which
    # breaks the pool from a script without a main guard (the CLI asks for all CPUs)
    with RunPool(workers or 1, duration=duration, seed=seed, t0=t0) as pool:

        def run_extra(spec):
            # a run the closer reading asks for counts on the bar like the others: the bar
            # ends at the number of runs the report says finished
            if bar is not None:
                bar.update(task, total=bar.tasks[0].total + 1, description=spec.name)
            rec, res = pool.one(spec)
            record_files.append(_write_record(out, rec))
            if bar is not None:
                bar.advance(task)
            return rec, res

        try:
            for i, rec, res in pool.finished(runs, keep, on_done):
                got[i] = (rec, res)
                awaited.discard(i)
                if figs is None and not awaited:
                    figs = _paper_figures(*arrived(), runs, out)
            records, results = arrived()
            kept = {
                runs[i].name: got[i][1]
                for i in sorted(got)
                if got[i][1] is not None and reading.keeps(runs[i])
            }
            got.clear()
            if figs is None:
                figs = _paper_figures(records, results, runs, out)
            results.clear()
            rd = reading.analyse(records, kept, runs=runs, run_extra=run_extra, out=out)
        finally:
            if bar is not None:
                bar.stop()
    kept.clear()
    sim_time = time.perf_counter() - start

    tables = {
        "table1": _iae_table(
            records,
            [
                ("proposed", "proposed"),
                ("l-orl", "l-orl"),
                ("b-orl", "b-orl"),
                ("proposed-matched", None),
            ],
            PAPER_TABLE1,
        ),
        "table2": _iae_table(
            records,
            [("proposed+noise", "proposed"), ("l-orl+noise", "l-orl"), ("b-orl+noise", "b-orl")],
            PAPER_TABLE2,
        ),
    }
    tables["ablation"] = _iae_table(records, [(n, None) for n in ABLATION_ROWS], {})
    tables["sensitivity"] = _sensitivity(records, runs)
    tables["noise_scale"] = _noise_scale(records)
    tables["reductions"] = _reductions(tables["table1"])
    tables["table_extra"] = _extra(records, runs)
    tables.update(rd["tables"])
    columns = {
        **TABLE_COLUMNS,
        "noise_bandwidth": reading.NOISE_BANDWIDTH_COLUMNS,
        "inertia_sweep": reading.INERTIA_COLUMNS,
    }
    md = {name: write_table(out, name, tables[name], cols) for name, cols in columns.items()}

    figs = [*figs, *rd["figures"]]
    if tuned_trials:
        tables["tuned"], md["tuned"] = tuned_table(
            out, duration=duration, seed=seed, trials=tuned_trials, workers=workers
        )
    stated = findings(tables, records) + reading.findings_of(rd)
    timing = {"simulation_s": sim_time, "total_s": None, "t0": t0}
    files = write_report(
        out,
        tables=tables,
        markdown_tables=md,
        records=records,
        findings=stated,
        figures=figs,
        timing=timing,
        duration=duration,
        seed=seed,
        start=start,
        runs=runs,
        reading=rd,
    )
    elapsed = time.perf_counter() - start
    # every table is written as .csv and .md (write_table), the tuned one as table_tuned
    table_files = [
        out / f"{'table_tuned' if name == 'tuned' else name}{suffix}"
        for name in md
        for suffix in (".csv", ".md")
    ]
    return {
        **tables,
        "runs": records,
        "findings": stated,
        "reading": rd,
        "files": [*table_files, *figs, *files, *dict.fromkeys(record_files)],
        "elapsed_s": elapsed,
    }


# the experiment's parts, re-exported so one import reaches them
__all__ = [
    "reproduce",
    "RUNS",
    "RunSpec",
    "PAPER_TABLE1",
    "PAPER_TABLE2",
    "PAPER_REDUCTIONS",
    "PAPER_CONTROLLERS",
    "CHANNELS",
    "LABELS",
    "ABLATION_ROWS",
    "SENSITIVITY",
    "findings",
    "run_one",
    "IAE_T0",
    "fmt",
    "md_table",
    "write_table",
    "_reductions",
    "_iae_table",
]
