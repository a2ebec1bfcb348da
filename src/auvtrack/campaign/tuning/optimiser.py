"""The optimiser: an Optuna TPE study of one controller's options on the training samples.

The study lives in Optuna's SQLite storage ``DIR/study.db``: ``resume=True``
continues it, and several processes (``auvtrack tune ... --resume`` on one
folder, or machines sharing the database) add trials to the one study until it
holds ``trials`` finished trials. A process seeds its sampler with the seed plus
the number of trials already in the study, so a resumed study does not replay
its first points and a lone resume is repeatable; a process that finds another
one running trials adds its pid to the seed (so the two propose different
points), and TPE's constant liar keeps each from proposing the point the other
is running. Trial 0 of a new study is the controller's default options.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import os
from pathlib import Path

from ..._validation import ConfigError
from ..draws import TRAINING
from ..log import atomic_write
from ..runner import Engine, build_cases
from ..spec import CampaignSpec, parse_campaign
from .files import write_study
from .settings import parse_tune
from .space import defaults_in_space, search_space
from .trial import run_trial, trial_summary

__all__ = ["study_spec", "tune"]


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
    import optuna  # deferred: optional (auvtrack[tune]) and slow to import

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
    def_path = out / "tune.json"
    if resume and def_path.exists() and json.loads(def_path.read_text()) != definition:
        raise ConfigError(
            f"--resume: {out} holds a different study (see {def_path}); use "
            f"another --out or drop --resume"
        )
    if not resume:
        for p in (db, out / "study.db-journal"):
            p.unlink(missing_ok=True)
    atomic_write(def_path, json.dumps(definition, indent=2))
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = optuna.storages.RDBStorage(
        f"sqlite:///{db}", engine_kwargs={"connect_args": {"timeout": 60}}
    )
    name = f"auvtrack-{controller}"
    probe = (
        optuna.load_study(study_name=name, storage=storage)
        if resume and name in optuna.study.get_all_study_names(storage)
        else None
    )
    n_before = len(probe.trials) if probe is not None else 0
    # Another process adding trials right now: draw from a stream of this process's own
    # (its pid), or both would propose the same points. A lone resume stays repeatable.
    running = probe is not None and any(
        t.state == optuna.trial.TrialState.RUNNING for t in probe.trials
    )
    salt = os.getpid() if running else 0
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

    eng = engine or Engine(workers)

    def objective(trial):
        opts = dict(fixed)
        for opt, (lo, hi, log, integer) in space.items():
            opts[opt] = (
                trial.suggest_int(opt, int(lo), int(hi), log=log)
                if integer
                else trial.suggest_float(opt, lo, hi, log=log)
            )
        cost, attrs = trial_summary(run_trial(eng, cases, train, controller, kind, opts), settings)
        for key, value in attrs.items():
            trial.set_user_attr(key, value)
        return cost

    def complete(s) -> int:
        return len([x for x in s.trials if x.state == optuna.trial.TrialState.COMPLETE])

    callbacks: list = [
        optuna.study.MaxTrialsCallback(trials, states=(optuna.trial.TrialState.COMPLETE,))
    ]
    if progress is not None:
        callbacks.append(lambda s, t: progress(min(complete(s), trials), trials))
        progress(min(complete(study), trials), trials)
    try:
        n_done = complete(study)
        if n_done < trials:
            study.optimize(
                objective, n_trials=trials - n_done, callbacks=callbacks, catch=(ConfigError,)
            )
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
