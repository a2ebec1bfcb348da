"""``write_run``: every file of one run folder, the same for ``auvtrack run`` and the library.

A run folder holds a run's resolved config, figures, time series and metrics, so this module
sits in the runs layer, above :mod:`auvtrack.config` and :mod:`auvtrack.plots` (docs/design.md
§1): :mod:`auvtrack.io` below it only writes files and knows neither.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from . import plots
from .config import parse_config, resolved_toml
from .io import FolderLock, write_csv, write_json, write_text
from .metrics import summary

__all__ = ["write_run", "run_summary"]


def run_summary(result, *, t0: float = 10.0, name: str | None = None) -> dict:
    """One flat row of a run: scenario, controller, status and every metric
    (:func:`auvtrack.metrics.summary` from ``t0``), and the stop message."""
    label = name if name is not None else str(result.settings.get("name", ""))
    return {
        "scenario": label,
        "controller": result.controller,
        **summary(result, t0=t0),
        "message": result.message,
    }


def write_run(
    result,
    out,
    *,
    config=None,
    t0: float | None = None,
    figures: bool = True,
    name: str | None = None,
) -> list[Path]:
    """Write one run into the folder ``out`` and return the paths written.

    Files: ``metrics.json`` (strict JSON, NaN as null) and ``metrics.csv``
    (one row; :func:`run_summary`), ``timeseries.npz`` and ``timeseries.mat``
    (:meth:`Result.save_npz` / :meth:`Result.save_mat`), ``config.toml`` (the
    resolved config, every key, when ``config`` is given) and the PNG figures of
    :func:`auvtrack.plots.run_figures` (unless ``figures=False``). Every file is
    replaced atomically, and the folder is locked while they are written (a
    second writer is refused with :class:`~auvtrack.io.FolderInUse`).

    Parameters
    ----------
    result : Result
    out : path-like
        Output folder, created if missing.
    config : Config or dict, optional
        The config that produced the run; gives ``config.toml``, the IAE start
        ``metrics.t0`` and the scenario name.
    t0 : float, optional
        IAE start [s] of the metrics; default ``config.metrics.t0``, else 10 s.
    figures : bool
        Draw the figures.
    name : str, optional
        Scenario label in the metrics; default ``config.simulation.name`` or the
        result's settings.
    """
    cfg = None
    if config is not None:
        cfg = parse_config(config)
    if t0 is None:
        # a parsed config has metrics.t0 resolved (never None)
        t0 = cfg.metrics.t0 if cfg is not None and cfg.metrics.t0 is not None else 10.0
    if name is None and cfg is not None:
        name = cfg.simulation.name
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with FolderLock(out, what="writing a run"):
        summ = run_summary(result, t0=t0, name=name)
        written = [write_json(out / "metrics.json", summ), write_csv(out / "metrics.csv", [summ])]
        if cfg is not None:
            written.append(write_text(out / "config.toml", resolved_toml(cfg)))
        # zlib releases the GIL: compress the time series while the figures are drawn
        with ThreadPoolExecutor(max_workers=2) as pool:
            saves = [
                pool.submit(result.save_npz, out / "timeseries.npz"),
                pool.submit(result.save_mat, out / "timeseries.mat"),
            ]
            try:
                if figures:
                    written += list(plots.run_figures(result, out))
            finally:
                # wait for both saves; the first error (a full disk) is raised after them
                errors = [f.exception() for f in saves]
            for err in errors:
                if err is not None:
                    raise err
            written += [f.result() for f in saves]
    return written
