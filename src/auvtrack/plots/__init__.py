"""Figures of a run and of the paper's experiment (Figs. 2-11), one function per figure.

Every function takes :class:`~auvtrack.sim.Result` objects and returns a
:class:`matplotlib.figure.Figure`; nothing is shown on screen (Agg backend).
Functions that compare controllers take ``results``: a mapping
``{label: Result}`` or a sequence of Results (labelled by their controller).

The desired body velocity plotted beside nu is
``nu_d = R(psi_d)^T eta_d_dot`` (the velocity, in the frame of the desired
heading, that moves the vehicle along the reference), i.e.
``u_d = cos(psi_d) x_d' + sin(psi_d) y_d'``, ``v_d = -sin(psi_d) x_d' + cos(psi_d) y_d'``,
``r_d = psi_d'``. For the paper's reference psi_d is the tangent heading, so
``v_d = 0`` and ``u_d`` is the path speed.

Figures hold every sample of a series. :func:`save`, which writes every figure
of the package, draws each long line reduced to what its axes' pixel columns can
show (the first, lowest, highest and last point of each column,
:mod:`auvtrack.plots.reduce`), so peaks survive and an inset or zoom keeps the
detail of its own window; the figure keeps its full data.
"""

from .environment import actuators_figure, environment_figure
from .figures import (
    bellman_error_figure,
    comprehensive_error_figure,
    cost_figure,
    error_derivatives_figure,
    errors_figure,
    inputs_figure,
    observer_figure,
    path_figure,
    run_figures,
    save,
    velocities_figure,
    weight_norms_figure,
)
from .paper import (
    PAPER_FIGURES,
    fig02_trajectories,
    fig03_tracking_errors,
    fig04_error_derivatives,
    fig05_comprehensive_error,
    fig06_velocities,
    fig07_control_input,
    fig08_weight_norms,
    fig09_cost,
    fig10_bellman_error,
    fig11_noise_z,
    paper_figures,
)
from .style import (
    CHANNELS,
    COLORS,
    DPI,
    LABELS,
    MAX_POINTS,
    PAPER_ORDER,
    desired_body_velocity,
    label_of,
    subplots,
)

__all__ = [
    "path_figure",
    "errors_figure",
    "error_derivatives_figure",
    "comprehensive_error_figure",
    "velocities_figure",
    "inputs_figure",
    "weight_norms_figure",
    "cost_figure",
    "bellman_error_figure",
    "observer_figure",
    "environment_figure",
    "actuators_figure",
    "save",
    "run_figures",
    "fig02_trajectories",
    "fig03_tracking_errors",
    "fig04_error_derivatives",
    "fig05_comprehensive_error",
    "fig06_velocities",
    "fig07_control_input",
    "fig08_weight_norms",
    "fig09_cost",
    "fig10_bellman_error",
    "fig11_noise_z",
    "paper_figures",
    "PAPER_FIGURES",
    "label_of",
    "desired_body_velocity",
    "subplots",
    "DPI",
    "MAX_POINTS",
    "CHANNELS",
    "LABELS",
    "COLORS",
    "PAPER_ORDER",
]
