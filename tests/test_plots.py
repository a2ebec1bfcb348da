"""Figures: run_figures writes PNGs; paper figures are labelled; helpers are exact."""

import dataclasses

import numpy as np
import pytest
from matplotlib.figure import Figure

from auvtrack import plots
from auvtrack.scenarios import paper
from auvtrack.sim import simulate

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def short_run():
    return simulate(paper("proposed", duration=3.0))


def test_run_figures_writes_pngs(short_run, tmp_path):
    paths = plots.run_figures(short_run, tmp_path)
    names = {p.stem for p in paths}
    assert {
        "path",
        "tracking_errors",
        "error_derivatives",
        "comprehensive_error",
        "velocities",
        "inputs",
        "weight_norms",
        "cost",
        "bellman_error",
    } <= names
    for p in paths:
        assert p.parent == tmp_path
        data = p.read_bytes()
        assert data[:8] == PNG_MAGIC
        assert 5_000 < len(data) < 400_000  # drawn, and small at ~110 dpi


def test_run_figures_of_pid_have_no_internals(tmp_path):
    res = simulate(paper("pid", duration=3.0))
    names = {p.stem for p in plots.run_figures(res, tmp_path)}
    assert names == {
        "path",
        "tracking_errors",
        "error_derivatives",
        "comprehensive_error",
        "velocities",
        "inputs",
    }


def test_estimates_figure_draws_only_what_the_controller_has():
    res = simulate(paper("b-orl", duration=3.0))
    fig = plots.observer_figure(res)  # f_hat from the identifier, no m_hat
    labels = [a.get_ylabel() for a in fig.axes]
    assert len(labels) == 1 and "hat f" in labels[0]
    assert all(np.isfinite(line.get_ydata()).any() for a in fig.axes for line in a.get_lines())
    full = plots.observer_figure(simulate(paper("proposed", duration=1.0)))
    assert len(full.axes) == 2
    with pytest.raises(ValueError, match="pid.*none of"):
        plots.cost_figure(simulate(paper("pid", duration=1.0)))


def test_run_figures_skips_all_nan_signals(short_run, tmp_path):
    nan = np.full_like(short_run.wa_norm, np.nan)
    diags = {**short_run.diagnostics, "wa_norm": nan, "wc_norm": nan, "J_hat": nan, "e_c": nan}
    res = dataclasses.replace(short_run, diagnostics=diags)
    names = {p.stem for p in plots.run_figures(res, tmp_path)}
    assert "weight_norms" not in names and "cost" not in names and "bellman_error" not in names
    assert "tracking_errors" in names and "inputs" in names and "estimates" in names


def test_paper_figures_skip_what_the_run_lacks(tmp_path):
    pid = simulate(paper("pid", duration=1.0))
    paths = plots.paper_figures({"Proposed": pid}, {}, tmp_path)
    stems = {p.stem for p in paths}
    assert "fig07_control_input" in stems
    assert not stems & {"fig08_weight_norms", "fig09_cost", "fig10_bellman_error"}


def test_desired_body_velocity_is_tangent_speed(short_run):
    nud = plots.desired_body_velocity(short_run)
    speed = np.hypot(short_run.eta_d_dot[:, 0], short_run.eta_d_dot[:, 1])
    # psi_d is the tangent heading of the paper's path: no sway, surge = path speed
    np.testing.assert_allclose(nud[:, 0], speed, rtol=1e-9)
    np.testing.assert_allclose(nud[:, 1], 0.0, atol=1e-9)
    np.testing.assert_allclose(nud[:, 2], short_run.eta_d_dot[:, 2])
    # at t = 0: x_d' = 1, y_d' = 4/7
    assert nud[0, 0] == pytest.approx(np.hypot(1.0, 4.0 / 7.0))


def test_paper_figures_have_titles_and_units(short_run, tmp_path):
    res = {"Proposed": short_run}
    figs = [
        plots.fig02_trajectories(res),
        plots.fig03_tracking_errors(res),
        plots.fig04_error_derivatives(res),
        plots.fig05_comprehensive_error(res),
        plots.fig06_velocities(short_run),
        plots.fig07_control_input(short_run),
        plots.fig08_weight_norms(short_run),
        plots.fig09_cost(short_run),
        plots.fig10_bellman_error(short_run),
        plots.fig11_noise_z(res),
    ]
    for i, fig in enumerate(figs, start=2):
        assert isinstance(fig, Figure)
        assert fig._suptitle.get_text().startswith(f"Fig. {i}:")
        assert "[" in fig.axes[0].get_ylabel()
        assert any("[" in a.get_xlabel() for a in fig.axes)  # t [s] or x [m]
    paths = plots.paper_figures(res, res, tmp_path)
    assert [p.name[:5] for p in paths] == [f"fig{i:02d}" for i in range(2, 12)]


def test_input_figure_draws_limits(short_run):
    fig = plots.inputs_figure(short_run)
    ax = fig.axes[0]
    levels = sorted(
        {
            round(float(line.get_ydata()[0]), 6)
            for line in ax.get_lines()
            if line.get_linestyle() == "--"
        }
    )
    assert levels == [-80.0, 80.0]
    yaw = [a for a in fig.axes if "psi" in a.get_ylabel()][0]
    levels = sorted(
        {
            round(float(line.get_ydata()[0]), 6)
            for line in yaw.get_lines()
            if line.get_linestyle() == "--"
        }
    )
    assert levels == [-5.0, 5.0]


def test_labels_and_colours_come_from_the_controller_classes(monkeypatch):
    from auvtrack.controllers import CONTROLLERS, PIDController
    from auvtrack.plots.style import _color

    assert plots.LABELS["l-orl"] == "L-ORL" == CONTROLLERS["l-orl"].label
    assert plots.COLORS["Proposed"] == CONTROLLERS["proposed"].color
    assert plots.COLORS["desired"] == "black"

    class Mine(PIDController):
        name = "mine"
        label = "Mine"
        color = "tab:cyan"

    monkeypatch.setitem(CONTROLLERS, "mine", Mine)
    assert plots.LABELS["mine"] == "Mine" and _color("Mine", 0) == "tab:cyan"
    assert _color("Nobody", 3) == "C3"


def test_an_input_with_a_zero_limit_draws_without_a_warning(short_run, recwarn):
    import warnings

    # the Otter's sway is not actuated: tau_max = [133.4 N, 0, 73.6 N m]
    res = dataclasses.replace(short_run, settings={**short_run.settings, "tau_max": (80, 0, 5)})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # matplotlib's "identical low and high ylims" fails
        fig = plots.inputs_figure(res)
        fig.canvas.draw()
    lo, hi = fig.axes[1].get_ylim()
    peak = max(np.abs(res.tau_cmd[:, 1]).max(), np.abs(res.tau[:, 1]).max())
    assert hi == pytest.approx(1.1 * peak) and lo == pytest.approx(-1.1 * peak)
    assert fig.axes[0].get_ylim() == pytest.approx((-128.0, 128.0))  # 1.6 x the limit
    # nothing drawn at all (every input zero): a unit window, still no warning
    flat = dataclasses.replace(res, tau=0 * res.tau, tau_cmd=0 * res.tau_cmd)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert plots.inputs_figure(flat).axes[1].get_ylim() == pytest.approx((-1.0, 1.0))


def test_the_path_zoom_follows_the_run_own_start(short_run):
    fig = plots.path_figure({"proposed": short_run})
    zoom = fig.axes[1]
    x, y = short_run.eta[:, 0], short_run.eta[:, 1]  # a 3 s run: all of it is in the zoom
    xd, yd = short_run.eta_d[:, 0], short_run.eta_d[:, 1]
    lo_x, hi_x = min(x.min(), xd.min()), max(x.max(), xd.max())
    lo_y, hi_y = min(y.min(), yd.min()), max(y.max(), yd.max())
    pad = 0.08 * max(hi_x - lo_x, hi_y - lo_y)
    assert zoom.get_xlim() == pytest.approx((lo_x - pad, hi_x + pad))
    assert zoom.get_ylim() == pytest.approx((lo_y - pad, hi_y + pad))
    # moved 100 m away, the zoom moves with the run instead of showing the paper's corner
    far = dataclasses.replace(
        short_run,
        eta=short_run.eta + [100.0, -50.0, 0.0],
        eta_d=short_run.eta_d + [100.0, -50.0, 0.0],
    )
    moved = plots.path_figure({"proposed": far}).axes[1]
    assert moved.get_xlim() == pytest.approx((lo_x - pad + 100.0, hi_x + pad + 100.0))
    assert moved.get_ylim() == pytest.approx((lo_y - pad - 50.0, hi_y + pad - 50.0))
