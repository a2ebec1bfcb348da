"""The optimiser: an Optuna TPE study of one controller's options on the training samples.

Every trial carries its constraints (:mod:`.constraints`, ``"constraints"`` of its
record, :mod:`.record`), which the sampler reads (``constraints_func``): an infeasible trial
is never the best, whatever its cost, and the study's ``best`` is its feasible trial of
least cost (None, said by name, when none is feasible: no ``best.toml`` is written).
The budget is ``trials`` finished trials, or ``trials_per_dimension`` x the number of
searched options, and ``patience`` stops a study after that many finished trials
without a better feasible one. ``pareto=True`` makes the study two-objective
(tracking IAE and energy, TPE's multi-objective mode with the same constraints) and
writes the feasible front (``pareto.csv``, ``pareto.png``); its ``best`` is the
front's trial of least cost.

The study lives in Optuna's SQLite storage ``DIR/study.db``: ``resume=True``
continues it, and several processes (``auvtrack tune ... --resume`` on one
folder, or machines sharing the database) add trials to the one study until it
holds ``trials`` finished trials. Trial 0 of a new study is the controller's
default options.

The folder is locked (:class:`~auvtrack.io.FolderLock`, the lock of every output
folder): a new study (no ``resume``), which deletes ``study.db``, takes it
exclusively, so it is refused while any tune runs in the folder; once its study
exists it shares the lock, with resumes joining it and each other. A resume that
finds itself alone (it gets the lock exclusively for a moment) knows that a trial
still marked RUNNING belongs to a process that died (kill -9): it marks it failed,
so it no longer counts. A process seeds its sampler with the seed plus the number
of trials already in the study, so a resumed study does not replay its first
points and a lone resume is repeatable; a process that joins others adds its pid
to the seed (so they propose different points), and TPE's constant liar keeps each
from proposing the point another is running.

SIGINT or SIGTERM stop the study between or inside a trial with
:class:`TuneInterrupted`: the trial that was running goes back to the queue
(Optuna's WAITING state, its point kept), so a resume runs that same point first
and no failed trial is left behind.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import logging
import math
import os
import time
import warnings
from pathlib import Path
from typing import Literal

from ..._validation import ConfigError
from ..._workers import Interrupted
from ...config import Config
from ...io import FolderInUse, FolderLock
from ..draws import TRAINING
from ..log import atomic_write
from ..runner import Engine, build_cases, case_scenario
from ..spec import CampaignSpec, parse_campaign
from .constraints import CONSTRAINT_NAMES, best_feasible, conditions_broken, feasible, trial_cost_of
from .files import best_config, write_study
from .holdout import holdout_evaluation
from .record import record_of, set_record
from .seeds import tune_seeds
from .settings import TuneSettings, parse_tune
from .space import defaults_in_space, search_space
from .trial import run_trial, trial_record

__all__ = [
    "TuneInterrupted",
    "apply_profile",
    "no_feasible_message",
    "study_spec",
    "tune",
]


class TuneInterrupted(Interrupted):
    """A study stopped by SIGINT or SIGTERM: every finished trial is in ``study.db``."""

    def __init__(self, signal_name: str, complete: int, trials: int, db: Path):
        super().__init__(signal_name)
        self.complete, self.trials, self.db = complete, trials, db

    def __str__(self) -> str:
        return (
            f"interrupted by {self.signal_name}: {self.complete} of {self.trials} trials "
            f"complete in {self.db}; the running trial is queued to run first on --resume"
        )


def apply_profile(data: dict, profile: str | None) -> dict:
    """``data`` with ``[loop] profile`` set to the study's ``profile`` when the run config
    has a ``[loop]`` section (a config of an auvtrack without one is returned as it is).

    A file that sets ``[loop] profile`` itself keeps it unless ``[tune] profile`` is given
    too; then both must agree.
    """
    if profile is None or "loop" not in getattr(Config, "model_fields", {}):
        return data
    loop = dict(data.get("loop", {}) or {})
    if "profile" in loop and loop["profile"] != profile:
        raise ConfigError(
            f"tune.profile: {profile!r} but loop.profile is {loop['profile']!r}; set one"
        )
    loop["profile"] = profile
    return {**data, "loop": loop}


def study_spec(data: dict, label: str, duration, *, profile: str | None = None) -> CampaignSpec:
    """The campaign of one study: the file's campaign with only ``label``, its reference,
    under the loop ``profile`` (:func:`apply_profile`)."""
    data = copy.deepcopy(data)
    data.pop("tune", None)
    data = apply_profile(data, profile)
    camp = dict(data.get("campaign", {}))
    base_opts = camp.get("options", {}).get(label, {})
    camp.update(
        {
            "controllers": [label],
            "reference": label,
            "options": {label: base_opts} if base_opts else {},
        }
    )
    data["campaign"] = camp
    return parse_campaign(data, duration=duration)


def tune(
    data: dict,
    controller: str,
    trials: int | None,
    out,
    *,
    workers: int | None = None,
    resume: bool = False,
    samples: int | None = None,
    duration: float | None = None,
    engine: Engine | None = None,
    progress=None,
    trials_per_dimension: int | None = None,
    patience: int | None = None,
    seeds: int | None = None,
    pareto: bool = False,
    holdout: bool = False,
    holdout_samples: int | None = None,
    study_name: str | None = None,
    seed: int | None = None,
) -> dict:
    """Tune ``controller`` on the training samples of the campaign file ``data``.

    ``trials`` finished trials, or ``trials_per_dimension`` x the number of searched
    options (either given here or in ``[tune]``); ``patience`` stops earlier. With
    ``seeds`` K > 1 (or ``[tune] seeds``) the study is repeated with K sampler seeds,
    each in ``out/seed<S>/`` (:func:`~.seeds.tune_seeds`). With ``holdout`` the best
    options are then evaluated on ``holdout_samples`` fresh samples
    (:func:`~.holdout.holdout_evaluation`, ``out/holdout/``).

    Returns a dict with the ``study``, ``best`` options (None when no trial is
    feasible), ``best_value``, ``best_trial``, ``status`` ("ok" or "no feasible
    trial"), ``files``, ``spec``, ``kind``, ``settings``, ``space``, ``budget``
    (trials, dimensions, per dimension, why it stopped) and ``parts`` (tracking and
    effort of the best trial); with seeds > 1 also ``seeds`` (the spread), with
    ``holdout`` also ``holdout``.
    """
    # deferred: optional (auvtrack[tune]) and slow; imported first to fail before any work
    import optuna  # noqa: F401

    settings = parse_tune(
        data,
        samples=samples,
        trials_per_dimension=trials_per_dimension,
        patience=patience,
        seeds=seeds,
        holdout_samples=holdout_samples,
        seed=seed,
    )
    if settings.seeds > 1 and study_name is None:
        return tune_seeds(
            tune,
            data,
            controller,
            trials,
            out,
            settings=settings,
            workers=workers,
            resume=resume,
            duration=duration,
            engine=engine,
            progress=progress,
            pareto=pareto,
            holdout=holdout,
        )
    tune_table = data.get("tune", {}) or {}
    file_profile = (data.get("loop", {}) or {}).get("profile")
    profile = settings.profile if "profile" in tune_table or file_profile is None else None
    if profile is None:
        # the file's own [loop] profile runs the trials: the study records and reports it,
        # not the [tune] default it did not use
        settings = dataclasses.replace(settings, profile=str(file_profile))
    spec = study_spec(data, controller, duration, profile=profile)
    kind, fixed = spec.controllers[controller]
    space = search_space(kind)
    for name in fixed:
        space.pop(name, None)  # an option set in the file is held, not searched
    trials = _budget(trials, settings, len(space))
    train = dataclasses.replace(spec, samples=settings.samples)
    cases = build_cases(train, stream=TRAINING)  # drawn and validated once
    tau_max = [list(case_scenario(c.payload)[0].tau_max) for c in cases]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    db = out / "study.db"
    definition = json.loads(
        json.dumps(
            {
                "campaign": spec.definition(),
                "controller": controller,
                "space": space,
                "tune": {k: v for k, v in settings.__dict__.items() if k not in _BUDGET_KEYS},
                "pareto": bool(pareto),
            }
        )
    )
    lock, alone = _lock(out, controller, resume)
    try:
        res = _run_study(
            lock,
            definition,
            out,
            db,
            controller,
            trials,
            resume,
            alone,
            settings=settings,
            spec=spec,
            train=train,
            cases=cases,
            tau_max=tau_max,
            kind=kind,
            fixed=fixed,
            space=space,
            engine=engine,
            workers=workers,
            progress=progress,
            pareto=pareto,
            name=study_name or f"auvtrack-{controller}",
        )
    finally:
        lock.release()
    if holdout and res["best"] is not None and settings.holdout_samples:
        res["holdout"] = holdout_evaluation(
            res, out / "holdout", settings.holdout_samples, workers=workers, engine=engine
        )
    return res


# the budget says how long a study runs, not what it is: a resume may extend it
_BUDGET_KEYS = ("trials_per_dimension", "patience", "seeds", "holdout_samples")


def _budget(trials, settings: TuneSettings, dimensions: int) -> int:
    """The finished trials a study should hold: ``trials_per_dimension`` x dimensions when
    set, else ``trials``."""
    if settings.trials_per_dimension is not None:
        return settings.trials_per_dimension * dimensions
    if trials is None:
        raise ConfigError("--trials: give a number of trials or --trials-per-dim")
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ConfigError(f"--trials: expected a positive integer, got {trials!r}")
    return trials


def _lock(out: Path, controller: str, resume: bool) -> tuple[FolderLock, bool]:
    """The folder's lock, and whether this process is alone in the folder: exclusive for a
    new study; for a resume, exclusive when no other tune runs (then shared), else shared."""
    what = f"auvtrack tune --controller {controller}" + (" --resume" if resume else "")
    lock = FolderLock(out, field="--out", what=what)
    try:
        lock.acquire()
    except FolderInUse:
        if not resume:
            raise
        lock = FolderLock(out, field="--out", what=what, shared=True).acquire()
        return lock, False
    return lock, True


def _storage(db: Path):
    """Optuna's storage of ``db``, or a :class:`ConfigError` naming the file when it is not
    a study (a directory, a corrupt or truncated file) instead of sqlalchemy's traceback."""
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

    if db.is_dir():
        raise ConfigError(f"--out: {db} is a directory, not an Optuna study; remove it")
    for attempt in range(_SCHEMA_RACE_RETRIES + 1):
        try:
            storage = optuna.storages.RDBStorage(
                f"sqlite:///{db}", engine_kwargs={"connect_args": {"timeout": 60}}
            )
            for summary in storage.get_all_studies():  # reads every table a study needs
                storage.get_all_trials(summary._study_id, deepcopy=False)
            return storage
        except Exception as exc:
            # sqlalchemy's errors (optuna's storage) by their module, so that sqlalchemy is
            # not imported here; RuntimeError: a schema of another optuna version
            if not (type(exc).__module__.startswith("sqlalchemy") or isinstance(exc, RuntimeError)):
                raise
            if _lost_schema_race(exc) and attempt < _SCHEMA_RACE_RETRIES:
                # another process (a second tune, a reader) created the same new file's
                # tables at the same moment and stamped its version first: the schema is
                # whole now, so opening again reads it instead of creating it
                time.sleep(0.05 * (attempt + 1))
                continue
            reason = str(getattr(exc, "orig", None) or exc).splitlines()[0]
            raise ConfigError(
                f"--out: {db} is not a readable Optuna study ({reason}); move it away or "
                f"drop --resume to start a new study"
            ) from None
    raise AssertionError("unreachable: the last attempt returns or raises")


# sqlalchemy logs an exception that interrupts a pooled connection's reset, with its
# traceback, to stderr (logging's last resort): a Ctrl-C landing there printed it after tune's
# own one-line message. The interruption itself is handled (the trial requeued, sqlite rolls
# the connection back on close); the record is only noise. Once, when tune is imported.
logging.getLogger("sqlalchemy.pool").addHandler(logging.NullHandler())

# Opening a new study file while another process creates it: optuna's storage creates the
# tables and inserts the schema's version row; the process that inserts second fails on
# the row's uniqueness. A few attempts cover any number of simultaneous openers.
_SCHEMA_RACE_RETRIES = 5


def _lost_schema_race(exc: BaseException) -> bool:
    """Whether ``exc`` is the error of a process that created a new study file's schema
    at the same moment as another (sqlite's uniqueness of the version row or a table
    that already exists), not a broken file."""
    text = str(getattr(exc, "orig", None) or exc)
    return type(exc).__name__ in ("IntegrityError", "OperationalError") and (
        "alembic_version" in text or "already exists" in text
    )


def _run_study(
    lock,
    definition,
    out,
    db,
    controller,
    trials,
    resume,
    alone,
    *,
    settings,
    spec,
    train,
    cases,
    tau_max,
    kind,
    fixed,
    space,
    engine,
    workers,
    progress,
    pareto,
    name,
) -> dict:
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

    state = optuna.trial.TrialState
    def_path = out / "tune.json"
    if resume and def_path.exists():
        try:
            old = json.loads(def_path.read_text())
        except (OSError, ValueError):
            old = None
        if old != definition:
            raise ConfigError(
                f"--resume: {out} holds a different study (see {def_path}); use "
                f"another --out or drop --resume"
            )
    if not resume:
        for p in (db, out / "study.db-journal"):
            if p.is_dir():
                raise ConfigError(f"--out: {p} is a directory, not an Optuna study; remove it")
            p.unlink(missing_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = _storage(db)
    atomic_write(def_path, json.dumps(definition, indent=2))
    probe = (
        optuna.load_study(study_name=name, storage=storage)
        if resume and name in optuna.study.get_all_study_names(storage)
        else None
    )
    if probe is not None and alone:
        for t in probe.trials:  # alone in the folder: its process died mid-trial
            if t.state == state.RUNNING:
                storage.set_trial_user_attr(
                    t._trial_id, "error", "stale: its process ended during the trial"
                )
                storage.set_trial_state_values(t._trial_id, state.FAIL)
    n_before = len(probe.trials) if probe is not None else 0
    # Another process adding trials right now: draw from a stream of this process's own
    # (its pid), or both would propose the same points. A lone resume stays repeatable.
    salt = 0 if alone else os.getpid()
    with warnings.catch_warnings():
        # multivariate, constant_liar and constraints_func are the sampler this tool chose,
        # not the user: optuna < 4 calls them experimental on every start, lines that would
        # bury the CLI's own
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        # optuna >= 5 reads each trial's constraints from Trial.set_constraint (and calls
        # constraints_func deprecated); older ones only from the sampler's constraints_func
        by_trial = hasattr(optuna.trial.Trial, "set_constraint")
        seed = (settings.seed + n_before + salt) % 2**32
        if by_trial:
            sampler = optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True)
        else:
            sampler = optuna.samplers.TPESampler(
                seed=seed, multivariate=True, constant_liar=True, constraints_func=_constraints
            )
    directions: list[Literal["minimize"]] = ["minimize", "minimize"] if pareto else ["minimize"]
    study = optuna.create_study(
        study_name=name,
        storage=storage,
        sampler=sampler,
        directions=directions,
        load_if_exists=True,
    )
    if not study.trials:
        defaults = defaults_in_space(kind, space)
        if defaults:
            study.enqueue_trial(defaults)  # trial 0: the controller's default gains
    lock.share()  # the study exists and stale trials are marked: others may join it now

    eng = engine or Engine(workers)

    def complete() -> int:
        return len(study.get_trials(deepcopy=False, states=(state.COMPLETE,)))

    def one_trial() -> None:
        trial = study.ask()
        try:
            run_and_tell(trial)
        except KeyboardInterrupt:
            # back to the queue with its point: a resume runs it first, nothing is failed. The
            # signal may come at any line after ask() (running the cases, recording, telling):
            # a trial still RUNNING is requeued, one already told keeps its state
            if storage.get_trial(trial._trial_id).state == state.RUNNING:
                storage.set_trial_state_values(trial._trial_id, state.WAITING)
            raise

    def run_and_tell(trial) -> None:
        try:
            opts = dict(fixed)
            for opt, (lo, hi, log, integer) in space.items():
                opts[opt] = (
                    trial.suggest_int(opt, int(lo), int(hi), log=log)
                    if integer
                    else trial.suggest_float(opt, lo, hi, log=log)
                )
            broken = conditions_broken(best_config(spec, controller, kind, opts))
            rows = run_trial(eng, cases, train, controller, kind, opts)
        except ConfigError as exc:  # options the controller refuses: a failed point
            set_record(trial, {"error": str(exc)})
            study.tell(trial, state=state.FAIL)
            return
        cost, attrs = trial_record(rows, settings, tau_max, len(broken))
        attrs["conditions_broken"] = ",".join(broken)
        set_record(trial, attrs)
        if by_trial:
            for key, value in zip(CONSTRAINT_NAMES, attrs["constraints"], strict=True):
                trial.set_constraint(key, value)
        if pareto:
            # the IAE and energy of the finished runs (the penalty when none finished); a
            # trial with a run that did not finish is infeasible, off the front anyway
            study.tell(
                trial,
                [_finite(attrs["tracking"], settings), _finite(attrs["energy_mean"], settings)],
            )
        else:
            study.tell(trial, cost)

    stopped = "budget"
    try:
        n_done = complete()
        if progress is not None:
            progress(min(n_done, trials), trials)
        # at most the trials missing when this process started: a process whose trials all
        # fail stops, and several processes stop once the study holds enough
        for _ in range(max(trials - n_done, 0)):
            if complete() >= trials:
                break
            if settings.patience is not None and _stale(study) >= settings.patience:
                stopped = "patience"
                break
            one_trial()
            if progress is not None:
                progress(min(complete(), trials), trials)
        if settings.patience is not None and _stale(study) >= settings.patience:
            stopped = "patience"
    except KeyboardInterrupt as exc:
        raise TuneInterrupted(
            getattr(exc, "signal_name", "SIGINT"), complete(), trials, db
        ) from None
    finally:
        if engine is None:
            eng.close()
    best_trial = best_feasible(study)
    files = write_study(study, out, spec, controller, kind, space, best=best_trial)
    done = study.get_trials(deepcopy=False, states=(state.COMPLETE,))
    budget = {
        "trials": len(done),
        "target": trials,
        "dimensions": len(space),
        "per_dimension": len(done) / max(len(space), 1),
        "stopped": stopped,
        "feasible": sum(feasible(t) for t in done),
    }
    out_res = {
        "study": study,
        "best": None,
        "best_value": math.nan,
        "best_trial": best_trial,
        "status": "no feasible trial",
        "controller": controller,
        "files": files,
        "spec": spec,
        "kind": kind,
        "settings": settings,
        "space": space,
        "budget": budget,
        "parts": {"tracking": math.nan, "effort": math.nan},
    }
    if best_trial is not None:
        out_res.update(
            best={**fixed, **best_trial.params},
            best_value=trial_cost_of(best_trial),
            status="ok",
            parts={
                "tracking": record_of(best_trial).get("tracking", math.nan),
                "effort": record_of(best_trial).get("effort", math.nan),
            },
        )
    return out_res


def _constraints(trial) -> list[float]:
    """Optuna's ``constraints_func``: the values :func:`~.trial.trial_record` stored."""
    return list(record_of(trial).get("constraints", ()))


def _finite(v: float, settings: TuneSettings) -> float:
    return float(v) if math.isfinite(v) else settings.divergence_penalty


def _stale(study) -> int:
    """Finished trials since the best feasible one (all of them when none is feasible)."""
    done = [t for t in study.get_trials(deepcopy=False) if t.state.name == "COMPLETE"]
    best = best_feasible(study)
    return len(done) if best is None else sum(t.number > best.number for t in done)


def no_feasible_message(res: dict, controller: str) -> str:
    """Why a study has no best: how many trials, and how often each constraint broke."""
    done = [t for t in res["study"].trials if t.state.name == "COMPLETE"]
    counts: dict[str, int] = {}
    for t in done:
        for key, v in record_of(t).items():
            if key.startswith("constraint_") and v > 0:
                counts[key[len("constraint_") :]] = counts.get(key[len("constraint_") :], 0) + 1
    said = ", ".join(f"{k} in {n}" for k, n in sorted(counts.items(), key=lambda kv: -kv[1]))
    return (
        f"{controller}: no feasible trial among {len(done)} (constraints broken: "
        f"{said or 'none recorded'}); no best.toml written: give more trials or loosen "
        f"the [tune] bounds"
    )
