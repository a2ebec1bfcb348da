"""What a tuning trial's bookkeeping costs in Optuna's SQLite storage: its record written
key by key against in one call (:mod:`auvtrack.campaign.tuning.record`).

Run by hand (not in CI): ``python benchmarks/bench_tune_storage.py [--trials N]``.

A fresh study per round, in a temporary folder on the disk the studies live on; each trial
asks one point, stores a record of the size a tuning trial has (its keys counted from a real
trial's record: cost, parts, per-sample means, constraints and verdicts) and is told. The two
ways alternate for a few rounds, the best wall time per trial of each is printed, and their
ratio. Wall time, not CPU: the cost is the commits' waits on the disk.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

RECORD_KEYS = 25
"""Keys of a tuning trial's record (PID on the paper scenario, 2 samples: 25)."""


def one_round(folder: Path, trials: int, one_call: bool) -> float:
    """Wall seconds per trial of a fresh study storing each trial's record one way."""
    import optuna

    from auvtrack.campaign.tuning.record import set_record

    db = folder / f"study-{time.perf_counter_ns()}.db"
    study = optuna.create_study(storage=f"sqlite:///{db}")
    record = {f"key_{k}": 1.5 * k for k in range(RECORD_KEYS)}
    start = time.perf_counter()
    for _ in range(trials):
        trial = study.ask()
        x = trial.suggest_float("x", 0.0, 1.0)
        if one_call:
            set_record(trial, record)
        else:  # what auvtrack did before: one set_user_attr, one commit, per key
            for key, value in record.items():
                trial.set_user_attr(key, value)
        study.tell(trial, x)
    return (time.perf_counter() - start) / trials


def main() -> None:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=5, help="trials per round")
    ap.add_argument("--rounds", type=int, default=3, help="rounds per way; best kept")
    ap.add_argument("--dir", type=Path, default=None, help="folder of the studies")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(dir=args.dir) as tmp:
        best = {False: float("inf"), True: float("inf")}
        for _ in range(args.rounds):
            for one_call in (False, True):
                best[one_call] = min(best[one_call], one_round(Path(tmp), args.trials, one_call))
    import os

    load = " ".join(f"{v:.2f}" for v in os.getloadavg())
    print(f"{RECORD_KEYS} keys per trial, {args.trials} trials a round, best of {args.rounds}")
    print(f"  key by key (reference): {best[False] * 1e3:8.1f} ms per trial")
    print(f"  one call (auvtrack)   : {best[True] * 1e3:8.1f} ms per trial")
    print(f"  ratio one call / key by key: {best[True] / best[False]:.2f}  (load {load})")


if __name__ == "__main__":
    main()
