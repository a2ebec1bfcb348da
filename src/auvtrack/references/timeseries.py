"""A recorded track (CSV of t, x, y, psi) as a reference, differentiated by smoothing splines."""

from __future__ import annotations

import csv
import functools
import math
import os
from dataclasses import dataclass, field

import numpy as np

from .._validation import ConfigError
from ..io import NotReadable, read_regular
from .base import MAX_POSITION, Reference, ReferenceSample

MAX_TRACK_BYTES = 256 * 2**20
"""Largest CSV track read (256 MiB, millions of rows)."""

MIN_ROWS = 5  # make_smoothing_spline needs at least 5 points
_COLUMNS = ("t", "x", "y")
# Largest |value| of a column, in the column's unit: x, y as waypoints; t up to 1e13 s
# takes a logger's epoch clock in seconds or milliseconds; psi up to 1e5 rad (16 000
# turns, unwrapped). Beyond them the splines' sums of squares overflow (1e300: warnings,
# then a run that "diverged").
_MAX_ABS = {
    "t": 1e13,
    "x": MAX_POSITION,
    "y": MAX_POSITION,
    "psi": 1e5,
    "psi_deg": 1e5 * 180 / math.pi,
}


def _fail(path, msg: str):
    raise ConfigError(f"reference.path: {path}: {msg}")


def read_track(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a track CSV.

    The first line that is neither blank nor a ``#`` comment is the header. It must name
    the columns ``t`` [s], ``x`` [m], ``y`` [m] and either ``psi`` [rad] or ``psi_deg``
    [deg] (any order, any case; other columns are ignored).

    Returns
    -------
    t : (n,)
        Times [s] as written, strictly increasing.
    eta : (n, 3)
        x, y [m], psi [rad] (converted from degrees when the column is ``psi_deg``).

    Raises
    ------
    ConfigError
        ``reference.path: <file>: <reason>``: unreadable file, a line that is not CSV,
        missing column, a cell that is not a finite number or beyond its bound (|x|,
        |y| <= 1e7 m, |t| <= 1e13 s, |psi| <= 1e5 rad), fewer than 5 rows, or a time
        column that does not increase strictly.
    """
    try:  # a regular file only: a FIFO would block the read forever
        text = read_regular(path, max_bytes=MAX_TRACK_BYTES).decode("utf-8-sig")
    except FileNotFoundError:
        _fail(path, "no such file")
    except (IsADirectoryError, NotReadable) as exc:
        reason = "is a directory" if isinstance(exc, IsADirectoryError) else str(exc)
        _fail(path, f"{reason}, expected a CSV file")
    except UnicodeDecodeError as exc:
        _fail(path, f"not UTF-8 text ({exc.reason})")
    except OSError as exc:
        _fail(path, f"cannot read ({exc.strerror})")
    lines = [
        (i + 1, ln)
        for i, ln in enumerate(text.splitlines())
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        _fail(path, "empty, expected a header t, x, y, psi and rows")
    reader = csv.reader([ln for _, ln in lines])
    try:
        rows = list(reader)
    except csv.Error as exc:  # e.g. a field over csv's limit of 131072 characters
        _fail(path, f"line {lines[reader.line_num - 1][0]}: not a CSV row ({exc})")
    header = [h.strip().lower() for h in rows[0]]
    heading = "psi" if "psi" in header else "psi_deg"
    for name in _COLUMNS + (heading,):
        if name not in header:
            _fail(
                path,
                f"line {lines[0][0]}: header {rows[0]!r} has no column {name!r} "
                f"(expected t, x, y and psi [rad] or psi_deg [deg])",
            )
    cols = [header.index(c) for c in _COLUMNS + (heading,)]
    data = np.empty((len(rows) - 1, 4))
    for r, (row, (lineno, _)) in enumerate(zip(rows[1:], lines[1:], strict=False)):
        for c, (name, j) in enumerate(zip(_COLUMNS + (heading,), cols, strict=True)):
            cell = row[j].strip() if j < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                _fail(path, f"line {lineno}, column {name}: expected a number, got {cell!r}")
            if not math.isfinite(value):
                _fail(path, f"line {lineno}, column {name}: must be finite, got {cell!r}")
            if abs(value) > _MAX_ABS[name]:
                _fail(
                    path,
                    f"line {lineno}, column {name}: at most {_MAX_ABS[name]:.6g} in "
                    f"magnitude, got {cell[:40]!r}",
                )
            data[r, c] = value
    if data.shape[0] < MIN_ROWS:
        _fail(
            path, f"expected at least {MIN_ROWS} rows for a smoothing spline, got {data.shape[0]}"
        )
    t = data[:, 0]
    step = np.diff(t)
    if np.any(step <= 0):
        k = int(np.argmax(step <= 0))
        _fail(
            path,
            f"line {lines[k + 2][0]}: time column t must increase strictly, got "
            f"t = {float(t[k + 1])!r} after {float(t[k])!r}",
        )
    eta = data[:, 1:].copy()
    if heading == "psi_deg":
        eta[:, 2] = np.deg2rad(eta[:, 2])
    return t, eta


def _smoothing(value):
    if isinstance(value, str):
        if value != "gcv":
            raise ConfigError(
                f'reference.smoothing: expected "gcv" or a number >= 0, got {value!r}'
            )
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f'reference.smoothing: expected "gcv" or a number >= 0, got {value!r}')
    if not math.isfinite(value) or value < 0:
        raise ConfigError(f"reference.smoothing: must be a finite number >= 0, got {value!r}")
    return float(value)


def _fit(path: str, lam: float | None):
    """Splines (value, first, second derivative) of x, y, unwrapped psi; span; first time."""
    t, eta = read_track(path)
    eta[:, 2] = np.unwrap(eta[:, 2])
    t_rel = t - t[0]
    # deferred: scipy.interpolate costs every process ~0.4 s at import, and most never read a track
    from scipy.interpolate import make_smoothing_spline

    splines = [make_smoothing_spline(t_rel, eta[:, i], lam=lam) for i in range(3)]
    fits = tuple((s, s.derivative(1), s.derivative(2)) for s in splines)
    return fits, float(t_rel[-1]), float(t[0])


@functools.lru_cache(maxsize=16)
def _fit_cached(path: str, stamp: tuple, lam: float | None):
    return _fit(path, lam)


def _fit_file(path: str, lam: float | None):
    """:func:`_fit`, cached per file version: choosing lam by GCV costs about 1 ms per row
    and column, and a sweep builds the same reference for every case."""
    try:
        st = os.stat(path)
    except OSError:
        return _fit(path, lam)  # raises the one-line error of read_track
    return _fit_cached(os.path.abspath(path), (st.st_mtime_ns, st.st_size, st.st_ino), lam)


@dataclass(frozen=True)
class CsvReference(Reference):
    """A recorded track, smoothed and differentiated by cubic smoothing splines.

    Each of x, y and psi (unwrapped first, so a track crossing +-180 deg stays
    continuous) is fitted by the cubic smoothing spline of
    ``scipy.interpolate.make_smoothing_spline``, which minimises
    sum (y_i - f(t_i))^2 + lam * integral f''(t)^2 dt. The reference is the spline and
    its first two analytic derivatives: eta_d, eta_d' continuous, eta_d'' continuous and
    piecewise linear. The spline is natural, so eta_d'' tends to 0 at the first and last
    rows whatever the data do there.

    Time: the run's t = 0 is the first row (t is shifted by its first value, so a
    logger's clock works as is); the track is defined for 0 <= t <= :attr:`span`. A run
    longer than the span is refused (:meth:`check_horizon`), and so is evaluation
    outside it: holding the last point would make the reference stop dead, a jump in
    velocity the spline does not have.

    Parameters
    ----------
    path : str or path-like
        CSV file, see :func:`read_track` for its format. Relative to the working
        directory here; in a TOML config, relative to the config file's folder.
    smoothing : "gcv" or float
        ``lam`` of every column. ``"gcv"`` (default) picks it per column by generalised
        cross-validation (Craven and Wahba 1979, the scipy default): no noise level to
        guess, and nearly interpolating when the data are exact. ``0`` interpolates.
    """

    path: str
    smoothing: float | str = "gcv"
    name = "csv"
    # built by __post_init__ from the file: per column (x, y, psi) the smoothing spline and
    # its first two derivatives; the covered duration [s] and the CSV's first time [s]
    _fits: tuple = field(init=False, repr=False, compare=False)
    _span: float = field(init=False, repr=False, compare=False)
    _start: float = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "path", str(self.path))
        fits, span, start = _fit_file(self.path, _smoothing(self.smoothing))
        object.__setattr__(self, "_fits", fits)
        object.__setattr__(self, "_span", span)
        object.__setattr__(self, "_start", start)

    @property
    def span(self) -> float:
        """Duration covered by the track [s] (last minus first time)."""
        return self._span

    @property
    def start_time(self) -> float:
        """The CSV's first time [s]; the run's t = 0 is this row."""
        return self._start

    def check_horizon(self, duration: float) -> None:
        if duration > self._span * (1 + 1e-12):
            raise ConfigError(
                f"reference.path: {self.path} covers {self._span:g} s, less than "
                f"the run's duration {duration:g} s (simulation.duration); "
                f"shorten the run or extend the track"
            )

    def evaluate(self, t) -> ReferenceSample:
        t = np.asarray(t, dtype=np.float64)
        slack = 1e-12 * max(self._span, 1.0)
        if t.size and (t.min() < -slack or t.max() > self._span + slack):
            raise ConfigError(
                f"reference.path: {self.path} covers 0 <= t <= {self._span:g} s, "
                f"asked for t = {t.min():g} to {t.max():g} s"
            )
        cols = [[f(t) for f in fit] for fit in self._fits]
        return ReferenceSample(*(np.stack([c[k] for c in cols], 1) for k in range(3)))
