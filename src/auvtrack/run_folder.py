"""``write_run``: every file of one run folder, the same for ``auvtrack run`` and the library.

A run folder holds a run's resolved config, figures, time series and metrics, so this module
sits in the runs layer, above :mod:`auvtrack.config` and :mod:`auvtrack.plots` (docs/design.md
§1): :mod:`auvtrack.io` below it only writes files and knows neither.

The time series are written in the formats the caller chooses (``save``, issue 20 item 2):
``npz`` (the default), ``mat``, ``parquet`` and ``csv``. Measured on the paper run (90 s at
1 ms, 90,001 samples, 22 MB of float64 for PID, 34 MB for the proposed controller, 2 cores):
``numpy.savez_compressed`` takes 2.1 s to make 16.8 MB of 22.3 MB (a smooth trajectory in
float64 deflates to 0.6-0.9 of its size), ``numpy.savez`` 0.08 s. So the ``.npz`` deflates
only the arrays where it pays (a sample of the array deflates to at most half: the time axis,
a saturated or constant channel) and stores the rest; the ``.mat`` is written uncompressed
(scipy compresses every variable or none: 3.3 s for 16.2 MB against 0.04 s for 22.3 MB).
Parquet (pyarrow, zstd) took 0.3 s for 23.1 MB and CSV (17 significant digits, exact) 3.8 s
for 55 MB. As written here, the paper run's ``.npz`` is 21.8 MB in 0.19 s (PID; the proposed
controller's 31.4 MB in 0.26 s, against 25.3 MB in 3.1 s fully compressed).
"""

from __future__ import annotations

import io
import json
import zipfile
import zlib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from . import plots
from ._validation import ConfigError
from .config import parse_config, resolved_toml
from .io import FolderLock, atomic_write, write_csv, write_json, write_text
from .metrics import band_of, rule_of, summary
from .sim.result import DIAG_PREFIX

__all__ = [
    "SAVE_FORMATS",
    "parse_save",
    "write_run",
    "run_summary",
    "submit_figures",
    "write_timeseries",
]

SAVE_FORMATS = ("npz", "mat", "parquet", "csv")
"""Formats of the time series a run folder can hold, as ``timeseries.<format>``."""

DEFAULT_SAVE = ("npz",)
"""What a run writes unless told: one file that :meth:`Result.load_npz` reads back."""

PARQUET_EXTRA = "pip install 'auvtrack[campaign]'"
"""The install that brings pyarrow, the optional dependency of ``parquet``."""

_RUN_FIGURES = plots.run_figures
"""The figures a :class:`~auvtrack.plots.background.FigureDrawer` draws: those of this
function; where a caller has replaced ``auvtrack.plots.run_figures``, write_run calls the
replacement itself."""

DEFLATE_PAYS = 0.5
"""An ``.npz`` member is deflated when a sample of it deflates to at most this fraction."""

NPZ_LEVEL = 1
"""zlib level of the ``.npz`` members deflated. What pays is the time axis and saturated or
constant channels: at level 1 the paper run's time axis deflates to 0.19 MB in 6 ms,
at the default level 6 to 0.22 MB in 25 ms."""


def parse_save(save, *, field: str = "save") -> tuple[str, ...]:
    """The formats of ``save`` (``"npz,mat"`` or a sequence), checked, in the order given.

    Raises :class:`~auvtrack.ConfigError` for an unknown format, and for ``parquet``
    without pyarrow (naming the install), before anything is simulated or written.
    """
    items = save.split(",") if isinstance(save, str) else list(save)
    out: list[str] = []
    for item in items:
        fmt = str(item).strip().lower().lstrip(".")
        if not fmt:  # "npz," or "npz,,mat": an empty item says nothing
            continue
        if fmt not in SAVE_FORMATS:
            raise ConfigError(
                f"{field}: unknown format {str(item).strip()!r}; expected a comma-separated "
                f"list of {', '.join(SAVE_FORMATS)}"
            )
        if fmt not in out:
            out.append(fmt)
    if not out:
        raise ConfigError(f"{field}: empty; give one or more of {', '.join(SAVE_FORMATS)}")
    if "parquet" in out:
        try:
            import pyarrow  # noqa: F401  # deferred: optional (auvtrack[campaign]), parquet only
        except ImportError:
            raise ConfigError(
                f"{field}: parquet needs pyarrow, which is not installed ({PARQUET_EXTRA}); "
                f"or choose npz, mat or csv"
            ) from None
    return tuple(out)


def _deflate_pays(arr: np.ndarray) -> bool:
    """Whether zlib shrinks ``arr`` to :data:`DEFLATE_PAYS` of its size, judged on 16 blocks
    of about 4 kB of rows spread over it (a level-1 pass over 64 kB: about 0.3 ms; the
    blocks are taken from the array as it is, a strided series is not copied whole)."""
    arr = np.asarray(arr)
    if arr.ndim == 0 or arr.size == 0:
        return False
    n = 16
    rows = max(1, 4096 // max(1, arr[0].nbytes))
    if arr.shape[0] > rows * n:
        starts = np.linspace(0, arr.shape[0] - rows, n).astype(np.int64)
        arr = np.concatenate([arr[s : s + rows] for s in starts])
    data = np.ascontiguousarray(arr).tobytes()
    return bool(data) and len(zlib.compress(data, 1)) <= DEFLATE_PAYS * len(data)


def _timeseries_arrays(result) -> dict:
    """Every series and diagnostic of ``result`` as :meth:`Result.save_npz` names them."""
    data = dict(result.series())
    for k, v in result.diagnostics.items():
        data[DIAG_PREFIX + k] = v
    return data


def _save_npz(result, path: Path) -> Path:
    """``result`` as :meth:`Result.save_npz` writes it (read back by :meth:`Result.load_npz`),
    each array deflated only where that pays (:func:`_deflate_pays`), atomically."""
    arrays = {**_timeseries_arrays(result), "meta": np.asarray(json.dumps(result.meta()))}
    with atomic_write(path, "wb") as fh, zipfile.ZipFile(fh, "w", allowZip64=True) as zf:
        for name, value in arrays.items():
            arr = np.asanyarray(value)
            info = zipfile.ZipInfo(name + ".npy", date_time=(1980, 1, 1, 0, 0, 0))
            if _deflate_pays(arr):  # a few small members: deflated whole, at NPZ_LEVEL
                data = io.BytesIO()
                np.lib.format.write_array(data, arr, allow_pickle=False)
                zf.writestr(info, data.getbuffer(), zipfile.ZIP_DEFLATED, NPZ_LEVEL)
                continue
            info.compress_type = zipfile.ZIP_STORED
            with zf.open(info, "w", force_zip64=True) as member:
                np.lib.format.write_array(member, arr, allow_pickle=False)
    return path


def _save_mat(result, path: Path) -> Path:
    """``result`` as :meth:`Result.save_mat` names it, uncompressed (see the module), atomically."""
    from scipy.io import savemat  # deferred: scipy.io only when a .mat file is written

    data = _timeseries_arrays(result)
    data["status"] = result.status
    data["meta_json"] = json.dumps(result.meta())
    with atomic_write(path, "wb") as fh:
        savemat(fh, data, do_compression=False)
    return path


def _save_parquet(result, path: Path) -> Path:
    """:meth:`Result.columns` as a Parquet table (zstd), units in the schema's metadata."""
    import pyarrow as pa  # deferred: optional (auvtrack[campaign]), parquet only
    import pyarrow.parquet as pq  # deferred: optional (auvtrack[campaign]), parquet only

    table = pa.table(result.columns())
    meta = {"units": json.dumps(result.units), "meta": json.dumps(result.meta())}
    table = table.replace_schema_metadata(meta)
    with atomic_write(path, "wb") as fh:
        pq.write_table(table, fh, compression="zstd")
    return path


def _save_csv(result, path: Path) -> Path:
    """:meth:`Result.columns` as CSV: one header line, 17 significant digits (exact)."""
    columns = result.columns()
    table = np.column_stack([np.asarray(c, dtype=float) for c in columns.values()])
    with atomic_write(path, "w", newline="") as fh:
        fh.write(",".join(columns) + "\n")
        np.savetxt(fh, table, fmt="%.17g", delimiter=",")
    return path


_WRITERS = {"npz": _save_npz, "mat": _save_mat, "parquet": _save_parquet, "csv": _save_csv}


def write_timeseries(result, out, save=DEFAULT_SAVE) -> list[Path]:
    """Write ``result``'s time series into the folder ``out`` as ``timeseries.<format>`` for
    each format of ``save`` (see :func:`parse_save`); returns the paths written."""
    out = Path(out)
    return [_WRITERS[fmt](result, out / f"timeseries.{fmt}") for fmt in parse_save(save)]


def submit_figures(result, out, drawer):
    """Hand ``result`` to ``drawer`` (a :class:`~auvtrack.plots.background.FigureDrawer`, or
    None) to draw its figures into the folder ``out`` from now on; returns the drawer to
    wait on, or None: the figures are then drawn by :func:`write_run` itself.

    The drawer draws the package's own :func:`auvtrack.plots.run_figures`; where a caller
    has replaced it, the replacement is called by :func:`write_run`, here. A drawer that
    has its result already is returned as it is (``auvtrack run`` submits as soon as the
    run has simulated, before its summary).
    """
    if drawer is None or plots.run_figures is not _RUN_FIGURES:
        return None
    if not drawer.submitted:
        drawer.submit(result, out)
    return drawer


def run_summary(result, *, t0: float = 10.0, name: str | None = None, metrics_section=None) -> dict:
    """One flat row of a run: scenario, controller, status and every metric
    (:func:`auvtrack.metrics.summary` from ``t0``), and the stop message.

    ``metrics_section`` (a config's ``[metrics]``, or a mapping) gives the settling band
    and the verdict's thresholds; default the declared defaults."""
    label = name if name is not None else str(result.settings.get("name", ""))
    sec = {} if metrics_section is None else metrics_section
    return {
        "scenario": label,
        "controller": result.controller,
        **summary(result, t0=t0, rule=rule_of(sec), settling_band=band_of(sec)),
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
    save=DEFAULT_SAVE,
    summary: dict | None = None,
    drawer=None,
) -> list[Path]:
    """Write one run into the folder ``out`` and return the paths written.

    Files: ``metrics.json`` (strict JSON, NaN as null) and ``metrics.csv``
    (one row; :func:`run_summary`, plus ``saved``: the formats of the time
    series written), ``timeseries.<format>`` for each format of ``save``
    (``npz`` as :meth:`Result.save_npz` writes it, deflated where that pays;
    ``mat`` as :meth:`Result.save_mat`; ``parquet`` and ``csv`` the columns of
    :meth:`Result.columns`), ``config.toml`` (the resolved config, every key,
    when ``config`` is given) and the PNG figures of
    :func:`auvtrack.plots.run_figures` (unless ``figures=False``). Every file is
    replaced atomically, and the folder is locked while they are written (a
    second writer is refused with :class:`~auvtrack.io.FolderInUse`); a
    ``timeseries.<format>`` of a format not in ``save`` (an earlier run's) is
    deleted.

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
    save : str or sequence of str
        Formats of the time series: any of ``"npz"``, ``"mat"``, ``"parquet"``
        (needs pyarrow) and ``"csv"``, as a sequence or ``"npz,mat"``; default
        ``("npz",)``. Checked before anything is written.
    summary : dict, optional
        The run's :func:`run_summary` when the caller has computed it already (with the
        same ``t0``, name and ``[metrics]``), so that it is not computed twice; default:
        computed here.
    drawer : auvtrack.plots.background.FigureDrawer, optional
        Processes forked before the run (``auvtrack run`` starts them) that draw the
        figures while the other files are written here: the same files as drawn here.
        Default (and where ``auvtrack.plots.run_figures`` has been replaced): the
        figures are drawn in this process.

    Raises
    ------
    auvtrack.plots.background.FigureFailed
        With ``drawer``: a figure could not be drawn, each such figure named (the other
        files are written).
    """
    formats = parse_save(save)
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
        sec = cfg.metrics if cfg is not None else None
        if summary is None:
            summary = run_summary(result, t0=t0, name=name, metrics_section=sec)
        summ = {**summary, "saved": ",".join(formats)}
        drawer = submit_figures(result, out, drawer) if figures else None
        written = [write_json(out / "metrics.json", summ), write_csv(out / "metrics.csv", [summ])]
        if cfg is not None:
            written.append(write_text(out / "config.toml", resolved_toml(cfg)))
        try:
            if drawer is not None:
                series = write_timeseries(result, out, formats)
                written += drawer.wait()
                written += series
            else:
                written += _draw_and_save(result, out, formats, figures)
        finally:
            # a format left out this time: the earlier run's file would pass for this run's
            # (also when a figure failed: the series written are this run's)
            for fmt in SAVE_FORMATS:
                if fmt not in formats:
                    (out / f"timeseries.{fmt}").unlink(missing_ok=True)
    return written


def _draw_and_save(result, out: Path, formats, figures: bool) -> list[Path]:
    """The figures drawn here (if ``figures``) while a thread writes the time series:
    their paths, then the series'."""
    written: list[Path] = []
    # zlib and file writes release the GIL: write the time series while the figures are drawn
    with ThreadPoolExecutor(max_workers=1) as pool:
        saves = pool.submit(write_timeseries, result, out, formats)
        try:
            if figures:
                written += list(plots.run_figures(result, out))
        finally:
            # wait for the saves; their error (a full disk) is raised after the figures'
            error = saves.exception()
        if error is not None:
            raise error
        written += saves.result()
    return written
