"""The optimiser: an Optuna TPE study of one controller's options on the training samples.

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
import os
import warnings
from pathlib import Path

from ..._validation import ConfigError
from ..._workers import Interrupted
from ...io import FolderInUse, FolderLock
from ..draws import TRAINING
from ..log import atomic_write
from ..runner import Engine, build_cases
from ..spec import CampaignSpec, parse_campaign
from .files import write_study
from .settings import parse_tune
from .space import defaults_in_space, search_space
from .trial import run_trial, trial_summary

__all__ = ["TuneInterrupted", "study_spec", "tune"]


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


def study_spec(data: dict, label: str, duration) -> CampaignSpec:
    """The campaign of one study: the file's campaign with only ``label``, its reference."""
    data = copy.deepcopy(data)
    data.pop("tune", None)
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
    trials: int,
    out,
    *,
    workers: int | None = None,
    resume: bool = False,
    samples: int | None = None,
    duration: float | None = None,
    engine: Engine | None = None,
    progress=None,
) -> dict:
    """Tune ``controller`` on the training samples of the campaign file ``data``.

    Returns a dict with the ``study``, ``best`` options, ``best_value``, ``files``,
    ``spec``, ``kind``, ``settings`` and ``space``.
    """
    # deferred: optional (auvtrack[tune]) and slow; imported first to fail before any work
    import optuna  # noqa: F401

    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ConfigError(f"--trials: expected a positive integer, got {trials!r}")
    settings = parse_tune(data, samples=samples)
    spec = study_spec(data, controller, duration)
    kind, fixed = spec.controllers[controller]
    space = search_space(kind)
    for name in fixed:
        space.pop(name, None)  # an option set in the file is held, not searched
    train = dataclasses.replace(spec, samples=settings.samples)
    cases = build_cases(train, stream=TRAINING)  # drawn and validated once
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    db = out / "study.db"
    definition = json.loads(
        json.dumps(
            {
                "campaign": spec.definition(),
                "controller": controller,
                "space": space,
                "tune": settings.__dict__,
            }
        )
    )
    lock, alone = _lock(out, controller, resume)
    try:
        return _run_study(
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
            kind=kind,
            fixed=fixed,
            space=space,
            engine=engine,
            workers=workers,
            progress=progress,
        )
    finally:
        lock.release()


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
    try:
        storage = optuna.storages.RDBStorage(
            f"sqlite:///{db}", engine_kwargs={"connect_args": {"timeout": 60}}
        )
        for summary in storage.get_all_studies():  # reads every table a study needs
            storage.get_all_trials(summary._study_id, deepcopy=False)
    except Exception as exc:
        # sqlalchemy's errors (optuna's storage) by their module, so that sqlalchemy is
        # not imported here; RuntimeError: a schema of another optuna version
        if not (type(exc).__module__.startswith("sqlalchemy") or isinstance(exc, RuntimeError)):
            raise
        reason = str(getattr(exc, "orig", None) or exc).splitlines()[0]
        raise ConfigError(
            f"--out: {db} is not a readable Optuna study ({reason}); move it away or "
            f"drop --resume to start a new study"
        ) from None
    return storage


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
    kind,
    fixed,
    space,
    engine,
    workers,
    progress,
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
    name = f"auvtrack-{controller}"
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
        # multivariate and constant_liar are the sampler this tool chose, not the user: optuna
        # < 4 calls them experimental on every start, lines that would bury the CLI's own
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        sampler = optuna.samplers.TPESampler(
            seed=(settings.seed + n_before + salt) % 2**32, multivariate=True, constant_liar=True
        )
    study = optuna.create_study(
        study_name=name, storage=storage, sampler=sampler, direction="minimize", load_if_exists=True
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
            opts = dict(fixed)
            for opt, (lo, hi, log, integer) in space.items():
                opts[opt] = (
                    trial.suggest_int(opt, int(lo), int(hi), log=log)
                    if integer
                    else trial.suggest_float(opt, lo, hi, log=log)
                )
            rows = run_trial(eng, cases, train, controller, kind, opts)
        except ConfigError as exc:  # options the controller refuses: a failed point
            trial.set_user_attr("error", str(exc))
            study.tell(trial, state=state.FAIL)
            return
        except KeyboardInterrupt:
            # back to the queue with its point: a resume runs it first, nothing is failed
            storage.set_trial_state_values(trial._trial_id, state.WAITING)
            raise
        cost, attrs = trial_summary(rows, settings)
        for key, value in attrs.items():
            trial.set_user_attr(key, value)
        study.tell(trial, cost)

    try:
        n_done = complete()
        if progress is not None:
            progress(min(n_done, trials), trials)
        # at most the trials missing when this process started: a process whose trials all
        # fail stops, and several processes stop once the study holds enough
        for _ in range(max(trials - n_done, 0)):
            if complete() >= trials:
                break
            one_trial()
            if progress is not None:
                progress(min(complete(), trials), trials)
    except KeyboardInterrupt as exc:
        raise TuneInterrupted(
            getattr(exc, "signal_name", "SIGINT"), complete(), trials, db
        ) from None
    finally:
        if engine is None:
            eng.close()
    files = write_study(study, out, spec, controller, kind, space)
    best = {**fixed, **study.best_params}
    return {
        "study": study,
        "best": best,
        "best_value": study.best_value,
        "files": files,
        "spec": spec,
        "kind": kind,
        "settings": settings,
        "space": space,
    }
