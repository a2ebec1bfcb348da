"""Lines reduced to their pixel columns at save time: every extreme kept, the same pixels drawn."""

from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from auvtrack import plots
from auvtrack.plots import reduce
from auvtrack.plots.reduce import (
    DASH_COLUMNS_PER_PIXEL,
    MIN_POINTS_PER_COLUMN,
    _all_axes,
    _pixel_box,
    envelope_indices,
    reduced_lines,
)
from auvtrack.scenarios import paper
from auvtrack.sim import simulate

DPI = plots.DPI
# A pixel "differs" when a channel changes by more than a quarter of full scale: lighter
# changes are the antialiasing weights of a line's edge pixels (inside one column the
# reduced polyline spans the same pixels by a different sub-pixel path), which no reader
# sees; a heavier one is a stroke present in one drawing and missing in the other. At most
# 0.5 % of a figure's pixels may differ so; the figures here measure 0.00-0.06 %, and the
# stride decimation of the same series below 0.8 % and more.
DIFF_LEVEL = 64
MAX_DIFF_FRACTION = 0.005


@pytest.fixture(scope="module")
def run():
    # 30 s at 1 ms: 30,001 samples, more than four per pixel column of every axes
    return simulate(paper("proposed", duration=30.0))


def _noisy(n=90_001, seed=1):
    """A random walk with white noise on it and one spike of one sample."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 90.0, n)
    y = np.cumsum(rng.normal(size=n)) * 0.01 + 0.3 * rng.normal(size=n)
    y[n // 2] = 30.0
    return t, y


def _columns(px, y):
    """{pixel column: indices of the points in it} for consecutive points in one column."""
    col = np.floor(px).astype(int)
    cuts = np.flatnonzero(np.diff(col)) + 1
    return np.split(np.arange(len(y)), cuts)


def _rgba(fig, reduce: bool) -> np.ndarray:
    fig.set_dpi(DPI)  # what savefig does before it draws
    canvas = FigureCanvasAgg(fig)
    if reduce:
        with reduced_lines(fig, DPI) as n:
            assert n > 0
            canvas.draw()
    else:
        canvas.draw()
    return np.asarray(canvas.buffer_rgba()).astype(int)


def _differing(fig) -> float:
    """Fraction of the figure's pixels that differ visibly between full and reduced lines."""
    full = _rgba(fig, reduce=False)
    red = _rgba(fig, reduce=True)
    assert full.shape == red.shape
    return float((np.abs(full - red).max(axis=2) > DIFF_LEVEL).mean())


# --------------------------------------------------------------------------- the envelope
def test_envelope_keeps_every_columns_first_last_min_and_max():
    t, y = _noisy()
    # a non-uniform grid: steps from 0.2 to 1.8 times the mean
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.uniform(0.2, 1.8, size=t.size))
    px = 50.0 + (x - x[0]) / (x[-1] - x[0]) * 617.3
    idx = envelope_indices(px, y)
    assert np.all(np.diff(idx) > 0)  # a subsequence, in the original order
    assert idx[0] == 0 and idx[-1] == len(y) - 1
    assert len(idx) <= 4 * 619 and len(idx) < len(y) / 30
    kept = set(idx.tolist())
    assert y[idx].max() == y.max() == 30.0 and y[idx].min() == y.min()
    groups = _columns(px, y)
    assert len(groups) == 618
    for g in groups:
        assert {g[0], g[-1], g[np.argmin(y[g])], g[np.argmax(y[g])]} <= kept
    # and nothing else: at most four points per column
    assert len(idx) == sum(
        len({g[0], g[-1], g[np.argmin(y[g])], g[np.argmax(y[g])]}) for g in groups
    )


def test_envelope_keeps_the_order_of_min_and_max_within_a_column():
    px = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 1.1, 1.2, 1.3, 1.4, 1.5])
    y = np.array([0.0, 5.0, 1.0, -3.0, 2.0, 0.0, -4.0, 1.0, 6.0, 2.0])
    idx = envelope_indices(px, y)
    # column 0: max (1) before min (3); column 1: min (6) before max (8)
    assert idx.tolist() == [0, 1, 3, 4, 5, 6, 8, 9]


def test_a_gap_stays_a_gap():
    t, y = _noisy(n=20_001)
    y[5_000:7_500] = np.nan
    y[12_000] = np.inf
    px = t / t[-1] * 400.0
    idx = envelope_indices(px, y)
    yr = y[idx]
    nonfinite = ~np.isfinite(yr)
    # one point per gap, and the points on each side of it kept
    assert np.flatnonzero(nonfinite).size == 2
    assert {4_999, 5_000, 7_500, 11_999, 12_000, 12_001} <= set(idx.tolist())
    assert np.nanmax(yr[np.isfinite(yr)]) == np.max(y[np.isfinite(y)])


def test_a_path_that_turns_back_is_reduced_in_order():
    # x goes forth and back: only consecutive points in one column are merged
    s = np.linspace(0.0, 4.0 * np.pi, 40_001)
    x, y = np.sin(s), np.cos(3.0 * s)
    px = (x + 1.0) * 300.0
    idx = envelope_indices(px, y)
    assert np.all(np.diff(idx) > 0) and len(idx) < len(s) / 4
    for g in _columns(px, y):
        assert {g[0], g[-1], g[np.argmin(y[g])], g[np.argmax(y[g])]} <= set(idx.tolist())


# --------------------------------------------------------------------------- lines of a figure
def test_reduced_lines_reduce_to_the_axes_width_and_put_the_data_back():
    t, y = _noisy()
    fig, ax = plots.subplots(figsize=(8, 4))
    (line,) = ax.plot(t, y, lw=1.0)
    _, width = _pixel_box(ax, DPI)
    assert 600 < width < 700  # 8 in at 110 dpi, less the margins
    with reduced_lines(fig, DPI) as n:
        assert n == 1
        assert len(line.get_xdata()) <= 4 * (width + 1)
        assert line.get_ydata().max() == 30.0
    np.testing.assert_array_equal(line.get_xdata(), t)
    np.testing.assert_array_equal(line.get_ydata(), y)
    # at twice the dpi, twice the columns
    with reduced_lines(fig, 2 * DPI):
        assert 4 * width < len(line.get_xdata()) <= 8 * (width + 1)


def test_markers_steps_short_lines_and_axes_lines_are_left_alone():
    t, y = _noisy(n=30_001)
    fig, ax = plots.subplots(figsize=(8, 4))
    marked = ax.plot(t, y, "o", ms=1)[0]
    steps = ax.plot(t, y, drawstyle="steps-post")[0]
    _, width = _pixel_box(ax, DPI)
    m = int(MIN_POINTS_PER_COLUMN * width) - 10  # just too short to gain anything
    short = ax.plot(t[:m], y[:m])[0]
    level = ax.axhline(1.0)
    long_ = ax.plot(t, y)[0]
    with reduced_lines(fig, DPI) as n:
        assert n == 1
        assert len(long_.get_xdata()) < len(t) / 10
        assert len(marked.get_xdata()) == len(steps.get_xdata()) == len(t)
        assert len(short.get_xdata()) == m and len(level.get_xdata()) == 2


def test_the_pixel_box_is_where_agg_draws_the_axes_and_their_insets():
    fig, (ax, sq) = plots.subplots(1, 2, figsize=(8, 4))
    axi = ax.inset_axes((0.45, 0.5, 0.5, 0.42))
    sqi = sq.inset_axes((0.1, 0.1, 0.8, 0.3))
    for a in (sq, sqi):
        a.plot([0.0, 1.0], [0.0, 3.0])
        a.set_aspect("equal")  # drawn narrower than the place it was given
    fig.subplots_adjust(left=0.2, right=0.9)  # moves the parents after the insets were made
    axes = (ax, axi, sq, sqi)
    boxes = [_pixel_box(a, DPI) for a in axes]
    fig.set_dpi(DPI)
    FigureCanvasAgg(fig).draw()
    for a, (left, width) in zip(axes, boxes, strict=True):
        assert left == pytest.approx(a.bbox.x0, abs=1e-6)
        assert width == pytest.approx(a.bbox.width, abs=1e-6)
    assert sqi.bbox.width < 0.5 * sq.bbox.width
    assert set(_all_axes(fig)) == set(axes)


def test_an_inset_keeps_the_detail_of_its_own_window():
    t, y = _noisy()
    y[52_345] = -20.0  # a one-sample dip inside the zoom window only
    fig, ax = plots.subplots(figsize=(8, 4))
    ax.plot(t, y, lw=1.0)
    axi = ax.inset_axes((0.45, 0.5, 0.5, 0.42))
    (zoom,) = axi.plot(t, y, lw=0.8)
    axi.set_xlim(50.0, 55.0)
    left, width = _pixel_box(axi, DPI)
    with reduced_lines(fig, DPI) as n:
        assert n == 2
        tz, yz = zoom.get_xdata(), zoom.get_ydata()
        inside = (tz >= 50.0) & (tz <= 55.0)
        # the 5 s window holds 5,001 samples on ~300 columns: about four per column kept,
        # against about 30 per 5 s in the main axes
        assert 3 * width < inside.sum() <= 4 * (width + 1)
        assert -20.0 in yz
        px = left + (t - 50.0) / 5.0 * width
        for g in _columns(px, y):
            if left <= px[g[-1]] and px[g[0]] < left + width:  # a column of the window
                assert y[g].min() in yz and y[g].max() in yz
    assert len(zoom.get_xdata()) == len(t)


# --------------------------------------------------------------------------- the pixels
@pytest.mark.parametrize("grid", ["uniform", "non-uniform", "with gaps"])
def test_a_noisy_series_draws_the_same_pixels_and_a_stride_does_not(grid):
    t, y = _noisy()
    if grid == "non-uniform":  # 89,000 samples on the first half, 1,001 on the second
        # (fewer than four a column there: the reduction keeps every one)
        t = np.concatenate(
            [np.linspace(0.0, 45.0, 89_000, endpoint=False), np.linspace(45, 90, 1001)]
        )
    elif grid == "with gaps":
        y[20_000:26_000] = np.nan
        y[60_000] = np.nan
    fig, ax = plots.subplots(figsize=(8, 4))
    ax.plot(t, y, lw=1.0)
    ax.plot(t, np.sin(t), "--", lw=1.0)
    assert _differing(fig) < MAX_DIFF_FRACTION
    if grid != "uniform":
        return
    # the test can tell: keeping every 45th sample (the same ~2,000 points) loses the
    # spike and the noise's extremes, visibly
    fig2, ax2 = plots.subplots(figsize=(8, 4))
    ax2.plot(t, y, lw=1.0)
    full = _rgba(fig2, reduce=False)
    ax2.lines[0].set_data(t[::45], y[::45])
    strided = _rgba(fig2, reduce=False)
    assert (np.abs(full - strided).max(axis=2) > DIFF_LEVEL).mean() > MAX_DIFF_FRACTION


@pytest.mark.parametrize("style", ["--", ":", (0, (6, 2, 1, 2))])
def test_dashed_lines_are_reduced_finer_and_keep_their_dashes(style, monkeypatch):
    t = np.linspace(0.0, 90.0, 90_001)
    fig, ax = plots.subplots(figsize=(8, 4))
    (line,) = ax.plot(t, np.sin(t), ls=style, lw=1.0)
    _, width = _pixel_box(ax, DPI)
    with reduced_lines(fig, DPI) as n:
        assert n == 1 and 2 * width < len(line.get_xdata()) <= 4 * DASH_COLUMNS_PER_PIXEL * width
    assert _differing(fig) < MAX_DIFF_FRACTION
    # one column per pixel shortens the curve enough to shift the far dashes visibly
    monkeypatch.setattr(reduce, "DASH_COLUMNS_PER_PIXEL", 1)
    assert _differing(fig) > MAX_DIFF_FRACTION


@pytest.mark.parametrize(
    "name",
    ["path", "tracking_errors", "comprehensive_error", "inputs", "cost", "bellman_error"],
)
def test_run_figures_draw_the_same_pixels(run, name):
    # linear and log axes, insets over t >= 10 s and over the first 5 s, the x-y path
    # with its zoom on the start
    make = dict(plots.figures._run_figure_makers(run))[name]
    assert _differing(make()) < MAX_DIFF_FRACTION


def test_save_draws_reduced_lines_and_keeps_the_figure(run, tmp_path):
    fig = plots.errors_figure(run)
    drawn = []
    real = fig.savefig

    def spy(*args, **kw):  # what the figure holds while it is drawn
        drawn.append(max(len(line.get_xdata()) for a in _all_axes(fig) for line in a.get_lines()))
        return real(*args, **kw)

    fig.savefig = spy
    before = [line.get_ydata().copy() for a in _all_axes(fig) for line in a.get_lines()]
    path = plots.save(fig, tmp_path / "e.png")
    assert path.read_bytes()[:4] == b"\x89PNG"
    assert len(drawn) == 1 and drawn[0] < len(run.t) / 5
    after = [line.get_ydata() for a in _all_axes(fig) for line in a.get_lines()]
    assert max(len(a) for a in after) == len(run.t)
    for b, a in zip(before, after, strict=True):
        np.testing.assert_array_equal(a, b)


def test_every_figure_of_the_package_is_written_through_plots_save():
    src = Path(plots.__file__).resolve().parents[1]
    savefig = [p for p in src.rglob("*.py") if "savefig(" in p.read_text(encoding="utf-8")]
    assert [p.relative_to(src).as_posix() for p in savefig] == ["io/atomic.py"]
    callers = sorted(
        p.relative_to(src).as_posix()
        for p in src.rglob("*.py")
        if "save_figure(" in p.read_text(encoding="utf-8") and p.parent.name != "io"
    )
    assert callers == ["plots/figures.py"]
