"""Run a campaign: every (sample, controller) case, appended to a log as it finishes.

Cases are built and validated before the first one runs: sample i's draw
(:mod:`.draws`) sets its config keys and its plant factors, identically for
every controller. Each case runs in a worker and only its metrics come back
(:func:`run_case`); each finished case is one durable line of
``DIR/samples.jsonl`` (:mod:`.log`). ``resume=True`` keeps the finished cases of
the same campaign and runs the rest; a different campaign in the folder is
refused. Cases are submitted sample by sample, so an interrupted campaign
holds complete pairs for most of its samples.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path

from .._validation import ConfigError
from ..sweep import METRIC_COLUMNS
from .draws import EVALUATION, draw_sample
from .log import append_line, atomic_write, lock_folder, read_log
from .spec import CampaignSpec, failure_of
from .uncertainty import apply_draw, perturb_vehicle

__all__ = [
    "Case",
    "build_cases",
    "run_case",
    "Engine",
    "run_campaign",
    "CampaignResult",
    "DERIVED_COLUMNS",
    "LOG_NAME",
    "DEFINITION_NAME",
]

LOG_NAME = "samples.jsonl"
DEFINITION_NAME = "campaign.json"
DERIVED_COLUMNS = ("iae_sum", "iae0_sum", "saturated_max")
KEY = ("sample", "controller")


@dataclass(frozen=True)
class Case:
    """One run: sample index, controller label, drawn values, config dict and plant factors."""

    sample: int
    controller: str
    values: dict
    config: dict
    plant: dict

    @property
    def payload(self) -> dict:
        return {"config": self.config, "plant": self.plant}


def build_cases(
    spec: CampaignSpec,
    *,
    indices: Iterable[int] | None = None,
    stream: int = EVALUATION,
    controllers: Iterable[str] | None = None,
) -> list[Case]:
    """Every (sample, controller) case, validated; sample-major order.

    Raises :class:`ConfigError` naming the sample before anything runs.
    """
    from ..config import parse_config

    resolved = parse_config(spec.controller_config(spec.reference, spec.base))
    labels = list(controllers or spec.controllers)
    cases = []
    for i in range(spec.samples) if indices is None else indices:
        values = draw_sample(spec.uncertainty, spec.seed, i, stream)
        config, plant = apply_draw(
            spec.base, resolved, {k: v for k, v in values.items() if k != "noise_seed"}
        )
        config.setdefault("simulation", {})["seed"] = values["noise_seed"]
        try:
            parse_config(spec.controller_config(labels[0], config))
            perturb_vehicle(resolved_vehicle(resolved), plant)
        except ConfigError as exc:
            drawn = ", ".join(f"{k}={v:.4g}" for k, v in values.items() if k != "noise_seed")
            raise ConfigError(f"sample {i} ({drawn}): {exc}") from None
        for label in labels:
            cases.append(Case(i, label, values, spec.controller_config(label, config), plant))
    return cases


def resolved_vehicle(cfg):
    from ..config import build_vehicle

    return build_vehicle(cfg.vehicle)


def case_scenario(payload: dict):
    """(Scenario, metrics t0) of one case.

    The controller is built from the nominal config; only then is the plant
    swapped for the perturbed one, so no plant error reaches a controller's model.
    """
    from ..config import build_scenario, parse_config

    cfg = parse_config(payload["config"])
    scenario = build_scenario(cfg)
    vehicle = perturb_vehicle(scenario.vehicle, payload.get("plant", {}))
    if vehicle is not scenario.vehicle:
        scenario = dataclasses.replace(scenario, vehicle=vehicle)
    return scenario, cfg.metrics.t0


def run_case(payload: dict) -> dict:
    """Simulate one case and return its metrics (runs in a worker)."""
    from .. import metrics
    from ..sim import simulate

    scenario, t0 = case_scenario(payload)
    res = simulate(scenario)
    out = metrics.summary(res, t0)
    out["message"] = res.message
    return out


def _safe_run(payload: dict) -> dict:
    """run_case with an unexpected error recorded instead of raised."""
    try:
        return run_case(payload)
    except Exception as exc:  # noqa: BLE001 - a campaign records and goes on
        return {"status": "error", "message": f"{type(exc).__name__}: {exc}"}


class Engine:
    """Runs case payloads: as compiled batches on threads of this process
    (:func:`~auvtrack.sim.simulate_batch`) unless a case needs Python (a policy
    controller), then in this process (1 worker) or local worker processes; or on any
    ``concurrent.futures.Executor``; or in batches on a Dask cluster (``scheduler``: an
    address, ``local:N`` or a ``distributed.Client``). One engine can serve many batches (a
    tuner's trials) so workers start, import and load the JIT cache once.
    """

    def __init__(
        self,
        workers: int | None = None,
        executor: Executor | None = None,
        fn: Callable[[dict], dict] = _safe_run,
        scheduler=None,
    ):
        n = workers if workers is not None else (os.cpu_count() or 1)
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ConfigError(f"workers: expected a positive integer, got {workers!r}")
        self.workers, self.fn = n, fn
        self._executor, self._own = executor, executor is None
        self._client, self._to_close = None, []
        if scheduler is not None and executor is not None:
            raise ConfigError("scheduler: give either a scheduler or an executor, not both")
        if scheduler is not None:
            from ..engines import connect

            self._client, self._to_close = connect(scheduler)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        if self._own and self._executor is not None:
            self._executor.shutdown(cancel_futures=True)
            self._executor = None
        for thing in self._to_close:
            thing.close()
        self._to_close = []

    def run(self, payloads: list[dict]) -> Iterator[tuple[int, dict]]:
        """(index, outcome) for each payload, as each finishes."""
        if self._client is not None:
            yield from self._run_dask(payloads)
            return
        if self._own and self.fn is _safe_run:
            built = self._build(payloads)
            if built is not None:
                yield from self._run_batch(*built)
                return
        if self._own and (self.workers == 1 or len(payloads) <= 1):
            for i, p in enumerate(payloads):
                yield i, self.fn(p)
            return
        if self._executor is None:
            self._executor = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=get_context("spawn")
            )
        futures = {self._executor.submit(self.fn, p): i for i, p in enumerate(payloads)}
        try:
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
        finally:
            for fut in futures:
                fut.cancel()

    @staticmethod
    def _build(payloads):
        """Scenarios of the payloads, or None when one needs the Python loop."""
        scenarios, t0s, where, failed = [], [], [], {}
        for i, p in enumerate(payloads):
            try:
                sc, t0 = case_scenario(p)
            except Exception as exc:  # noqa: BLE001 - recorded as the case's outcome
                failed[i] = {"status": "error", "message": f"{type(exc).__name__}: {exc}"}
                continue
            if getattr(sc.controller, "python_step", False):
                return None
            scenarios.append(sc)
            t0s.append(t0)
            where.append(i)
        return scenarios, t0s, where, failed

    def _run_dask(self, payloads: list[dict]) -> Iterator[tuple[int, dict]]:
        """Batches of payloads on the cluster, each run there by :func:`run_payloads`."""
        from ..engines import dask_map, plan_batches

        assert self._client is not None  # run() comes here only with a client
        slots = max(1, sum(self._client.nthreads().values()))
        batches = plan_batches(list(range(len(payloads))), slots)
        work = [[payloads[i] for i in batch] for batch in batches]
        for b, outcomes in dask_map(run_payloads, work, self._client):
            yield from zip(batches[b], outcomes, strict=True)

    def _run_batch(self, scenarios, t0s, where, failed) -> Iterator[tuple[int, dict]]:
        """One compiled batch on ``workers`` threads; outcomes as each case finishes."""
        import queue
        import threading

        from ..sim import simulate_batch

        yield from failed.items()
        if not scenarios:
            return
        done: queue.Queue[tuple[int, dict] | BaseException | None] = queue.Queue()

        def work():
            try:
                simulate_batch(
                    scenarios,
                    threads=self.workers,
                    t0=t0s,
                    on_case=lambda j, row: done.put((where[j], row)),
                )
                done.put(None)
            except BaseException as exc:  # noqa: BLE001 - re-raised in the caller
                done.put(exc)

        threading.Thread(target=work, daemon=True, name="auvtrack-batch").start()
        while True:
            item = done.get()
            if item is None:
                return
            if isinstance(item, BaseException):
                raise item
            yield item


def run_payloads(payloads: list[dict]) -> list[dict]:
    """The outcome of every payload, in order, run here on one thread (a cluster task)."""
    out: list = [None] * len(payloads)
    with Engine(workers=1) as engine:
        for i, outcome in engine.run(payloads):
            out[i] = outcome
    return out


def make_row(case: Case, outcome: dict, spec: CampaignSpec) -> dict:
    """The log row of one finished case: ids, drawn values, status, every metric, failure."""
    row = {
        "sample": case.sample,
        "controller": case.controller,
        "kind": spec.controllers[case.controller][0],
    }
    row.update({k: v for k, v in case.values.items()})
    row["status"] = outcome.get("status", "error")
    row["t_stop"] = outcome.get("t_stop", math.nan)
    for col in METRIC_COLUMNS:
        row[col] = outcome.get(col, math.nan)
    _derive(row)
    row["failure"] = failure_of(row, spec.failure)
    row["failed"] = bool(row["failure"])
    row["message"] = outcome.get("message", "")
    return row


def _derive(row: dict) -> None:
    def f(k):
        v = row.get(k)
        return math.nan if v is None else float(v)

    row["iae_sum"] = f("iae_x") + f("iae_y") + f("iae_psi")
    row["iae0_sum"] = f("iae0_x") + f("iae0_y") + f("iae0_psi")
    row["saturated_max"] = max(f("saturated_x"), f("saturated_y"), f("saturated_psi"))


def row_columns(spec: CampaignSpec) -> list[str]:
    return [
        "sample",
        "controller",
        "kind",
        *spec.uncertainty,
        "noise_seed",
        "status",
        "t_stop",
        *METRIC_COLUMNS,
        *DERIVED_COLUMNS,
        "failed",
        "failure",
        "message",
    ]


def _nan_back(row: dict) -> dict:
    return {
        k: (math.nan if v is None and k not in ("message", "failure") else v)
        for k, v in row.items()
    }


@dataclass
class CampaignResult:
    """Rows of a campaign (one dict per case, sample-major) and where they were written."""

    spec: CampaignSpec
    rows: list = field(default_factory=list)
    out: Path | None = None
    resumed: int = 0
    dropped: int = 0

    def to_dataframe(self):
        import pandas as pd

        return pd.DataFrame(self.rows)


def run_campaign(
    spec: CampaignSpec,
    out: Path | str | None = None,
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    scheduler=None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    engine: Engine | None = None,
) -> CampaignResult:
    """Run every case of ``spec``; with ``out``, log each as it finishes.

    Parameters
    ----------
    spec : CampaignSpec
        From :func:`~auvtrack.campaign.parse_campaign`.
    out : path, optional
        Folder for ``samples.jsonl`` (the append log) and ``campaign.json``.
    workers : int, optional
        Threads of the compiled batch (processes for cases that need Python); default all
        CPUs.
    executor : concurrent.futures.Executor, optional
        Run the cases one by one on it instead.
    scheduler : str or distributed.Client, optional
        Run the cases in batches on a Dask cluster: ``tcp://host:8786``, or ``local:N`` for
        a local cluster of N worker processes (needs ``auvtrack[dask]``).
    resume : bool
        Keep the finished cases of the same campaign in ``out`` and run the rest.
    progress : callable, optional
        Called with (cases finished, cases total).
    engine : Engine, optional
        An engine to reuse (its workers stay up); overrides ``workers``, ``executor`` and
        ``scheduler``.
    """
    cases = build_cases(spec)
    # a bad scheduler or worker count is refused before the folder is touched
    eng = engine or Engine(workers, executor, scheduler=scheduler)
    try:
        return _run_cases(spec, cases, eng, out, resume, progress)
    finally:
        if engine is None:
            eng.close()


def _run_cases(spec, cases, eng, out, resume, progress) -> CampaignResult:
    """run_campaign's body once the engine is up."""
    done: dict[tuple, dict] = {}
    log_path = None
    lock = None
    resumed = dropped = 0
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        lock = lock_folder(out).__enter__()
    try:
        if out is not None:
            log_path, def_path = out / LOG_NAME, out / DEFINITION_NAME
            definition = spec.definition()
            if resume and def_path.exists():
                old = json.loads(def_path.read_text())
                if old != definition:
                    diff = sorted(k for k in definition if old.get(k) != definition[k])
                    raise ConfigError(
                        f"--resume: {out} holds a different campaign "
                        f"({', '.join(diff)} differ from {def_path}); use "
                        f"another --out or drop --resume"
                    )
            if resume:
                rows, dropped = read_log(log_path, KEY)
                wanted = {(c.sample, c.controller) for c in cases}
                done = {
                    (r["sample"], r["controller"]): _nan_back(r)
                    for r in rows
                    if (r["sample"], r["controller"]) in wanted
                }
                resumed = len(done)
            else:
                log_path.unlink(missing_ok=True)
            atomic_write(def_path, json.dumps(definition, indent=2))
        todo = [c for c in cases if (c.sample, c.controller) not in done]
        rows_by_key = dict(done)
        if progress is not None:
            progress(len(rows_by_key), len(cases))
        for i, outcome in eng.run([c.payload for c in todo]):
            case = todo[i]
            row = make_row(case, outcome, spec)
            if log_path is not None:
                append_line(log_path, row)
            rows_by_key[(case.sample, case.controller)] = row
            if progress is not None:
                progress(len(rows_by_key), len(cases))
    finally:
        if lock is not None:
            lock.__exit__(None, None, None)
    ordered = [rows_by_key[(c.sample, c.controller)] for c in cases]
    return CampaignResult(spec=spec, rows=ordered, out=out, resumed=resumed, dropped=dropped)
