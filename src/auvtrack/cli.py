"""The ``auvtrack`` command: run one scenario, sweep many, check the design conditions,
reproduce the paper.

Exit status: 0 success; 1 a run diverged, a condition failed or the workers
died; 2 bad input (config error, missing file, bad flag) or an output that
cannot be written (a full disk, an unusable or locked ``--out``), reported as
one line on stderr without a traceback; 130 / 143 interrupted by SIGINT /
SIGTERM (a sweep says what finished and how to resume).

Every command that writes into ``--out`` locks the folder first
(:class:`auvtrack.io.FolderLock`): a second ``run``, ``sweep`` or ``reproduce``
into the same folder is refused at once with exit 2, rather than waiting and
then overwriting the first one's results.
"""

from __future__ import annotations

import contextlib
import dataclasses
import gc
import inspect
import math
import os
import sys
import tempfile
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich.console import Console
from rich.markup import escape

from ._version import __version__
from ._workers import Interrupted, terminate_on_signals

if TYPE_CHECKING:
    from rich.console import JustifyMethod
    from rich.progress import Progress, TaskID
    from rich.table import Table

# `auvtrack --help` answers from typer, rich and this file alone (issue 20 item 3): every
# module of the package that imports numpy, numba, scipy or pydantic is imported inside the
# command that needs it, with a `# deferred:` comment.


def _config_error() -> type[Exception]:
    """:class:`auvtrack.ConfigError`, imported when a command raises or catches it."""
    from ._validation import ConfigError  # deferred: numpy, not for --help

    return ConfigError


def _bad_input(message: str) -> Exception:
    """A :class:`auvtrack.ConfigError` to raise: bad input, one line on stderr, exit 2."""
    return _config_error()(message)


def _table(*args, **kwargs) -> Table:
    """A rich Table (rich.table is imported by a command that prints one)."""
    from rich.table import Table  # deferred: a table only in a command's output

    return Table(*args, **kwargs)


__all__ = ["app", "main"]


def _cli_error_types() -> tuple:
    """Typer's usage-error base: its vendored click (typer >= 0.2x) and/or click itself."""
    # typer re-exports click's BadParameter in every supported release, whether it vendors
    # click (typer._click, with no public TyperException before 0.29) or uses click itself:
    # its ClickException base is the class every usage error derives from
    types: list[type[Exception]] = [
        next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")
    ]
    if hasattr(typer, "TyperException"):
        types.append(typer.TyperException)
    try:
        import click  # deferred: optional, a typer may vendor its own
    except ImportError:
        pass
    else:
        types.append(click.ClickException)
    return tuple(types)


def _abort_types() -> tuple:
    types: list[type[BaseException]] = [typer.Abort]
    try:
        import click  # deferred: optional, a typer may vendor its own
    except ImportError:
        pass
    else:
        types.append(click.exceptions.Abort)
    return tuple(types)


HELP = """Simulate trajectory-tracking controllers of an AUV (Li, Wang and Ma 2023).

Without a config file every command uses the paper scenario of Section 4.
Write a config starting from examples/paper.toml; every key is optional.
"""

app = typer.Typer(
    name="auvtrack",
    help=HELP,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts print as written: "[campaign]" is a TOML table, not markup
)

stdout = Console(highlight=False)
stderr = Console(stderr=True, highlight=False)

CONFIG_HELP = (
    "TOML config file (see examples/paper.toml). Omit it for the paper scenario of Section 4."
)


def _version(value: bool):
    if value:
        typer.echo(f"auvtrack {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
):
    """Simulate trajectory-tracking controllers of an AUV."""


def _load(config: Path | None):
    from .config import default_config, load_config  # deferred: pydantic, not for --help

    return default_config() if config is None else load_config(config)


def _out_path(text: str, field: str = "--out") -> Path:
    """The --out text as a path; an empty one is refused (it would mean the current folder)."""
    if not text.strip():
        raise _bad_input(f"{field}: empty path; give a folder, e.g. {field} results/run")
    if "\0" in text:
        raise _bad_input(f"{field}: the path contains a NUL character")
    return Path(text)


def _prepare_out(text: str, what: str, *, lock: bool = True) -> tuple[Path, object]:
    """Create the --out folder, check it can be written and lock it for this command.

    Returns the folder and the held lock (released when the process ends, or by the caller);
    ``lock=False`` for a folder that several processes share on purpose (a tuning study).
    """
    out = _out_path(text)
    try:
        if out.exists() and not out.is_dir():
            raise _bad_input(f"--out: {out} exists and is not a directory")
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _bad_input(f"--out: cannot create {out} ({exc.strerror})") from None
    try:  # os.access says yes to root and on special file systems: try for real
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise _bad_input(f"--out: cannot write into {out} ({exc.strerror})") from None
    if not lock:
        return out, None
    from .io import FolderLock  # deferred: numpy, not for --help

    return out, FolderLock(out, field="--out", what=what).acquire()


def _start_bar(console: Console, counter, *, eta_label: bool = False) -> Progress:
    """A started, transient rich progress bar on ``console``: description, bar, ``counter``
    (a column: percentage or m/n), elapsed time, ("ETA") remaining time."""
    from rich.progress import (  # deferred: a bar is drawn only on a long run
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        counter,
        TimeElapsedColumn(),
        *([TextColumn("ETA")] if eta_label else []),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    )
    bar.start()
    return bar


class _DelayedProgress:
    """A rich progress bar that appears only once the run has taken ``delay`` seconds, and only
    on a terminal."""

    def __init__(self, label: str, delay: float = 1.0, console: Console = stderr):
        self.label, self.delay, self.console = label, delay, console
        self.start = time.perf_counter()
        self.bar: Progress | None = None
        self.task: TaskID | None = None

    def __call__(self, fraction: float) -> None:
        if self.bar is None:
            if (
                time.perf_counter() - self.start < self.delay
                or fraction >= 1.0
                or not self.console.is_terminal
            ):  # a log or a pipe gets no bar
                return
            from rich.progress import TextColumn  # deferred: a bar is drawn only on a long run

            self.bar = _start_bar(self.console, TextColumn("{task.percentage:>3.0f}%"))
            self.task = self.bar.add_task(self.label, total=1.0)
        if self.task is not None:
            self.bar.update(self.task, completed=fraction)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _iae_or_none(res, t0):
    from .metrics import iae  # deferred: numpy, not for --help

    try:
        return iae(res, t0)
    except _config_error():
        return None


# --- options several commands share: one declaration each, the help text per command ----
def _out_option(default: str, help: str) -> Any:
    """``--out/-o DIR``, the output folder of a command (``help``: what it writes there)."""
    return typer.Option(default, "--out", "-o", metavar="DIR", help=help)


def _workers_option(help: str = "Worker processes (default: all CPUs).") -> Any:
    """``--workers/-j N``: worker processes, at least 1; none = all CPUs."""
    return typer.Option(None, "--workers", "-j", min=1, help=help)


def _scheduler_option() -> Any:
    """``--scheduler ADDRESS|local:N``: run the cases on a Dask cluster."""
    return typer.Option(
        None,
        "--scheduler",
        metavar="ADDRESS|local:N",
        help="Run the cases on a Dask cluster: the address of a running `dask scheduler` "
        "(tcp://host:8786), or local:N to start a local cluster of N worker processes. "
        'Needs pip install "auvtrack[dask]".',
    )


def _resume_option(help: str) -> Any:
    """``--resume``: go on from what a command already wrote into ``--out``."""
    return typer.Option(False, "--resume", help=help)


def _samples_option(help: str) -> Any:
    """``--samples N``: overrides a campaign's number of samples, at least 1."""
    return typer.Option(None, "--samples", min=1, help=help)


def _duration_option(help: str) -> Any:
    """``--duration SECONDS``: overrides simulation.duration."""
    return typer.Option(None, "--duration", metavar="SECONDS", help=help)


def _fmt(v: float | None) -> str:
    return "n/a" if v is None or not math.isfinite(v) else f"{v:.4g}"


@app.command()
def run(
    config: Path | None = typer.Argument(
        None, help=CONFIG_HELP, show_default=False, metavar="CONFIG.toml"
    ),
    out: str = _out_option(
        "results/run",
        "Output folder (created): metrics.json, metrics.csv, config.toml, "
        "the time series (--save) and figures.",
    ),
    save: str = typer.Option(
        "npz",
        "--save",
        metavar="npz,mat,parquet,csv",
        help="Formats of the time series, comma-separated, each written as "
        "timeseries.FORMAT: npz (numpy; read back by auvtrack.Result.load_npz), mat "
        "(MATLAB v5), parquet (needs pyarrow: pip install 'auvtrack[campaign]'), csv.",
    ),
    figures: bool = typer.Option(
        True, "--figures/--no-figures", help="Write the PNG figures (auvtrack.plots.run_figures)."
    ),
):
    """Simulate one scenario and write its metrics, time series, resolved config and figures.

    The whole config is validated before any work. A run that diverges still
    writes its results, prints why and exits with status 1. Every file is
    replaced atomically, and --out is locked while the command runs.
    """
    # imported before the drawing process forks, so that it shares these modules (it
    # unpickles a Result); the config (pydantic) comes after: the drawing process imports
    # matplotlib and warms up meanwhile, 0.15 s earlier, and never needs pydantic
    from . import sim  # noqa: F401  # deferred: numba, not for --help

    try:
        with _figure_drawer(figures) as drawer:
            from .config import build_scenario  # deferred: pydantic, not for --help
            from .run_folder import parse_save  # deferred: config and plots (matplotlib)

            formats = parse_save(save, field="--save")  # a missing pyarrow: said before the run
            cfg = _load(config)
            scenario = build_scenario(cfg)
            _run(cfg, scenario, out, formats, figures, drawer)
    except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM: said, and the usual 130 / 143
        # (click would turn it into a silent 130); the drawing processes and their
        # half-written figures are gone (the drawer closed), each file written is whole
        name = getattr(exc, "signal_name", "SIGINT")
        stderr.print(f"auvtrack: interrupted by {name}", markup=False)
        raise typer.Exit(143 if name == "SIGTERM" else 130) from None


def _figure_drawer(figures: bool):
    """The processes that draw the figures while the run simulates and writes its other
    files (:class:`auvtrack.plots.background.FigureDrawer`), forked now, before any thread
    starts; a null context without figures, or where forking is not safe (drawn serially)."""
    from .plots.background import FigureDrawer  # deferred: numpy, not for --help

    drawer = FigureDrawer.start() if figures else None
    return drawer if drawer is not None else contextlib.nullcontext()


def _run(cfg, scenario, out: str, formats, figures: bool, drawer) -> None:
    """The body of ``auvtrack run`` once the config is valid: simulate, write, report."""
    from . import sim as _sim  # deferred: numba, not for --help
    from .plots.background import FigureFailed  # deferred: numpy, not for --help
    from .run_folder import (  # deferred: config and plots (matplotlib)
        run_summary,
        submit_figures,
        write_run,
    )
    from .sim.warmup import is_cached, loop_of  # deferred: numba, not for --help

    folder, _lock = _prepare_out(out, "auvtrack run")
    sim = cfg.simulation
    stdout.print(
        f"[bold]{escape(sim.name)}[/]: {scenario.controller.name} controller, "
        f"{sim.duration:g} s at {sim.time_step:g} s, seed {sim.seed}"
    )

    # a pair's first run after an install or an edit compiles it: say so rather than sit silent
    loop = loop_of(scenario)
    compiling = loop is not None and is_cached(loop) is False
    if compiling:
        stdout.print(
            f"compiling the loop of {scenario.controller.name} for this plant (its first run "
            "after an install or an edit; cached afterwards; `auvtrack warmup` compiles ahead)",
            soft_wrap=True,
        )
    started = time.perf_counter()
    bar = _DelayedProgress(f"simulating {escape(sim.name)}")
    try:
        # looked up per run, not bound at import: a caller may replace auvtrack.sim.simulate
        res = _sim.simulate(
            scenario, progress=bar, chunk_seconds=max(sim.duration / 100.0, sim.time_step)
        )
    finally:
        bar.close()
    if compiling:
        stdout.print(f"compiled and ran in {time.perf_counter() - started:.1f} s")

    if figures:  # drawn from now on, while the summary is computed and the files written
        submit_figures(res, folder, drawer)
    t0 = cfg.metrics.t0
    # auvtrack.plots (matplotlib, a dependency) came with the run folder writer above
    summ = run_summary(res, t0=t0, name=cfg.simulation.name, metrics_section=cfg.metrics)
    # the report's IAE (0.02 s) while the figures are drawn, not after they are done
    late, full = _iae_or_none(res, t0), _iae_or_none(res, 0.0)
    try:
        written = write_run(
            res, folder, config=cfg, figures=figures, save=formats, summary=summ, drawer=drawer
        )
    except FigureFailed as exc:  # every other file is written: say which figure failed, and why
        stderr.print(f"auvtrack: error: {exc}", markup=False, soft_wrap=True)
        raise typer.Exit(1) from None

    table = _table(title="IAE, eq. (48)", title_justify="left")
    table.add_column("channel")
    table.add_column(f"t0 = {t0:g} s", justify="right")
    table.add_column("t0 = 0 s", justify="right")
    for i, name in enumerate(("x [m s]", "y [m s]", "psi [rad s]")):
        table.add_row(
            name, _fmt(None if late is None else late[i]), _fmt(None if full is None else full[i])
        )
    stdout.print(table)
    if late is None:
        stdout.print(
            f"IAE from t0 = {t0:g} s: n/a, the run ends at {res.t[-1]:g} s "
            f"(set [metrics] t0 below the duration)",
            markup=False,
            soft_wrap=True,
        )
    stdout.print(_effort_table(summ))
    stdout.print(_written_line(written, folder), markup=False, soft_wrap=True)
    if res.status != "ok":
        stderr.print(f"[bold red]diverged[/]: {res.message}", soft_wrap=True)
        raise typer.Exit(1)
    stdout.print(f"status: [green]{res.status}[/] (t = {res.t_stop:g} s)")
    # "ok" only says the run finished; the verdict says whether it tracked (exit 0 either
    # way: a finished run is not an error, and scripts read `verdict` in metrics.json)
    said = summ["verdict"]  # under the config's [metrics] thresholds
    if said == "tracked":
        stdout.print("verdict: [green]tracked[/]")
    else:
        stdout.print(f"verdict: [bold yellow]did not track[/]: {escape(said)}", soft_wrap=True)
    raise typer.Exit(0)


def _effort_table(summ: dict):
    """Effort and chattering of a run's metrics row, per channel (docs/metrics.md): the
    saturated fraction, the total variation of the command per second, its peak rate and
    the settling time; the energy and the peak command ratio in the title."""
    table = _table(
        title=f"Effort: energy {_fmt(summ['energy'])} N² s, peak |τ_cmd|/τ_max "
        f"{_fmt(summ['command_peak_ratio'])}",
        title_justify="left",
    )
    for col in ("channel", "saturated", "TV τ_cmd [/s]", "peak dτ/dt [/s]", "settled at [s]"):
        table.add_column(escape(col), justify="left" if col == "channel" else "right")
    for c, unit in (("x", "N"), ("y", "N"), ("psi", "N m")):
        table.add_row(
            escape(f"{c} [{unit}]"),
            _fmt(summ[f"saturated_{c}"]),
            _fmt(summ[f"command_variation_{c}"]),
            _fmt(summ[f"command_rate_peak_{c}"]),
            "never" if math.isnan(summ[f"settling_time_{c}"]) else _fmt(summ[f"settling_time_{c}"]),
        )
    return table


def _written_line(written: list[Path], folder: Path) -> str:
    """``wrote N files to DIR: metrics.json, ..., timeseries.npz, and 10 figures (PNG)``."""
    pngs = [p for p in written if p.suffix == ".png"]
    names = [p.name for p in written if p.suffix != ".png"]
    if pngs:
        names.append(f"{len(pngs)} figure{'s' if len(pngs) != 1 else ''} (PNG)")
    return f"wrote {len(written)} files to {folder}: {', '.join(names)}"


def _fmt_side(values: list[float]) -> str:
    """One number when every channel agrees, else one per channel."""
    if all(v == values[0] for v in values):
        return f"{values[0]:.4g}"
    return ", ".join(f"{v:.4g}" for v in values)


@app.command()
def check(
    config: Path | None = typer.Argument(
        None, help=CONFIG_HELP, show_default=False, metavar="CONFIG.toml"
    ),
):
    """Check that the vehicle actuates what the controller commands, and the proposed
    controller's gains against the paper's stability conditions.

    Every controller: each channel it commands has a limit > 0 (with [thrusters], also
    B of rank 3 for a fully-actuated law); said when one fails or thrusters are given.
    The proposed controller, besides: ESO (Theorem 1): eq. (15) beta1 beta2 > beta3 and
    A(e) of eq. (12) Hurwitz.
    Theorem 2: Lambda > I; K_s > (7 + 2 rho^2 + ||Lambda||_F^2)/2 with
    rho = ||M^-1||_F of the vehicle's nominal inertia; K_chi > 5/2 I; l_a >= l_c^2.
    Exits 0 when every condition holds, 1 otherwise.
    """
    from .conditions import UNCHECKABLE, all_pass  # deferred: numpy, not for --help
    from .config.conditions import check_config  # deferred: pydantic, not for --help

    cfg = _load(config)
    rows = check_config(cfg)
    table = _table(title=f"Design conditions: {escape(cfg.simulation.name)}", title_justify="left")
    columns: tuple[tuple[str, JustifyMethod], ...] = (
        ("condition", "left"),
        ("source", "left"),
        ("lhs", "right"),
        ("", "center"),
        ("rhs", "right"),
        ("result", "center"),
    )
    for col, just in columns:
        table.add_column(col, justify=just, no_wrap=col != "source")
    for r in rows:
        table.add_row(
            r["condition"],
            r["source"],
            _fmt_side(r["lhs"]),
            r["relation"],
            _fmt_side(r["rhs"]),
            "[green]PASS[/]" if r["passed"] else "[red]FAIL[/]",
        )
    stdout.print(table)
    for r in rows:
        if r["note"]:
            stdout.print(f"  {r['id']}: {r['note']}")
    if cfg.controller.kind == "proposed":  # the paper's conditions that need W* or f'
        stdout.print("Not checkable from the gains:")
        for line in UNCHECKABLE:
            stdout.print(f"  {line}")
    failed = [r["id"] for r in rows if not r["passed"]]
    if not rows:
        stdout.print(
            f"the {cfg.controller.kind} controller has no design conditions to check here; "
            f"the vehicle actuates every channel it commands"
        )
        raise typer.Exit(0)
    if all_pass(rows):
        stdout.print(f"all {len(rows)} conditions hold")
        raise typer.Exit(0)
    stdout.print(f"{len(failed)} of {len(rows)} conditions fail: {', '.join(failed)}")
    raise typer.Exit(1)


@app.command()
def warmup(
    config: Path | None = typer.Argument(
        None, help=CONFIG_HELP, show_default=False, metavar="CONFIG.toml"
    ),
    all_controllers: bool = typer.Option(
        False,
        "--all",
        help="Every registered controller on the config's plant, not only its [controller].",
    ),
    batch: bool = typer.Option(
        True,
        "--batch/--no-batch",
        help="Also the batch's serial and parallel copies (sweep, campaign, tune).",
    ),
):
    """Compile ahead of time the loops a config's runs need, so the runs start at once.

    numba compiles a (controller, plant) pair on its first run after an install or an
    edit and caches it on disk; this does that now, one line per compiled copy, and says
    which were already cached.
    """
    from .config import build_scenario, parse_config  # deferred: pydantic, not for --help
    from .config.environment import resolve_files  # deferred: pydantic, not for --help
    from .config.loading import read_toml  # deferred: pydantic, not for --help
    from .controllers import CONTROLLERS  # deferred: numba, not for --help
    from .sim.warmup import COPIES  # deferred: numba, not for --help
    from .sim.warmup import warmup as _warmup  # deferred: numba, not for --help

    if not all_controllers:
        scenarios = [build_scenario(_load(config))]
    else:
        data = {} if config is None else read_toml(config)
        folder = Path.cwd() if config is None else Path(config).resolve().parent
        scenarios = []
        for kind in sorted(CONTROLLERS):
            d = dict(data)
            given = dict(data.get("controller", {}) or {})
            # the config's own controller keeps its options; another kind gets its defaults
            d["controller"] = given if given.get("kind", "proposed") == kind else {"kind": kind}
            scenarios.append(build_scenario(parse_config(resolve_files(d, folder))))
    copies = COPIES if batch else ("simulate",)
    total = time.perf_counter()
    status = stdout.status("")

    def started(controller: str, copy: str, cached: bool | None) -> None:
        verb = "loading" if cached else "compiling"
        status.update(f"{verb} {controller}: {copy}")

    def done(row) -> None:
        said = {True: "cached", False: "compiled", None: "ready"}[row.cached]
        stdout.print(f"{row.controller:>14}  {row.copy:<15} {said:<9} {row.seconds:7.1f} s")

    with status:
        rows = _warmup(scenarios, copies=copies, on_start=started, on_done=done)
    if not rows:
        stdout.print("nothing to compile: the controller steps in Python")
        raise typer.Exit(0)
    compiled = sum(1 for r in rows if r.cached is False)
    stdout.print(
        f"{len(rows)} compiled copies ready ({compiled} compiled now) in "
        f"{time.perf_counter() - total:.1f} s"
    )
    raise typer.Exit(0)


@app.command()
def reproduce(
    out: str = _out_option(
        "results",
        "Output folder (created): the paper's tables, figures and report.",
    ),
    duration: float = typer.Option(
        90.0,
        "--duration",
        metavar="SECONDS",
        help="Simulated time of each run, in seconds; the paper's "
        "is 90 s. Shorter runs are for a quick look.",
    ),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of the sensor noise (Remark 6)."),
    progress: bool = typer.Option(
        True, "--progress/--no-progress", help="Show a progress bar over the runs."
    ),
    tuned: bool = typer.Option(
        False,
        "--tuned",
        help="Also tune every controller with the same budget and add "
        "the 'each controller tuned equally' table beside "
        "Table 1 (studies in DIR/tuned).",
    ),
    tune_trials: int = typer.Option(
        50, "--tune-trials", min=1, help="Trials per controller with --tuned."
    ),
    workers: int | None = _workers_option(
        "Worker processes of the runs and of the tuning (default: all CPUs)."
    ),
):
    """Run the paper's experiment (Section 4) and write Tables 1 and 2, the figures and a report."""
    if not math.isfinite(duration) or duration <= 0:
        raise _bad_input(f"--duration: must be a positive number of seconds, got {duration}")
    from .experiments.paper import PAPER_TIME_STEP  # deferred: matplotlib, not for --help
    from .sim.simulate import check_run_size  # deferred: numba, not for --help

    check_run_size(duration, PAPER_TIME_STEP, field="--duration")  # before the first of 30 runs
    folder, _lock = _prepare_out(out, "auvtrack reproduce")
    from .experiments import reproduce as _reproduce  # deferred: matplotlib, not for --help

    kwargs: dict[str, Any] = {"duration": duration, "progress": progress}
    if "seed" in inspect.signature(_reproduce).parameters:
        kwargs["seed"] = seed
    if "workers" in inspect.signature(_reproduce).parameters:
        kwargs["workers"] = workers if workers is not None else (os.cpu_count() or 1)
    if tuned:
        kwargs.update(tuned_trials=tune_trials)
    report = _reproduce(folder, **kwargs) or {}
    files = report.get("files", [])
    n_records = sum(Path(p).parent.name == "runs" for p in files)
    stdout.print(
        f"wrote {len(files)} files to {folder}: tables, figures and the report, and "
        f"{n_records} run records in runs/"
        if files
        else f"results in {folder}",
        markup=False,
        soft_wrap=True,
    )
    for line in report.get("findings", [])[:10]:
        stdout.print(f"  {line}", markup=False)
    failed = [name for name, rec in report.get("runs", {}).items() if rec["status"] != "ok"]
    if failed:
        stderr.print(
            f"auvtrack: {len(failed)} of {len(report['runs'])} runs did not finish "
            f"ok: {', '.join(failed)} (see report.md)",
            markup=False,
            soft_wrap=True,
        )
        raise typer.Exit(1)


@app.command()
def sweep(
    config: Path | None = typer.Argument(
        None, help=CONFIG_HELP, show_default=False, metavar="CONFIG.toml"
    ),
    set_: list[str] = typer.Option(
        [],
        "--set",
        "-s",
        metavar="SECTION.KEY=V1[,V2...]",
        help="Sweep a config key over values; repeat for a grid "
        "(Cartesian product). Values are TOML: 6, [1,2,3], "
        'true, "l-orl" (quotes optional for words). '
        "Example: --set controller.feedback_gain=4,6,8",
    ),
    seeds: str = typer.Option(
        "0",
        "--seeds",
        metavar="N|N-M|N,M,...",
        help="Seeds per grid point (Monte Carlo over the sensor noise), e.g. 0-99.",
    ),
    out: str = _out_option(
        "results/sweep",
        "Output folder: cases.jsonl and cases.csv, appended as each "
        "case finishes, and summary.csv.",
    ),
    workers: int | None = _workers_option(
        "Threads running the cases, many cases per compiled call (default: all CPUs)."
    ),
    scheduler: str | None = _scheduler_option(),
    resume: bool = _resume_option(
        "Skip cases already in DIR/cases.jsonl (the same sweep: "
        "config, --set and --seeds unchanged)."
    ),
    metric: str = typer.Option(
        "iae_x",
        "--metric",
        help="Metric summarised per grid point in the printed table "
        "and summary.csv (a column of cases.csv).",
    ),
    repair: str | None = typer.Option(
        None,
        "--repair",
        metavar="DIR",
        help="Only clean the log of the sweep in DIR (drop a "
        "torn last line, duplicate rows; rebuild "
        "cases.csv) and exit. --resume does the same "
        "before it runs.",
    ),
):
    """Run a grid of scenarios and/or many seeds in parallel; write one row of metrics per case.

    Each finished case is appended at once to cases.jsonl and cases.csv. On
    SIGINT or SIGTERM the sweep stops its workers, says how many cases
    finished and exits 130 / 143; the same command with --resume finishes it.
    """
    from .config import read_toml  # deferred: pydantic, not for --help
    from .io import write_csv  # deferred: numpy, not for --help
    from .sweep import (  # deferred: the engines of many runs, not for --help
        METRIC_COLUMNS,
        SweepAborted,
        SweepInterrupted,
        grid_from_sets,
        parse_seeds,
        run_sweep,
    )
    from .sweep import repair as repair_log  # deferred: the engines of many runs

    if repair is not None:
        for line in repair_log(_out_path(repair, "--repair")):
            stdout.print(line, markup=False, soft_wrap=True)
        raise typer.Exit(0)
    if metric not in METRIC_COLUMNS:
        raise _bad_input(f"--metric: expected one of {', '.join(METRIC_COLUMNS)}, got {metric!r}")
    base = {} if config is None else read_toml(config)
    grid = grid_from_sets(set_)
    seed_list = parse_seeds(seeds)
    noisy = bool(base.get("sensor_noise", {}).get("enabled")) or any(
        v is True for v in grid.get("sensor_noise.enabled", [])
    )
    if len(seed_list) > 1 and not noisy:
        stderr.print(
            "auvtrack: warning: sensor noise is off, so every seed gives the same run; "
            "add --set sensor_noise.enabled=true or [sensor_noise] enabled = true",
            markup=False,
            soft_wrap=True,
        )
    folder, _lock = _prepare_out(out, "auvtrack sweep")
    bar = _DelayedProgress("sweep", delay=0.0)
    try:
        result = run_sweep(
            base,
            grid=grid,
            seeds=seed_list,
            out=folder,
            workers=workers,
            scheduler=scheduler,
            resume=resume,
            progress=lambda k, n: bar(k / n),
            note=lambda line: stderr.print(f"auvtrack: {line}", markup=False, soft_wrap=True),
        )
    except SweepInterrupted as exc:
        bar.close()
        stderr.print(
            f"auvtrack: {exc}; to finish, run the same command again with --resume",
            markup=False,
            soft_wrap=True,
        )
        raise typer.Exit(143 if exc.signal_name == "SIGTERM" else 130) from None
    except SweepAborted as exc:
        bar.close()
        stderr.print(f"auvtrack: error: {exc}", markup=False, soft_wrap=True)
        raise typer.Exit(1) from None
    finally:
        bar.close()
    summary = result.aggregate(metric)
    write_csv(folder / "summary.csv", summary)
    stdout.print(_sweep_table(summary, metric, len(seed_list)))
    stdout.print(_sweep_effort_table(summary, result.rows))
    stdout.print(
        f"{len(result.rows)} cases, {result.n_diverged} not ok, {result.n_untracked} finished "
        f"but did not track (column verdict); rows in {folder / 'cases.csv'}",
        markup=False,
        soft_wrap=True,
    )
    if result.n_diverged:
        raise typer.Exit(1)


def _sweep_table(summary: list[dict], metric: str, n_seeds: int) -> Table:
    """The sweep's summary as a table that reads at 80 columns: the statistics' headers
    without the metric's prefix (the title names it), headers and cells folded onto more
    lines instead of cut ("control…", "iae_x_me…")."""
    from rich import box  # deferred: a table only in a command's output

    table = _table(
        title=f"{metric} over {n_seeds} seed(s) per grid point: mean, std, min, max "
        f"over the n runs that finished ok",
        title_justify="left",
        box=box.SIMPLE_HEAD,  # no vertical rules: 2 columns more per grid key at 80
        show_edge=False,
        collapse_padding=True,
    )
    prefix = f"{metric}_"
    for col in summary[0]:
        # a grid key on two lines, section over key: "controller." / "feedback_gain"
        head = col[len(prefix) :] if col.startswith(prefix) else col.replace(".", ".\n")
        table.add_column(escape(head), justify="right", overflow="fold")
    for row in summary:
        table.add_row(*(escape(_fmt(v) if isinstance(v, float) else str(v)) for v in row.values()))
    return table


def _sweep_effort_table(summary: list[dict], rows: list[dict]) -> Table:
    """Per grid point the means over the ok cases of IAE from t0 and from 0, energy, peak
    command ratio, chattering and saturation (:data:`auvtrack.metrics.TABLE_COLUMNS`)."""
    from rich import box  # deferred: a table only in a command's output

    from .metrics import TABLE_COLUMNS, reduce  # deferred: numpy, not for --help

    keys = list(summary[0])[: list(summary[0]).index("runs")]  # the grid keys
    table = _table(
        title="means over the ok cases: IAE from t0 and from 0 (x+y+psi), effort, chattering",
        title_justify="left",
        box=box.SIMPLE_HEAD,
        show_edge=False,
        collapse_padding=True,
    )
    for col in [*(k.replace(".", ".\n") for k in keys), *(h for _, h in TABLE_COLUMNS)]:
        table.add_column(escape(col), justify="right", overflow="fold")
    for point in summary:
        ok = [
            {**r, **reduce(r)}
            for r in rows
            if r["status"] == "ok" and all(r.get(k) == point[k] for k in keys)
        ]
        means = []
        for m, _ in TABLE_COLUMNS:
            vals = [float(r[m]) for r in ok if r.get(m) is not None and math.isfinite(r[m])]
            means.append(_fmt(sum(vals) / len(vals) if vals else None))
        table.add_row(*(escape(str(point[k])) for k in keys), *means)
    return table


CAMPAIGN_HELP = (
    "TOML file: a run config plus [campaign] and [uncertainty] (see examples/campaign.toml)."
)


class _CaseProgress:
    """Progress over a known number of cases, with ETA, on stderr."""

    def __init__(self, label: str):
        from rich.progress import MofNCompleteColumn  # deferred: a bar only for a long run

        self.bar = _start_bar(stderr, MofNCompleteColumn(), eta_label=True)
        self.task = self.bar.add_task(label, total=None)

    def __call__(self, done: int, total: int) -> None:
        self.bar.update(self.task, completed=done, total=total)

    def close(self) -> None:
        self.bar.stop()

    def __enter__(self) -> _CaseProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _print_rich_table(title: str, header: list, rows: list) -> None:
    table = _table(title=title, title_justify="left")
    for i, col in enumerate(header):
        table.add_column(col, justify="left" if i == 0 else "right")
    for row in rows:
        table.add_row(*(escape(str(c)) for c in row))
    stdout.print(table)


def _compact(table, keep):
    """The columns ``keep`` of a (header, rows) table."""
    header, rows = table
    return [header[i] for i in keep], [[r[i] for i in keep] for r in rows]


@app.command()
def campaign(
    config: Path = typer.Argument(..., help=CAMPAIGN_HELP, metavar="CONFIG.toml"),
    out: str = _out_option(
        "results/campaign",
        "Output folder: samples.jsonl (appended as each run "
        "finishes), samples.parquet/.csv, summary, paired table, "
        "figures, report.html.",
    ),
    workers: int | None = _workers_option(
        "Threads running the cases, many cases per compiled call (processes for a policy "
        "controller; default: all CPUs)."
    ),
    scheduler: str | None = _scheduler_option(),
    resume: bool = _resume_option(
        "Keep the finished runs of the same campaign in DIR and run the rest."
    ),
    samples: int | None = _samples_option("Override campaign.samples."),
    duration: float | None = _duration_option("Override simulation.duration (a quick look)."),
):
    """Compare controllers over sampled plants and environments, paired, with confidence."""
    from .campaign import parse_campaign, run_campaign  # deferred: pydantic, not for --help
    from .campaign.report import write_outputs  # deferred: matplotlib, not for --help
    from .config import read_toml  # deferred: pydantic, not for --help

    spec = parse_campaign(read_toml(config), samples=samples, duration=duration)
    folder, _lock = _prepare_out(out, "auvtrack campaign")
    n_runs = spec.samples * len(spec.controllers)
    stdout.print(
        f"campaign: {spec.samples} samples x {len(spec.controllers)} controllers = "
        f"{n_runs} runs, seed {spec.seed}, into {folder}",
        markup=False,
    )
    start = time.perf_counter()
    with _CaseProgress("campaign") as bar:
        try:
            result = run_campaign(
                spec,
                folder,
                workers=workers,
                scheduler=scheduler,
                resume=resume,
                progress=bar,
            )
        except KeyboardInterrupt as exc:
            bar.close()
            name = getattr(exc, "signal_name", "SIGINT")
            recorded = (  # RunInterrupted counts the cases; earlier, nothing has run
                str(exc) if hasattr(exc, "finished") else f"interrupted by {name}: no case ran"
            )
            stderr.print(
                f"auvtrack: {recorded}; rerun with --resume to go on",
                markup=False,
                soft_wrap=True,
            )
            raise typer.Exit(143 if name == "SIGTERM" else 130) from None
    if result.resumed:
        stdout.print(
            f"resumed: {result.resumed} runs were already done"
            + (f", {result.dropped} torn or duplicate log lines dropped" if result.dropped else ""),
            markup=False,
        )
    report = write_outputs(
        result,
        folder,
        timing={"wall_s": time.perf_counter() - start},
        title=f"Campaign: {config.stem}",
    )
    if not report["parquet"]:
        stderr.print(
            "auvtrack: samples.parquet skipped (pyarrow is not installed: pip install "
            "'auvtrack[campaign]'); samples.csv has the same rows",
            markup=False,
            soft_wrap=True,
        )
    _print_rich_table(
        "Summary: mean [95 % CI] over the runs that finished",
        *_compact(report["summary_table"], keep=(0, 1, 2, 6, 7)),
    )
    _print_rich_table("IAE from t0 and from 0, effort, chattering", *report["effort_table"])
    ph, pr = report["paired_table"]
    _print_rich_table(
        f"Paired against {spec.reference}: controller - reference",
        ph,
        [r for r in pr if r[1] in ("iae_sum", "iae0_sum")],
    )
    n_failed = sum(r["failed"] for r in report["failures"])
    stdout.print(
        f"{len(result.rows)} runs, {n_failed} failed; wrote {len(report['files'])} "
        f"files to {folder} (open report.html)",
        markup=False,
    )


def _tune_interrupted(exc: KeyboardInterrupt, bar) -> typer.Exit:
    """The exit of an interrupted tune: the bar closed, one line saying what is recorded
    (a study's or campaign's interrupt says it), 143 for SIGTERM, 130 for SIGINT."""
    bar.close()
    name = getattr(exc, "signal_name", "SIGINT")
    said = str(exc)
    said = said if said.startswith("interrupted by") else f"interrupted by {name}"
    stderr.print(f"auvtrack: {said}; rerun with --resume to go on", markup=False, soft_wrap=True)
    return typer.Exit(143 if name == "SIGTERM" else 130)


@app.command()
def tune(
    config: Path = typer.Argument(
        ...,
        help=CAMPAIGN_HELP + " An optional [tune] table sets "
        "the training samples, the objective, the constraints and the budget.",
        metavar="CONFIG.toml",
    ),
    controller: str | None = typer.Option(
        None,
        "--controller",
        "-c",
        metavar="NAME",
        help="Controller to tune (a name in [campaign] controllers or a kind).",
    ),
    all_: bool = typer.Option(
        False,
        "--all",
        help="Tune every registered controller with "
        "the same protocol, then evaluate "
        "each on samples held out from tuning, as a campaign (DIR/evaluation).",
    ),
    trials: int | None = typer.Option(
        None,
        "--trials",
        "-n",
        min=1,
        help="Finished trials each study should hold (default 50 unless --trials-per-dim).",
    ),
    trials_per_dim: int | None = typer.Option(
        None,
        "--trials-per-dim",
        min=1,
        help="Budget per searched option: trials = N x dimensions (tune.trials_per_dimension).",
    ),
    patience: int | None = typer.Option(
        None,
        "--patience",
        min=1,
        help="Stop a study after N finished trials without a better feasible one.",
    ),
    seeds: int | None = typer.Option(
        None,
        "--seeds",
        min=1,
        help="Repeat each study with K sampler seeds (DIR/seed<S>/) and report the spread.",
    ),
    pareto: bool = typer.Option(
        False,
        "--pareto",
        help="Two objectives (IAE, energy): the feasible front in pareto.csv and pareto.png.",
    ),
    out: str = _out_option(
        "results/tune",
        "Output folder: study.db (Optuna SQLite), best.toml, "
        "trials.csv, history.png, importance.png, holdout/.",
    ),
    workers: int | None = _workers_option(),
    resume: bool = _resume_option(
        "Continue the study in DIR (other processes may add trials to it at the same time)."
    ),
    samples: int | None = _samples_option("Training samples per trial (tune.samples)."),
    duration: float | None = _duration_option("Override simulation.duration."),
    eval_samples: int | None = typer.Option(
        None,
        "--eval-samples",
        min=0,
        help="Samples held out for the evaluation (tune.holdout_samples; 0: none with "
        "--controller).",
    ),
):
    """Tune a controller's gains with Optuna (TPE) on fixed training samples, within constraints.

    A trial is infeasible when its peak command, time saturated or chattering exceeds the
    [tune] bounds, a run fails or the controller's stability conditions fail; the best is
    the best feasible trial (exit 1 when none is). The best options are then evaluated
    on held-out samples.
    """
    from .campaign.tune import tune as _tune  # deferred: optuna and pydantic, not for --help
    from .campaign.tune import tune_all  # deferred: optuna and pydantic, not for --help
    from .campaign.tuning.optimiser import no_feasible_message  # deferred: as above
    from .config import read_toml  # deferred: pydantic, not for --help

    data = read_toml(config)
    if all_ == (controller is not None):
        raise _bad_input("tune: give exactly one of --controller NAME or --all")
    if trials is None and trials_per_dim is None:
        per_dim = (data.get("tune", {}) or {}).get("trials_per_dimension")
        trials = None if per_dim is not None else 50
    # the CLI takes no lock here: tune holds the folder lock itself (exclusive while it makes a
    # study, shared by resumes, so several processes may add trials to one study.db)
    folder, _ = _prepare_out(out, "auvtrack tune", lock=False)
    start = time.perf_counter()
    run: dict[str, Any] = {
        "workers": workers,
        "resume": resume,
        "samples": samples,
        "duration": duration,
        "trials_per_dimension": trials_per_dim,
        "patience": patience,
        "seeds": seeds,
        "pareto": pareto,
    }
    if all_:
        with _CaseProgress("tuning") as bar:
            try:
                res = tune_all(
                    data, trials, folder, **run, eval_samples=eval_samples or None, progress=bar
                )
            except KeyboardInterrupt as exc:
                raise _tune_interrupted(exc, bar) from None
        from .campaign.tuning.evaluation import TUNED_HEAD, tuned_cells  # deferred: as above

        _print_rich_table(
            "Each controller tuned within the constraints: budget, best cost and its parts",
            TUNED_HEAD[:-1],
            [tuned_cells(r, res["tuned"][r["controller"]])[:-1] for r in res["rows"]],
        )
        _print_rich_table(
            "Each controller tuned equally, held-out evaluation (mean [95 % CI])",
            *_compact(res["report"]["summary_table"], keep=(0, 1, 2, 6, 7)),
        )
        _print_rich_table(
            "Held-out: IAE from t0 and from 0, effort, chattering",
            *res["report"]["effort_table"],
        )
        stdout.print(
            f"tuned {len(res['tuned'])} controllers in {time.perf_counter() - start:.0f} s; "
            f"evaluation in {folder / 'evaluation'}",
            markup=False,
        )
        return
    assert controller is not None  # exactly one of --controller and --all, checked above
    with _CaseProgress(f"tuning {controller}") as bar:
        try:
            res = _tune(
                data,
                controller,
                trials,
                folder,
                **run,
                progress=bar,
                holdout=eval_samples != 0,
                holdout_samples=eval_samples or None,
            )
        except KeyboardInterrupt as exc:
            raise _tune_interrupted(exc, bar) from None
    b = res["budget"]
    budget = (
        f"budget: {b['trials']} trials for {b['dimensions']} searched options "
        f"({b['per_dimension']:.3g} per dimension, stopped by {b['stopped']}); "
        f"{b['feasible']} feasible"
    )
    if res["best"] is None:
        stdout.print(budget, markup=False)
        stderr.print(f"auvtrack: {no_feasible_message(res, controller)}", markup=False)
        raise typer.Exit(1)
    _print_rich_table(
        f"Best feasible of {b['trials']} trials: cost {res['best_value']:.5g} (tracking "
        f"{res['parts']['tracking']:.5g}, effort {res['parts']['effort']:.5g})",
        ["option", "value"],
        [[k, f"{v:.5g}" if isinstance(v, float) else v] for k, v in res["best"].items()],
    )
    stdout.print(budget, markup=False)
    if "seeds" in res:
        sp = res["seeds"]
        stdout.print(
            f"best value over {len(sp['rows'])} seeds: median {sp['median']:.5g}, min "
            f"{sp['min']:.5g}, max {sp['max']:.5g} ({sp['feasible']} with a feasible trial)",
            markup=False,
        )
    if "holdout" in res:
        _print_rich_table(
            "In-sample against held out",
            ["samples", "n", "cost", "IAE sum (t0)", "IAE sum (0)", "failed", "diverged"],
            [
                [
                    r["set"],
                    str(r["samples"]),
                    f"{r['cost']:.4g}",
                    f"{r['tracking']:.4g}",
                    f"{r['iae0_sum']:.4g}",
                    str(r["failed"]),
                    str(r["diverged"]),
                ]
                for r in res["holdout"]["rows"]
            ],
        )
    stdout.print(
        f"{time.perf_counter() - start:.1f} s; wrote {len(res['files'])} files to "
        f"{folder} (best.toml runs with auvtrack run / campaign)",
        markup=False,
    )


@app.command()
def bench(
    quick: bool = typer.Option(
        False,
        "--quick",
        help="A small version: 1 trial per searched option x 2 seeds on 2 training samples, "
        "3 samples (held out) of 20 s per scenario, the paper AUV only (full: 5 x 3 seeds, "
        "4 training samples, 20 held out of 90 s, both vehicles).",
    ),
    trials_per_dim: int | None = typer.Option(
        None,
        "--trials-per-dim",
        min=1,
        metavar="N",
        help="Tuning budget per searched option: each study runs N x its options trials "
        "(default: the size's, 5 full, 1 quick).",
    ),
    seeds: int | None = typer.Option(
        None,
        "--seeds",
        min=1,
        metavar="K",
        help="Studies per controller and vehicle, one per sampler seed; the best is scored "
        "and the spread reported (default: the size's, 3 full, 2 quick).",
    ),
    out: str = _out_option(
        "results/bench",
        "Bench folder: results.parquet (one row per suite version, vehicle, scenario, "
        "controller, sample), leaderboard.csv/.md, overall.csv, heatmap.png, report.html.",
    ),
    controllers: str | None = typer.Option(
        None,
        "--controllers",
        metavar="A,B",
        help="Registered controllers, separated by commas (default: every one, plugins included).",
    ),
    resume: bool = _resume_option(
        "Keep the rows, tuned options and studies in DIR and run only the missing rows "
        "(adding a controller runs only its rows; a killed bench goes on)."
    ),
    workers: int | None = _workers_option(
        "Threads running the cases, many cases per compiled call (default: all CPUs)."
    ),
):
    """Run the standard benchmark suite: tune every controller, score it on samples held
    out from tuning in every scenario, and write the leaderboard, a heat map and a report."""
    from .bench import FULL, QUICK, run_bench  # deferred: optuna and pydantic, not for --help
    from .bench.report import write_report  # deferred: matplotlib, not for --help

    names = None
    if controllers is not None:
        names = [c.strip() for c in controllers.split(",") if c.strip()]
        if not names:
            raise _bad_input("--controllers: expected a comma-separated list of names")
    folder, _ = _prepare_out(out, "auvtrack bench", lock=False)  # run_bench locks it
    size = QUICK if quick else FULL
    if trials_per_dim is not None or seeds is not None:
        size = dataclasses.replace(
            size,
            trials_per_dimension=trials_per_dim or size.trials_per_dimension,
            trials=None if trials_per_dim else size.trials,
            seeds=seeds or size.seeds,
        )

    def say(line: str) -> None:
        stdout.print(f"bench: {line}", markup=False)

    try:
        result = run_bench(
            folder, size=size, controllers=names, resume=resume, workers=workers, progress=say
        )
    except KeyboardInterrupt as exc:
        name = getattr(exc, "signal_name", "SIGINT")
        stderr.print(
            f"auvtrack: interrupted by {name}: every finished run is recorded in {folder}; "
            "rerun with --resume to go on",
            markup=False,
            soft_wrap=True,
        )
        raise typer.Exit(143 if name == "SIGTERM" else 130) from None
    report = write_report(result)
    _print_rich_table("Overall: median rank over the scenarios", *report["overall_table"])
    for name, why in result.left_out.items():
        stdout.print(f"left out: {name} ({why})", markup=False)
    for vehicle, per in result.tuned.items():
        # a controller the tuner found no feasible point for is scored with its defaults: said
        untuned = [k for k, t in per.items() if t.get("tuning", "tuned") != "tuned"]
        if untuned:
            stdout.print(
                f"{vehicle}: no trial inside the tuner's constraints for {', '.join(untuned)}: "
                "scored with their default options (report: Tuned options)",
                markup=False,
                soft_wrap=True,
            )
    done = len(
        {tuple(r[k] for k in ("vehicle", "scenario", "controller", "sample")) for r in result.rows}
    )
    status = "ok" if result.complete else "incomplete"
    stdout.print(
        f"{status}: {done} of {len(result.wanted)} rows ({result.ran} run now) in "
        f"{result.wall_s:.0f} s; wrote {len(report['files'])} files to {folder} "
        "(open report.html)",
        markup=False,
    )
    if not result.complete:
        raise typer.Exit(1)


@app.command("export-policy")
def export_policy(
    model: Path = typer.Argument(
        ..., help="A stable-baselines3 model (.zip).", show_default=False, metavar="MODEL.zip"
    ),
    out: Path = typer.Option(
        ..., "--out", "-o", metavar="FILE", help="The policy file to write (.npz)."
    ),
    vecnormalize: Path | None = typer.Option(
        None,
        "--vecnormalize",
        metavar="STATS.pkl",
        help="VecNormalize statistics saved with the model (a pickle: only files you trust).",
    ),
    algorithm: str = typer.Option(
        "auto", "--algorithm", help="ppo, a2c, sac, td3, or auto: read from the model."
    ),
    control_period: float = typer.Option(
        0.05,
        "--control-period",
        metavar="S",
        help="The environment's control_period the model was trained at [s]; the "
        "controller's default sample_time.",
    ),
    tau_max: str = typer.Option(
        "80,80,5",
        "--tau-max",
        metavar="X,Y,N",
        help="The environment's action scale [N, N, N m]: tau_cmd = a tau_max.",
    ),
):
    """Write a trained policy's network as the mlp controller's policy file.

    The deterministic actor (PPO, A2C, SAC or TD3, an MLP on the 12-entry observation of
    auvtrack/Tracking-v0), the observation normalisation, the action scale and the control
    period go into one .npz; [controller] kind = "mlp", policy_file = "FILE" runs it in the
    compiled loop (run, sweep, campaign, tune). Needs the rl extra (stable-baselines3).
    """
    from .controllers.mlp_export import export_policy as _export  # deferred: numpy, torch

    try:
        scale = [float(v) for v in tau_max.split(",")]
    except ValueError:
        scale = []
    if len(scale) != 3:
        raise _bad_input(f"--tau-max: expected three numbers X,Y,N, got {tau_max!r}")
    if not math.isfinite(control_period) or control_period <= 0:
        raise _bad_input(f"--control-period: must be a positive number, got {control_period}")
    net = _export(
        model,
        out,
        vecnormalize=vecnormalize,
        algorithm=algorithm,
        control_period=control_period,
        tau_max=scale,
    )
    sizes = " -> ".join(str(w.shape[1]) for w in net.weights) + " -> 3"
    norm = "VecNormalize statistics" if vecnormalize is not None else "no normalisation"
    stdout.print(
        f"wrote {out}: {sizes} ({net.activation}, output {net.output_activation}), {norm}, "
        f"control period {net.control_period:g} s, tau_max {net.tau_max.tolist()}",
        markup=False,
        soft_wrap=True,
    )


# click cuts a command's line in the list of commands to the terminal's width ("write one...");
# a short help given in full is wrapped instead: the first paragraph of each docstring
for _info in app.registered_commands:
    if _info.short_help is None and _info.callback is not None:
        _info.short_help = " ".join(
            inspect.cleandoc(_info.callback.__doc__ or "").split("\n\n")[0].split()
        )


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line on stderr, ``auvtrack: warning: <key>: ...``, not Python's
    ``file:line: Category: ...`` (a config's warnings name the key, not a source line)."""
    kind = "" if issubclass(category, UserWarning) else f"{category.__name__}: "
    stderr.print(f"auvtrack: warning: {kind}{message}", markup=False, soft_wrap=True)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``auvtrack`` script; returns (and exits with) the status."""
    try:
        with terminate_on_signals(), warnings.catch_warnings():
            # SIGTERM unwinds like Ctrl-C (temporary files removed); warnings as one line
            warnings.showwarning = _show_warning
            rv = app(args=argv, prog_name="auvtrack", standalone_mode=False)
        code = rv if isinstance(rv, int) else 0
    except _config_error() as exc:
        stderr.print(f"auvtrack: error: {exc}", markup=False, soft_wrap=True)
        code = 2
    except _cli_error_types() as exc:
        ctx = getattr(exc, "ctx", None)
        if type(exc).__name__ == "NoArgsIsHelpError" and ctx is not None:
            stdout.print(ctx.get_help(), markup=False, highlight=False)
            code = 0
        else:
            cmd = ctx.command_path if ctx is not None else "auvtrack"
            code = getattr(exc, "exit_code", 2)
            hint = f" (see '{cmd} --help')" if code == 2 else ""
            stderr.print(
                f"{cmd}: error: {exc.format_message()}{hint}", markup=False, soft_wrap=True
            )
    except _abort_types() as exc:
        cause = exc.__cause__
        if isinstance(cause, EOFError):  # click maps EOFError to Abort: it is not Ctrl-C
            stderr.print(
                f"auvtrack: error: unexpected end of data ({cause})", markup=False, soft_wrap=True
            )
            code = 1
        elif isinstance(cause, Interrupted) and cause.signal_name == "SIGTERM":
            stderr.print("auvtrack: interrupted by SIGTERM", markup=False)
            code = 143
        else:
            stderr.print("auvtrack: aborted", markup=False)
            code = 130
    except (Interrupted, KeyboardInterrupt) as exc:  # outside click's own handling
        name = getattr(exc, "signal_name", "SIGINT")
        stderr.print(f"auvtrack: interrupted by {name}", markup=False)
        code = 143 if name == "SIGTERM" else 130
    except MemoryError:
        stderr.print(
            "auvtrack: error: out of memory; shorten the run or raise simulation.record_every",
            markup=False,
        )
        code = 2
    except OSError as exc:  # a full disk, a vanished folder, a name too long: one line
        where = f"{exc.filename}: " if exc.filename else ""
        stderr.print(
            f"auvtrack: error: cannot write or read {where}{exc.strerror or exc}",
            markup=False,
            soft_wrap=True,
        )
        code = 2
    if argv is None:
        # the process ends here: the objects it made (numba's, the run's) are left to the OS
        # instead of being traversed by the interpreter's last collections (0.35 s of a run)
        gc.freeze()
        sys.exit(code)
    return code


if __name__ == "__main__":  # pragma: no cover
    main()
