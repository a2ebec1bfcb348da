"""Many scenarios: parameter grids and Monte Carlo seeds, in parallel, written as they finish.

A sweep is a base config (a TOML table, as for ``auvtrack run``) plus a grid of
overrides given by dotted key (``"controller.feedback_gain": [4, 6, 8]``) and a
list of seeds. Every case is validated before the first one runs. Each case
runs in a worker process and only its metrics come back; each finished case is
appended at once to ``cases.jsonl`` (and ``cases.csv``) in the output folder, so
an interrupted sweep loses nothing and ``resume=True`` skips what is done. A
case that diverges is recorded with its status and time; the sweep goes on.

On one machine the workers are local processes. For a cluster, pass any
``concurrent.futures.Executor``, e.g. ``dask.distributed.Client(...).get_executor()``.
"""

from __future__ import annotations

import copy
import csv
import itertools
import json
import math
import os
import tomllib
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Callable, Iterable, Sequence

from ._validation import ConfigError

METRIC_COLUMNS = (
    "iae_x", "iae_y", "iae_psi", "iae0_x", "iae0_y", "iae0_psi", "ise_x", "ise_y", "ise_psi",
    "itae_x", "itae_y", "itae_psi", "rms_x", "rms_y", "rms_psi", "peak_x", "peak_y", "peak_psi",
    "energy", "saturated_x", "saturated_y", "saturated_psi", "z_final")


def parse_value(text: str):
    """A command-line value as TOML (``6``, ``[1, 2, 3]``, ``true``), else the plain string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_set(option: str) -> tuple[str, list]:
    """``"controller.feedback_gain=4,6,8"`` -> ("controller.feedback_gain", [4, 6, 8]).

    Commas inside brackets or quotes belong to one value: ``initial.position=[0,1],[2,3]``,
    ``simulation.name="a,b"``.
    """
    key, sep, values = option.partition("=")
    key = key.strip()
    if not sep or not key or "." not in key:
        raise ConfigError(f"--set {option!r}: expected SECTION.KEY=VALUE[,VALUE...]")
    parts, depth, quote, cur = [], 0, "", ""
    for ch in values:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        else:
            depth += ch == "["
            depth -= ch == "]"
        if ch == "," and depth == 0 and not quote:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    parts.append(cur)
    if any(not p.strip() for p in parts):
        raise ConfigError(f"--set {key}: empty value in {values!r}")
    return key, [parse_value(p.strip()) for p in parts]


def parse_seeds(text: str) -> list[int]:
    """``"0-99"``, ``"1,5,7"`` or ``"3"`` -> list of non-negative seeds."""
    seeds: list[int] = []
    try:
        for part in text.split(","):
            lo, sep, hi = part.strip().partition("-")
            if sep and int(hi) < int(lo):
                raise ConfigError(f"--seeds: the range {part.strip()!r} is empty (write low-high)")
            seeds.extend(range(int(lo), int(hi) + 1) if sep else [int(lo)])
    except ConfigError:
        raise
    except ValueError:
        raise ConfigError(f"--seeds: expected N, N-M or a comma list, got {text!r}") from None
    if not seeds or min(seeds) < 0:
        raise ConfigError(f"--seeds: expected non-negative seeds, got {text!r}")
    return seeds


def _set_dotted(data: dict, key: str, value) -> None:
    node = data
    parts = key.split(".")
    for p in parts[:-1]:
        nxt = node.setdefault(p, {})
        if not isinstance(nxt, dict):
            raise ConfigError(f"{key}: {p} is not a table")
        node = nxt
    node[parts[-1]] = value


@dataclass(frozen=True)
class Case:
    """One run of a sweep: its id, the overrides that define it and the full config dict."""

    case_id: int
    overrides: dict
    config: dict


def expand(base: dict | None = None, grid: dict | None = None,
           seeds: Sequence[int] = (0,)) -> list[Case]:
    """Every combination of the grid's values and the seeds, each validated.

    Raises :class:`ConfigError` naming the case and field before anything runs.
    """
    from .config import parse_config

    base = copy.deepcopy(base or {})
    grid = dict(grid or {})
    for key, values in grid.items():
        if not isinstance(values, (list, tuple)) or not values:
            raise ConfigError(f"grid.{key}: expected a non-empty list of values")
        if key == "simulation.seed":
            raise ConfigError("grid.simulation.seed: give seeds with `seeds`, not in the grid")
    seeds = list(seeds)
    if not seeds:
        raise ConfigError("seeds: expected at least one seed")
    keys = list(grid)
    cases = []
    for i, (combo, seed) in enumerate(itertools.product(
            itertools.product(*(grid[k] for k in keys)), seeds)):
        cfg = copy.deepcopy(base)
        overrides = dict(zip(keys, combo))
        for k, v in overrides.items():
            _set_dotted(cfg, k, v)
        _set_dotted(cfg, "simulation.seed", int(seed))
        try:
            parse_config(cfg)
        except ConfigError as exc:
            where = ", ".join(f"{k}={v!r}" for k, v in overrides.items()) or "base"
            raise ConfigError(f"case {i} ({where}): {exc}") from None
        cases.append(Case(i, {**overrides, "seed": int(seed)}, cfg))
    return cases


def run_case(config: dict) -> dict:
    """Simulate one config and return its metrics (runs in a worker process)."""
    from . import metrics
    from .config import build_scenario, parse_config
    from .sim import simulate

    cfg = parse_config(config)
    res = simulate(build_scenario(cfg))
    out = metrics.summary(res, cfg.metrics.t0)
    out["message"] = res.message
    return out


def _row(case: Case, outcome: dict) -> dict:
    row = {"case": case.case_id, **{k: json.dumps(v) if isinstance(v, (list, dict)) else v
                                    for k, v in case.overrides.items()}}
    row["status"] = outcome.get("status", "error")
    row["t_stop"] = outcome.get("t_stop", math.nan)
    for col in METRIC_COLUMNS:
        row[col] = outcome.get(col, math.nan)
    row["message"] = outcome.get("message", "")
    return row


@dataclass
class SweepResult:
    """Rows of a sweep (one dict per case, in case order) and where they were written."""

    rows: list = field(default_factory=list)
    out: Path | None = None

    @property
    def n_diverged(self) -> int:
        return sum(r["status"] != "ok" for r in self.rows)

    def to_dataframe(self):
        """The rows as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.rows)

    def aggregate(self, metric: str = "iae_x") -> list[dict]:
        """Per grid point: cases, cases ok, and mean, std, min and max of ``metric`` over the
        ok cases where it is finite (``<metric>_n`` of them)."""
        groups: dict = {}
        for r in self.rows:
            key = tuple((k, r[k]) for k in r if k not in ("case", "seed", "status", "t_stop",
                                                           "message") + METRIC_COLUMNS)
            groups.setdefault(key, []).append(r)
        out = []
        for key, rows in groups.items():
            ok = [r for r in rows if r["status"] == "ok"]
            vals = [r[metric] for r in ok if math.isfinite(r[metric])]
            n = len(vals)
            mean = sum(vals) / n if n else math.nan
            std = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1)) if n > 1 else math.nan
            out.append({**dict(key), "runs": len(rows), "ok": len(ok), f"{metric}_n": n,
                        f"{metric}_mean": mean,
                        f"{metric}_std": std, f"{metric}_min": min(vals, default=math.nan),
                        f"{metric}_max": max(vals, default=math.nan)})
        return out


def _done_cases(path: Path) -> dict[int, dict]:
    done = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut by an interruption; that case runs again
            done[int(row["case"])] = row
    return done


def _json_safe(row: dict) -> dict:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in row.items()}


def run_sweep(base: dict | None = None, *, grid: dict | None = None,
              seeds: Sequence[int] = (0,), out: Path | str | None = None,
              workers: int | None = None, executor: Executor | None = None,
              resume: bool = False, progress: Callable[[int, int], None] | None = None
              ) -> SweepResult:
    """Run every case of ``expand(base, grid, seeds)``.

    Parameters
    ----------
    base : dict, optional
        Config table (as read from TOML); default the paper scenario.
    grid : dict, optional
        Dotted key -> list of values; the sweep is their Cartesian product.
    seeds : sequence of int
        Seeds per grid point (Monte Carlo over the sensor noise).
    out : path, optional
        Folder for ``cases.jsonl`` and ``cases.csv``, appended as cases finish,
        and ``sweep.json`` (the definition).
    workers : int, optional
        Local worker processes; default the number of CPUs. 1 runs in this process.
    executor : concurrent.futures.Executor, optional
        Use this instead of local processes (e.g. a dask cluster's executor).
    resume : bool
        Skip the cases already in ``out/cases.jsonl``.
    progress : callable, optional
        Called with (cases finished, cases total).

    Returns
    -------
    SweepResult
    """
    cases = expand(base, grid, seeds)
    done: dict[int, dict] = {}
    jsonl = csv_path = None
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        jsonl, csv_path = out / "cases.jsonl", out / "cases.csv"
        definition = {"base": base or {}, "grid": grid or {}, "seeds": list(seeds)}
        defpath = out / "sweep.json"
        if resume:
            if defpath.exists() and json.loads(defpath.read_text()) != json.loads(
                    json.dumps(definition)):
                raise ConfigError(f"--resume: {out} holds a different sweep (base, grid or "
                                  f"seeds differ from {defpath}); use another --out or drop "
                                  f"--resume")
            done = _done_cases(jsonl)
        else:
            for p in (jsonl, csv_path):
                p.unlink(missing_ok=True)
        defpath.write_text(json.dumps(definition, indent=2))
    todo = [c for c in cases if c.case_id not in done]
    rows: dict[int, dict] = {k: v for k, v in done.items()}
    header = ["case", *(grid or {}).keys(), "seed", "status", "t_stop", *METRIC_COLUMNS,
              "message"]

    def record(case: Case, outcome: dict) -> None:
        row = _row(case, outcome)
        rows[case.case_id] = row
        if jsonl is not None:
            with jsonl.open("a") as f:
                f.write(json.dumps(_json_safe(row)) + "\n")
            new = not csv_path.exists()
            with csv_path.open("a", newline="") as f:
                w = csv.DictWriter(f, fieldnames=header, extrasaction="ignore")
                if new:
                    w.writeheader()
                w.writerow(row)
        if progress is not None:
            progress(len(rows), len(cases))

    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    if n_workers < 1:
        raise ConfigError(f"workers: expected a positive integer, got {workers}")
    if executor is None and (n_workers == 1 or len(todo) <= 1):
        for case in todo:
            record(case, _safe_run(case.config))
    else:
        own = executor is None
        pool = executor or ProcessPoolExecutor(max_workers=n_workers,
                                               mp_context=get_context("spawn"))
        try:
            futures = {pool.submit(_safe_run, c.config): c for c in todo}
            for fut in as_completed(futures):
                record(futures[fut], fut.result())
        finally:
            if own:
                pool.shutdown(cancel_futures=True)
    ordered = [rows[c.case_id] for c in cases]
    for r in ordered:  # rows read back from JSON carry None for NaN
        for k, v in r.items():
            if v is None and k in METRIC_COLUMNS + ("t_stop",):
                r[k] = math.nan
    return SweepResult(rows=ordered, out=out)


def _safe_run(config: dict) -> dict:
    """run_case, with an unexpected error recorded as the case's status instead of raised."""
    try:
        return run_case(config)
    except Exception as exc:  # noqa: BLE001 - a sweep records and goes on
        return {"status": "error", "message": f"{type(exc).__name__}: {exc}"}


def grid_from_sets(options: Iterable[str]) -> dict:
    """``--set`` options -> grid dict; a key given twice is an error."""
    grid: dict = {}
    for opt in options:
        key, values = parse_set(opt)
        if key in grid:
            raise ConfigError(f"--set {key}: given twice")
        grid[key] = values
    return grid
