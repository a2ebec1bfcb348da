"""The paper's Figs. 2-11, built from the run figures."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from .figures import (bellman_error_figure, comprehensive_error_figure, cost_figure,
                      error_derivatives_figure, errors_figure, inputs_figure, observer_figure,
                      path_figure, run_figures, save, velocities_figure, weight_norms_figure)
from .style import (LABELS, PAPER_ORDER, _as_mapping, desired_body_velocity, label_of)


# --------------------------------------------------------------------------- paper figures
def _paper_subset(results) -> dict:
    results = _as_mapping(results)
    wanted = [LABELS[k] for k in PAPER_ORDER]
    sub = {k: results[k] for k in wanted if k in results}
    return sub or results


def fig02_trajectories(results) -> Figure:
    """Fig. 2: desired and actual trajectories of the proposed, L-ORL and B-ORL."""
    return path_figure(_paper_subset(results),
                       title="Fig. 2: desired and actual trajectories (proposed, L-ORL, B-ORL)")


def fig03_tracking_errors(results) -> Figure:
    """Fig. 3: tracking errors of the three controllers."""
    return errors_figure(_paper_subset(results),
                         title="Fig. 3: tracking errors η_e (proposed, L-ORL, B-ORL)")


def fig04_error_derivatives(results) -> Figure:
    """Fig. 4: tracking error derivatives of the three controllers."""
    return error_derivatives_figure(
        _paper_subset(results), title="Fig. 4: tracking error derivatives (proposed, L-ORL, B-ORL)")


def fig05_comprehensive_error(results) -> Figure:
    """Fig. 5: comprehensive tracking error z."""
    return comprehensive_error_figure(
        _paper_subset(results), title="Fig. 5: comprehensive tracking error z = ‖η_e‖")


def fig06_velocities(result) -> Figure:
    """Fig. 6: velocity states of the proposed controller and their desired values."""
    return velocities_figure(result, title="Fig. 6: velocity states vs desired (proposed)")


def fig07_control_input(result) -> Figure:
    """Fig. 7: control input of the proposed controller with its limits."""
    return inputs_figure(result, title="Fig. 7: control input δ of the proposed controller")


def fig08_weight_norms(result) -> Figure:
    """Fig. 8: norms of the actor and critic weights."""
    return weight_norms_figure(result, title="Fig. 8: norms of actor and critic NN weights "
                                             "(proposed)")


def fig09_cost(result) -> Figure:
    """Fig. 9: the critic's cost function J_hat."""
    return cost_figure(result, title="Fig. 9: cost function Ĵ (proposed)")


def fig10_bellman_error(result) -> Figure:
    """Fig. 10: the Bellman error e_c."""
    return bellman_error_figure(result, title="Fig. 10: Bellman error e_c (proposed)")


def fig11_noise_z(results, *, window=(50.0, 55.0)) -> Figure:
    """Fig. 11: z with sensor noise, inset zoomed on the noise window."""
    t0, t1 = window
    return comprehensive_error_figure(
        _paper_subset(results),
        title=f"Fig. 11: comprehensive error z with sensor noise ({t0:g} < t < {t1:g} s)",
        zoom=(max(t0 - 5.0, 0.0), t1 + 10.0))


PAPER_FIGURES = (
    ("fig02_trajectories", fig02_trajectories, "nominal", "all"),
    ("fig03_tracking_errors", fig03_tracking_errors, "nominal", "all"),
    ("fig04_error_derivatives", fig04_error_derivatives, "nominal", "all"),
    ("fig05_comprehensive_error", fig05_comprehensive_error, "nominal", "all"),
    ("fig06_velocities", fig06_velocities, "nominal", "proposed"),
    ("fig07_control_input", fig07_control_input, "nominal", "proposed"),
    ("fig08_weight_norms", fig08_weight_norms, "nominal", "proposed"),
    ("fig09_cost", fig09_cost, "nominal", "proposed"),
    ("fig10_bellman_error", fig10_bellman_error, "nominal", "proposed"),
    ("fig11_noise_z", fig11_noise_z, "noise", "all"),
)


def paper_figures(nominal, noisy, out_dir, *, window=(50.0, 55.0)) -> list[Path]:
    """Figs. 2-11 as ``fig02_*.png`` ... ``fig11_*.png`` in ``out_dir``.

    Parameters
    ----------
    nominal, noisy : mapping {label: Result} or sequence of Results
        Runs without and with sensor noise; the single-controller figures use
        the proposed controller's run (label "Proposed").
    """
    out = Path(out_dir)
    sets = {"nominal": _as_mapping(nominal), "noise": _as_mapping(noisy)}
    paths = []
    for name, fn, which, scope in PAPER_FIGURES:
        res = sets[which]
        if not res:
            continue
        if scope == "proposed":
            r = res.get("Proposed")
            if r is None or len(r.t) < 2:
                continue
            fig = fn(r)
        elif which == "noise":
            fig = fn(res, window=window)
        else:
            fig = fn(res)
        paths.append(save(fig, out / f"{name}.png"))
    return paths


__all__ = ["run_figures", "paper_figures", "desired_body_velocity", "label_of", "save",
           "path_figure", "errors_figure", "error_derivatives_figure",
           "comprehensive_error_figure", "velocities_figure", "inputs_figure",
           "weight_norms_figure", "cost_figure", "bellman_error_figure", "observer_figure",
           "fig02_trajectories", "fig03_tracking_errors", "fig04_error_derivatives",
           "fig05_comprehensive_error", "fig06_velocities", "fig07_control_input",
           "fig08_weight_norms", "fig09_cost", "fig10_bellman_error", "fig11_noise_z"]
