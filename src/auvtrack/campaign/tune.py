"""Tune a controller's gains with Optuna on a fixed set of training samples.

The search space is the controller's declared option bounds (:func:`search_space`,
from each option's ``search`` interval in ``controllers/options/``);
the sampler is TPE, seeded. Each trial runs the controller with the suggested
options on the same ``n`` training samples, drawn like a campaign's but from
the training stream (:data:`~auvtrack.campaign.draws.TRAINING`), so no held-out
evaluation sample is ever seen while tuning. The cost of a trial is

    cost = objective over samples of c_i   (the mean, or a quantile: "q90")
    c_i  = IAE_x + IAE_y + IAE_psi + effort_weight * energy      (run finished ok)
    c_i  = divergence_penalty                                     (run diverged)

with IAE of eq. (48) from ``metrics.t0`` and energy = integral of ||tau||^2 dt
(metric ``energy``); the weights, their defaults and the measured share of the
effort term (2-18 % of the best feasible cost, 69-72 % of gains tuned without the
command constraints) are in :mod:`.tuning.settings`. A trial that breaks a hard
constraint (peak command, time saturated, chattering, a failed run, the
controller's own stability conditions: :mod:`.tuning.constraints`) is infeasible
whatever its cost, and the best is the best feasible trial. They are ``[tune]`` keys::

    [tune]
    samples = 8                 # training samples per trial
    objective = "mean"          # or "qNN", the NN-th percentile of the samples' costs
    effort_weight = 1e-6        # [1/(N^2 s) * (m s)]
    divergence_penalty = 1000.0
    seed = 0                    # TPE sampler seed (the draws use [campaign] seed)
    profile = "realistic"       # written into each trial's [loop] profile
    max_command_ratio = 20.0    # peak |tau_cmd| / tau_max
    max_saturated_time = 0.2    # fraction of the run any channel is saturated
    max_command_variation = 5.0 # [1/s] total variation of tau_cmd / tau_max per second after t0
    trials_per_dimension = 10   # budget: trials = 10 x searched options (default: --trials)
    patience = 30               # stop after 30 trials without a better feasible one
    seeds = 1                   # studies with sampler seeds seed .. seed + seeds - 1
    holdout_samples = 20        # fresh samples the best options are evaluated on

The study lives in Optuna's SQLite storage ``DIR/study.db`` and can be resumed and
shared by several processes (:mod:`.tuning.optimiser`). A trial's cases run on the
campaign's engine (:class:`~auvtrack.campaign.runner.Engine`, the one stack of
:mod:`auvtrack.runs`), kept up across trials.

This module is the face of the :mod:`.tuning` package: settings and cost, search
space, one trial, the optimiser, its files and figures, and the held-out evaluation
of every controller tuned equally (:func:`tune_all`).
"""

from __future__ import annotations

from .tuning.evaluation import tune_all
from .tuning.figures import history_figure, importance_figure, importances
from .tuning.files import best_config, write_study
from .tuning.optimiser import tune
from .tuning.settings import TUNE_KEYS, TuneSettings, parse_tune, trial_cost
from .tuning.space import search_space

__all__ = [
    "TUNE_KEYS",
    "TuneSettings",
    "best_config",
    "history_figure",
    "importance_figure",
    "importances",
    "parse_tune",
    "search_space",
    "trial_cost",
    "tune",
    "tune_all",
    "write_study",
]
