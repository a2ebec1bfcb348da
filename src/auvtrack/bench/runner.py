"""The protocol: every controller tuned per vehicle, then scored on held-out samples.

For each vehicle of the suite and each controller:

1. **Tune** with the project's tuner (:func:`auvtrack.campaign.tune.tune`, Optuna TPE,
   trial 0 = the defaults) on :func:`~.suite.training_config`: the paper path with
   +-20 % mass and damping error and the initial-state spread, ``size.train_samples``
   samples of the tuner's training stream. The study is ``DIR/tune/VEHICLE/CONTROLLER``;
   its best options go to ``DIR/tuned.json`` with the measured compute cost per control
   step (:mod:`.cost`).
2. **Score** on every scenario: one campaign per (vehicle, scenario, controller) with the
   tuned options, ``size.eval_samples`` samples of the evaluation stream (disjoint from
   every training sample, :mod:`auvtrack.campaign.draws`). Each campaign logs its runs in
   ``DIR/cases/VEHICLE/SCENARIO/CONTROLLER`` as they finish; its rows then join
   ``DIR/results.parquet`` (:mod:`.store`).

Sample i of a scenario is the same draw for every controller (paired). ``resume=True``
keeps every row, tuned option set and study already in ``DIR``: only missing rows run, a
controller whose rows are all there is not tuned again, and a killed bench picks up the
campaign or study it was in.

A row's ``suite_version`` is its vehicle's (:attr:`~.suite.BenchVehicle.version`, the suite
version in which that vehicle's half last changed). Resuming a folder of an older suite of
the same size keeps the halves that did not change; a changed half is run again from
scratch: its tuned options, studies and case logs move to ``DIR/superseded/VERSION/``
(kept, not deleted), and its old rows stay in the table under their old version, outside
every leaderboard (:func:`resume_plan`).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .._validation import ConfigError
from ..campaign import Engine, parse_campaign, run_campaign
from ..campaign.tune import tune
from ..campaign.tuning.seeds import seed_spread
from ..controllers import CONTROLLERS
from ..io import FolderLock, write_text
from .cost import step_cost_us
from .store import read_results, row_key, write_results
from .suite import SUITE_VERSION, VEHICLES, loop_available, scenario_config, scenarios
from .suite import training_config as _training

__all__ = [
    "BenchSize",
    "FULL",
    "QUICK",
    "BenchResult",
    "run_bench",
    "SCENARIOS_ENV",
    "TUNED_NAME",
    "DEFINITION_NAME",
    "resume_plan",
]

TUNED_NAME = "tuned.json"
DEFINITION_NAME = "bench.json"
SCENARIOS_ENV = "AUVTRACK_BENCH_SCENARIOS"
"""Environment variable: a comma-separated subset of the suite's scenarios (a slice for
tests and quick looks; a sliced bench is labelled so in its report)."""


@dataclass(frozen=True)
class BenchSize:
    """How large a bench is: tuning budget and seeds, samples, run length, vehicles.

    Parameters
    ----------
    name : str
        Its name ("full", "quick"), in the report.
    train_samples : int
        Training samples per trial (the tuner's training stream).
    eval_samples : int
        Held-out samples per scenario (the evaluation stream).
    duration : float
        Simulated time of every run of the paper AUV [s]; a vehicle's runs last T times it
        (:attr:`~.suite.BenchVehicle.time_scale`: 2 x 90 s on CyberShip II in :data:`FULL`).
    trials_per_dimension : int, optional
        The tuning budget per searched option: a controller with d searched options gets
        ``trials_per_dimension`` x d finished trials per study, so that a 19-dimensional
        space (proposed) gets as much search per dimension as a 2-dimensional one
        (backstepping) (issue 16 §3, ``auvtrack tune --trials-per-dim``).
    seeds : int
        Studies per (vehicle, controller), one per sampler seed ``seed .. seed + seeds - 1``
        on the same training samples; the best of their best feasible trials is scored, and
        the spread of their best values is reported (``auvtrack tune --seeds``).
    trials : int, optional
        A fixed number of trials per study instead of ``trials_per_dimension`` (one of the
        two is given).
    vehicles : tuple of str
        The suite's vehicles this bench runs.
    seed : int
        Root of the draws and first sampler seed.
    """

    name: str
    train_samples: int
    eval_samples: int
    duration: float
    trials_per_dimension: int | None = None
    seeds: int = 1
    trials: int | None = None
    vehicles: tuple = tuple(VEHICLES)
    seed: int = 0

    def __post_init__(self):
        if (self.trials_per_dimension is None) == (self.trials is None):
            raise ConfigError(
                "bench size: give either trials_per_dimension (--trials-per-dim) or trials, "
                f"not {'both' if self.trials is not None else 'neither'}"
            )
        for name, flag in (
            ("trials_per_dimension", "--trials-per-dim"),
            ("seeds", "--seeds"),
            ("trials", "trials"),
        ):
            v = getattr(self, name)
            if v is None:
                continue
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ConfigError(f"{flag}: expected a positive integer, got {v!r}")
        unknown = [v for v in self.vehicles if v not in VEHICLES]
        if unknown or not self.vehicles:
            # the suite's vehicles only: each has its paths scaled to what it can fly
            raise ConfigError(
                f"bench size: vehicles: expected some of {list(VEHICLES)}, got "
                f"{list(self.vehicles)}"
            )

    def describe(self) -> str:
        """The budget in words, for the command's output and the report."""
        per = (
            f"{self.trials_per_dimension} trial(s) per searched option"
            if self.trials_per_dimension is not None
            else f"{self.trials} trials"
        )
        return f"{per} x {self.seeds} sampler seed(s)"


FULL = BenchSize(
    "full", train_samples=4, eval_samples=20, duration=90.0, trials_per_dimension=5, seeds=3
)
"""The full suite: per (vehicle, controller) 3 studies (sampler seeds 0, 1, 2) of 5 trials
per searched option (proposed 19 options: 95 trials a study; backstepping 2: 10) on 4
training samples, 20 held-out samples per scenario, the paper's 90 s."""

QUICK = BenchSize(
    "quick",
    train_samples=2,
    eval_samples=3,
    duration=20.0,
    trials_per_dimension=1,
    seeds=2,
    vehicles=("paper",),
)
"""A small version for a first look: 2 studies (seeds 0, 1) of 1 trial per searched option
on 2 training samples, 3 held-out samples of 20 s per scenario, the paper AUV only."""


@dataclass
class BenchResult:
    """What a bench run did: every row of its key set, what ran, what was left out."""

    out: Path
    size: BenchSize
    rows: list = field(default_factory=list)
    wanted: list = field(default_factory=list)
    ran: int = 0
    tuned: dict = field(default_factory=dict)
    left_out: dict = field(default_factory=dict)
    controllers: list = field(default_factory=list)
    scenarios: list = field(default_factory=list)
    wall_s: float = 0.0
    sliced: bool = False

    @property
    def complete(self) -> bool:
        """Every wanted row is in the results."""
        have = {row_key(r) for r in self.rows}
        return all(k in have for k in self.wanted)


def _labels(controllers) -> list[str]:
    """The controllers asked for, or by default every registered one the suite fits (its
    class's ``benchmarked``: LOS path following and the untrained mlp are left out)."""
    labels = list(controllers or (n for n in CONTROLLERS if CONTROLLERS[n].benchmarked))
    for name in labels:
        if name not in CONTROLLERS:
            raise ConfigError(
                f"--controllers: {name!r} is not a registered controller (one of "
                f"{', '.join(CONTROLLERS)})"
            )
    if len(set(labels)) != len(labels):
        raise ConfigError(f"--controllers: a name is listed twice in {','.join(labels)}")
    return labels


def _chosen(names) -> tuple[list, dict, bool]:
    kept, left = scenarios()
    if names is None:
        env = os.environ.get(SCENARIOS_ENV, "").strip()
        names = [n.strip() for n in env.split(",") if n.strip()] if env else None
    if names is None:
        return kept, left, False
    known = {s.name: s for s in kept}
    for n in names:
        if n not in known:
            why = f" ({left[n]})" if n in left else ""
            raise ConfigError(
                f"{SCENARIOS_ENV}: {n!r} is not a scenario this auvtrack runs{why}; one of "
                f"{', '.join(known)}"
            )
    return [known[n] for n in names], left, True


def _versions(size: BenchSize) -> dict:
    """The version of each vehicle half this bench runs."""
    return {v: VEHICLES[v].version for v in size.vehicles}


def _definition(size: BenchSize) -> dict:
    return {
        "suite_version": SUITE_VERSION,
        "vehicles": _versions(size),
        "size": asdict(size),
        "loop": loop_available(),
    }


def resume_plan(old: dict | None, size: BenchSize, where: str = "the folder") -> list[str]:
    """The vehicles whose half of the suite changed since the bench definition ``old`` (a
    ``bench.json``), so that resuming runs them again; ConfigError when ``old`` is not a
    bench of this size and loop (nothing of it could be kept).

    A definition written before the halves had versions (suite 2026.2 and older) gave every
    vehicle the suite's version.
    """
    new = json.loads(json.dumps(_definition(size)))
    if not isinstance(old, dict) or any(old.get(k) != new[k] for k in ("size", "loop")):
        raise ConfigError(
            f"--resume: {where} holds a bench of another size or loop (see its "
            f"{DEFINITION_NAME}), so none of it can be kept; use another --out"
        )
    before = old.get("vehicles") or {v: old.get("suite_version") for v in size.vehicles}
    return [v for v in size.vehicles if before.get(v) != new["vehicles"][v]]


def _supersede(out: Path, vehicle: str, version: str, tuned: dict) -> None:
    """Move a changed half's tuned options, studies and case logs to
    ``out/superseded/VERSION/`` (``version``: the half's old version)."""
    dest = out / "superseded" / str(version)
    for part in ("tune", "cases"):
        src = out / part / vehicle
        if src.exists():
            (dest / part).mkdir(parents=True, exist_ok=True)
            target = dest / part / vehicle
            if target.exists():  # superseded twice at one version: keep the older copy
                shutil.rmtree(src)
            else:
                src.rename(target)
    if vehicle in tuned:
        dest.mkdir(parents=True, exist_ok=True)
        path = dest / TUNED_NAME
        kept = json.loads(path.read_text()) if path.exists() else {}
        kept.setdefault(vehicle, tuned.pop(vehicle))
        write_text(path, json.dumps(kept, indent=2) + "\n")


def _open(out: Path, size: BenchSize, resume: bool) -> list[str]:
    """Check ``out`` is this bench's folder (on resume) or a fresh one, and write its
    definition; the vehicles whose half changed since (on resume)."""
    path = out / DEFINITION_NAME
    definition = json.loads(json.dumps(_definition(size)))
    changed: list[str] = []
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except (OSError, ValueError):
            old = None
        if not resume:
            raise ConfigError(
                f"--out: {out} holds a bench already; add --resume to run only its missing "
                f"rows, or choose another --out"
            )
        changed = resume_plan(old, size, str(out))
        if changed:
            before = old.get("vehicles") or {v: old.get("suite_version") for v in changed}
            tuned = _read_tuned(out)
            for vehicle in changed:
                _supersede(out, vehicle, str(before.get(vehicle) or "unknown"), tuned)
            write_text(out / TUNED_NAME, json.dumps(tuned, indent=2) + "\n")
    write_text(path, json.dumps(definition, indent=2) + "\n")
    return changed


def _read_tuned(out: Path) -> dict:
    path = out / TUNED_NAME
    if not path.exists():
        return {}
    return json.loads(path.read_text())


def _tune_data(vehicle, label: str, size: BenchSize) -> dict:
    data = _training(VEHICLES[vehicle], duration=size.duration)
    data["campaign"] = {"controllers": [label], "seed": size.seed}
    data["tune"] = {**VEHICLES[vehicle].tune, "samples": size.train_samples, "seed": size.seed}
    return data


def _tune_one(out, vehicle, label, size, resume, engine) -> dict:
    data = _tune_data(vehicle, label, size)
    res = tune(
        data,
        label,
        size.trials,
        out / "tune" / vehicle / label,
        resume=resume,
        engine=engine,
        trials_per_dimension=size.trials_per_dimension,
        seeds=size.seeds,
    )
    # no trial within the tuner's constraints: the controller is scored with its default
    # options, and the report says so (a leaderboard row, not a hole)
    options = dict(res["best"]) if res["best"] is not None else {}
    cfg = {k: v for k, v in data.items() if k not in ("campaign", "tune", "uncertainty")}
    cfg["controller"] = {"kind": res["kind"], **options}
    runs = res.get("per_seed", [res])  # one study per sampler seed
    best_values = [_finite_or_none(r["best_value"]) for r in runs]
    spread = seed_spread([r["best_value"] for r in runs])
    return {
        "kind": res["kind"],
        "options": options,
        "tuning": "tuned" if res["best"] is not None else "no feasible trial: default options",
        # the budget it got: every seed's study, trials_per_dimension x dimensions each
        "dimensions": int(res["budget"]["dimensions"]),
        "trials_per_dimension": size.trials_per_dimension,
        "seeds": len(runs),
        "trials": sum(int(r["budget"]["trials"]) for r in runs),
        "feasible_trials": sum(int(r["budget"]["feasible"]) for r in runs),
        # None (JSON null) when no trial was feasible: NaN is not JSON
        "training_cost": _finite_or_none(res["best_value"]),
        "seed_best": best_values,
        "seed_median": _finite_or_none(spread["median"]),
        "seed_min": _finite_or_none(spread["min"]),
        "seed_max": _finite_or_none(spread["max"]),
        "us_per_step": step_cost_us(cfg),
    }


def _finite_or_none(v) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def _bench_row(row: dict, vehicle: str, scenario: str, tuned: dict) -> dict:
    out = {"suite_version": VEHICLES[vehicle].version, "vehicle": vehicle, "scenario": scenario}
    out.update({k: v for k, v in row.items() if k not in out})
    out["us_per_step"] = tuned["us_per_step"]
    # the tuning budget this controller got, so that every leaderboard row says it
    out["tune_trials"] = tuned["trials"]
    out["tune_dimensions"] = tuned["dimensions"]
    out["tune_seeds"] = tuned["seeds"]
    for k, v in out.items():
        if v is None and k not in ("message", "failure"):
            out[k] = math.nan
    return out


def run_bench(
    out: Path | str,
    *,
    size: BenchSize = FULL,
    controllers=None,
    resume: bool = False,
    workers: int | None = None,
    scenario_names=None,
    progress: Callable[[str], None] | None = None,
) -> BenchResult:
    """Run the suite (or its missing rows) into ``out``.

    Parameters
    ----------
    out : path
        The bench folder: ``results.parquet``, ``tuned.json``, ``bench.json``, ``tune/``,
        ``cases/``.
    size : BenchSize
        :data:`FULL` or :data:`QUICK` (or your own).
    controllers : list of str, optional
        Registered controller names; default every one (plugins included).
    resume : bool
        Keep what ``out`` holds and run only the missing rows.
    workers : int, optional
        Threads of the compiled batches (default all CPUs).
    scenario_names : list of str, optional
        A subset of the scenarios (default: :data:`SCENARIOS_ENV`, else all).
    progress : callable, optional
        Called with one line per step (a study, a campaign).

    Raises
    ------
    ConfigError
        An unknown controller or scenario, or a folder of another bench; before any run.
    KeyboardInterrupt
        SIGINT or SIGTERM: every finished run is recorded, ``resume=True`` goes on.
    """
    start = time.perf_counter()
    labels = _labels(controllers)
    chosen, left, sliced = _chosen(scenario_names)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda line: None)
    lock = FolderLock(out, field="--out", what="auvtrack bench").acquire()
    try:
        changed = _open(out, size, resume)
        for vehicle in changed:
            say(f"{vehicle}: its half of the suite changed; its rows run again")
        rows = read_results(out) if resume else []
        tuned = _read_tuned(out) if resume else {}
        wanted = [
            (VEHICLES[v].version, v, s.name, c, i)
            for v in size.vehicles
            for s in chosen
            for c in labels
            for i in range(size.eval_samples)
        ]
        have = {row_key(r) for r in rows}
        ran = 0
        with Engine(workers) as eng:
            for vehicle in size.vehicles:
                for label in labels:
                    todo = [
                        s
                        for s in chosen
                        if any(
                            (VEHICLES[vehicle].version, vehicle, s.name, label, i) not in have
                            for i in range(size.eval_samples)
                        )
                    ]
                    if not todo:
                        continue
                    if label not in tuned.get(vehicle, {}):
                        say(f"tuning {label} on {vehicle}: {size.describe()}")
                        tuned.setdefault(vehicle, {})[label] = _tune_one(
                            out, vehicle, label, size, resume, eng
                        )
                        write_text(out / TUNED_NAME, json.dumps(tuned, indent=2) + "\n")
                    best = tuned[vehicle][label]
                    for sc in todo:
                        say(f"scoring {label} on {vehicle} / {sc.name}")
                        data = scenario_config(sc, VEHICLES[vehicle], duration=size.duration)
                        data["campaign"] = {
                            "controllers": [label],
                            "samples": size.eval_samples,
                            "seed": size.seed,
                            "options": {label: {"kind": best["kind"], **best["options"]}},
                        }
                        spec = parse_campaign(data)
                        res = run_campaign(
                            spec, out / "cases" / vehicle / sc.name / label, resume=True, engine=eng
                        )
                        new = [_bench_row(r, vehicle, sc.name, best) for r in res.rows]
                        ran += sum(row_key(r) not in have for r in new)
                        rows = [r for r in rows if row_key(r) not in {row_key(n) for n in new}]
                        rows += new
                        have |= {row_key(r) for r in new}
                        write_results(out, rows)
    finally:
        lock.release()
    mine = set(wanted)
    return BenchResult(
        out=out,
        size=size,
        rows=[r for r in rows if row_key(r) in mine],
        wanted=wanted,
        ran=ran,
        tuned=tuned,
        left_out=left,
        controllers=labels,
        scenarios=[s.name for s in chosen],
        wall_s=time.perf_counter() - start,
        sliced=sliced,
    )
