"""Lines reduced to what the pixel columns of their axes can show, at the time a figure is saved.

A run records 90,001 samples per series; an axes 700 pixels wide can show, in each
pixel column, only the vertical span the line covers there and where it enters and
leaves it. :func:`reduced_lines` replaces the data of every long line of a figure by
the first, lowest, highest and last point of each run of consecutive points that fall
in one pixel column of the line's own axes (the M4 aggregation of Jugel et al., "M4: a
visualization-oriented time series data aggregation", VLDB 2014), draws, and puts the
full data back. Kept points stay in their original order, so the reduced polyline is
a subsequence of the original that touches every extreme of every column: peaks are
never lost and the rasterised line differs from the full one only by antialiasing.

Every axes reduces over its own x-window at the save dpi, so an inset or a zoom keeps
the detail of its window; a figure built and saved by hand (``fig.savefig``) or shown
interactively keeps all its data.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

import numpy as np

MIN_POINTS_PER_COLUMN = 4
"""A line is reduced only when it has at least this many points per pixel column of its
axes: M4 keeps up to four per column, so a shorter line would gain nothing."""

DASH_COLUMNS_PER_PIXEL = 8
"""A dashed or dotted line is reduced over this many columns per pixel. Its dashes are
laid along the path's length, and one point per pixel column shortens a smooth curve
by about 0.04 % (3 px over the 8,800 px of a 90 s sine at 110 dpi), enough to shift the
dashes at its far end by half a period; at eight per pixel the shift is invisible."""


def envelope_indices(px, y) -> np.ndarray:
    """Indices of the points that draw the same polyline at one-pixel column width.

    Parameters
    ----------
    px : (n,) float
        Horizontal position of each point in display pixels (any order: the points
        are grouped only while consecutive points stay in one column).
    y : (n,) float
        Vertical value of each point, in data units or pixels (only its order matters
        within a column, so any increasing or decreasing scale gives the same result).

    Returns
    -------
    (m,) int, increasing
        For each maximal run of consecutive finite points in one pixel column
        (``floor(px)``), its first, last, lowest and highest point (the first of equal
        values); for each run of non-finite points (a gap), its first point, so the gap
        stays a gap. Always contains 0 and n - 1.
    """
    px = np.asarray(px, dtype=float)
    y = np.asarray(y, dtype=float)
    n = y.shape[0]
    if n <= 2:
        return np.arange(n)
    col = np.floor(px)
    finite = np.isfinite(col)
    finite &= np.isfinite(y)
    gaps = not finite.all()
    if gaps:
        # every non-finite point gets the same key, so a gap of any length is one group
        col[~finite] = -np.inf
        y = np.where(finite, y, 0.0)
    start = np.empty(n, dtype=bool)
    start[0] = True
    np.not_equal(col[1:], col[:-1], out=start[1:])
    starts = np.flatnonzero(start)
    counts = np.diff(starts, append=n)
    keep = [starts, starts + counts - 1, np.array([0, n - 1])]
    if gaps:
        keep[1] = keep[1][finite[starts]]
    index = np.arange(n)
    for extreme in (np.minimum, np.maximum):
        hit = y == np.repeat(extreme.reduceat(y, starts), counts)
        if gaps:
            hit &= finite
        # the first hit of each group (a saturated input hits many times); n where none
        first = np.minimum.reduceat(np.where(hit, index, n), starts)
        keep.append(first[first < n])
    return np.unique(np.concatenate(keep))


def _pixel_box(ax, dpi: float) -> tuple[float, float] | None:
    """(left edge, width) of ``ax`` in display pixels when its figure is drawn at ``dpi``,
    or None when its place is known only while drawing.

    Placed as its draw places it: an inset by its locator (its parent may have moved
    since it was made), then shrunk to its aspect ratio, if fixed."""
    fig = ax.figure  # the (Sub)Figure it is on (get_figure(root=False) needs matplotlib 3.10)
    locator = ax.get_axes_locator()
    try:
        ax.apply_aspect(locator(ax, None) if locator is not None else None)
    except (AttributeError, TypeError):
        return None  # a locator that needs the renderer (mpl_toolkits' anchored ones)
    box = ax.get_position().transformed(fig.transSubfigure)
    scale = dpi / fig.dpi
    return box.x0 * scale, box.width * scale


def _columns_per_pixel(line, ax) -> int | None:
    """How finely ``line`` may be reduced: columns per pixel, or None to leave it alone."""
    if line.get_transform() is not ax.transData:
        return None  # axhline and friends: x in axes coordinates, two points
    if line.get_marker() not in (None, "", " ", "None", "none"):
        return None  # every marker is a point the reader sees
    if line.get_drawstyle() != "default":
        return None  # a step plot's corners are drawn between points
    style = line.get_linestyle()
    if style in ("-", "solid"):
        return 1
    if style in ("None", "none", " ", ""):
        return None  # no line: nothing to gain
    return DASH_COLUMNS_PER_PIXEL


def _floats(values) -> np.ndarray:
    """``values`` as a flat float array, masked entries NaN (as matplotlib draws them)."""
    if np.ma.isMaskedArray(values):
        return np.ma.filled(values.astype(float), np.nan).ravel()
    return np.asarray(values, dtype=float).ravel()


def reduce_line(line, ax, dpi: float) -> bool:
    """Replace the data of ``line`` by its pixel-column envelope in ``ax`` at ``dpi``.

    Returns whether the line was reduced. Lines with markers, step plots, lines with
    fewer than :data:`MIN_POINTS_PER_COLUMN` points per column and lines not in data
    coordinates are left alone; dashed and dotted lines are reduced over
    :data:`DASH_COLUMNS_PER_PIXEL` columns per pixel. The caller puts the original data back
    (:func:`reduced_lines` does).
    """
    placed = _pixel_box(ax, dpi)
    if placed is None:
        return False
    left, width = placed
    per_pixel = _columns_per_pixel(line, ax)
    if per_pixel is None:
        return False
    xo, yo = line.get_xdata(orig=True), line.get_ydata(orig=True)
    if np.size(xo) < MIN_POINTS_PER_COLUMN * per_pixel * max(math.ceil(width), 1):
        return False
    try:
        # the original data converted as the line's draw converts it, without making
        # the line rebuild its path from the full data
        x = _floats(line.convert_xunits(xo))
        y = _floats(line.convert_yunits(yo))
    except (TypeError, ValueError):
        return False  # data the unit machinery converts in ways not ours to guess
    if x.shape != y.shape or np.ndim(xo) != 1:
        return False
    x0, x1 = ax.get_xlim()
    if ax.get_xscale() != "linear":
        scale = ax.xaxis.get_transform()
        x0, x1 = scale.transform(np.array([x0, x1], dtype=float))
        with np.errstate(invalid="ignore", divide="ignore"):
            sx = scale.transform(x)
        if np.any(np.isfinite(x) & ~np.isfinite(sx)):
            return False  # x <= 0 on a log axis: matplotlib's clipping, not ours to imitate
        x = sx
    if not (np.isfinite(x0) and np.isfinite(x1)) or x0 == x1:
        return False
    px = x - x0
    px *= width / (x1 - x0)
    px += left
    # everything left (right) of the window is one column: invisible but for the segment
    # that crosses into the window, which keeps its end points
    np.clip(px, left - 1.0, left + width + 1.0, out=px)
    if per_pixel != 1:
        px *= per_pixel
    idx = envelope_indices(px, y)
    if idx.shape[0] >= x.shape[0]:
        return False
    line.set_data(np.asarray(xo)[idx], np.asarray(yo)[idx])
    return True


def _all_axes(fig) -> Iterator:
    """Every axes of ``fig``: its own, their insets (child axes) and those of subfigures."""
    stack = list(fig.axes)
    for sub in getattr(fig, "subfigs", ()):
        stack.extend(_all_axes(sub))
    seen = set()
    while stack:
        ax = stack.pop()
        if id(ax) in seen:
            continue
        seen.add(id(ax))
        yield ax
        stack.extend(getattr(ax, "child_axes", ()))


@contextlib.contextmanager
def reduced_lines(fig, dpi: float):
    """While the block runs, every long line of ``fig`` holds only what ``dpi`` can show.

    Each rectilinear axes (insets included) reduces its lines over its own current
    x-window and pixel width with :func:`reduce_line`; on exit every line gets back the
    data it had, so the figure is unchanged for whoever holds it. The view limits are
    settled (autoscaled from the full data) before any line is reduced.

    Yields
    ------
    int
        The number of lines reduced.
    """
    changed = []
    try:
        for ax in _all_axes(fig):
            if ax.name != "rectilinear":
                continue  # polar, 3-D, ...: pixel columns are not along x
            ax.get_xlim(), ax.get_ylim()  # autoscale now, from the full data
            for line in ax.get_lines():
                orig = (line.get_xdata(orig=True), line.get_ydata(orig=True))
                if reduce_line(line, ax, dpi):
                    changed.append((line, orig))
        yield len(changed)
    finally:
        for line, (x, y) in changed:
            line.set_data(x, y)
