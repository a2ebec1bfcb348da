"""The recorded environment series of a run, from the loop's plant states and input rows."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._layout import Fields
from ..signals import Signal, thruster_signals
from ..thrusters import MAX_THRUSTERS
from .kernel import ACTUATOR_STATES
from .plant_model import BASE_INPUTS
from .registry import EFFECTS

ENVIRONMENT_SERIES = Fields(
    ("nu_c", 3), ("tau_env", 3), ("wave_elevation", 1), ("tau_sat", 3), ("allocation_error", 3)
)
"""The environment series a run may record, with their widths (for memory estimates)."""
MAX_INPUT_COLUMNS = BASE_INPUTS + sum(effect.inputs.size for effect in EFFECTS)
"""The widest input row of a plant: the current's column, then every effect's."""
MAX_EXTRA_STATES = 1 + max(len(ACTUATOR_STATES), MAX_THRUSTERS)
"""The most states a plant has after nu: the current's speed and the actuator (or thruster)
states."""


class PlantSeries(NamedTuple):
    """The series of a run that come from its plant model (:func:`environment_series`)."""

    environment: dict
    """Named (n, 3) or (n,) series of what the plant model switched on."""
    tau: np.ndarray
    """(n, 3) the applied input [N, N, N m]."""
    thrusters: dict
    """Named (n, r) per-thruster series (:data:`auvtrack.signals.THRUSTER_SERIES`), empty
    without thrusters."""
    thruster_info: dict[str, Signal]
    """The :class:`~auvtrack.signals.Signal` of each of ``thrusters``, by name."""


def environment_series(model, w, idx, eta, nu, tau_sat, extra) -> PlantSeries:
    """Named series of what the plant model switched on, and the applied input.

    Parameters
    ----------
    model : PlantModel
    w : (n_steps + 1, n_w) input rows of every step
    idx : (n,) recorded step indices
    eta : (n, 3) recorded pose
    nu : (n, 3) recorded velocity
    tau_sat : (n, 3) recorded saturated command of eq. (2)
    extra : (n, n_state - 6) recorded plant states after nu

    Returns
    -------
    PlantSeries
        ``environment``: ``nu_c`` (n, 3) the current in the body frame [m/s, m/s, rad/s]
        (with a current); ``tau_env`` (n, 3) the body-frame force of the force effects
        (waves, disturbance series, wind, ...) over step k [N, N, N m] (the step's inputs,
        state at t_k) and ``wave_elevation`` (n,) [m] (with waves); ``tau_sat`` (n, 3) the
        saturated command that drives the actuators (with actuator dynamics or
        thrusters); ``allocation_error`` (n, 3) the part of it the thrusters cannot
        produce, tau_sat - B f_c (with thrusters). ``tau`` the applied input: ``tau_sat``,
        the actuator states where they act, or B f of the thrusters. ``thrusters`` (with
        thrusters): ``thrust_cmd`` the allocated forces f_c, ``thruster_state`` the states
        and ``thrust`` the force f each produces, (n, r) each. The allocation is
        memoryless, so f_c is computed here from the recorded command by the kernel's own
        function (:meth:`~auvtrack.thrusters.ThrusterLayout.response`).
    """
    out: dict[str, np.ndarray] = {}
    if model.current is not None:
        cur = model.current
        rel = cur.direction - eta[:, 2]
        speed = extra[:, 0]
        out["nu_c"] = np.stack(
            [speed * np.cos(rel), speed * np.sin(rel), np.zeros_like(speed)], axis=-1
        )
    env = model.environment
    if env is None:
        return PlantSeries(out, tau_sat, {}, {})
    if model.force_blocks:
        rows = w[idx]
        total: np.ndarray | None = None
        for effect, p, q in model.force_blocks:
            block = model.params[p : p + effect.params.size]
            cols = rows[:, q : q + effect.inputs.size]
            f = effect.force_along(block, cols, eta, nu)
            total = f if total is None else total + f  # summed in the kernel's order
            if effect.series is not None:
                out.update(effect.series(cols))
        assert total is not None  # at least one block
        out["tau_env"] = total
    if not env.has_actuators:
        return PlantSeries(out, tau_sat, {}, {})
    out["tau_sat"] = tau_sat.copy()
    layout = model.thrusters
    if layout is None:
        state = np.concatenate([eta, nu, extra], axis=1)
        return PlantSeries(out, model.applied(state, tau_sat), {}, {})
    start = model.actuator_index - 6
    states = extra[:, start : start + layout.r].copy()
    commanded, produced, out["allocation_error"] = layout.response(states, tau_sat)
    thrusters = {"thrust_cmd": commanded, "thruster_state": states, "thrust": produced}
    info = thruster_signals(layout.labels, [t.has_curve for t in layout.thrusters])
    return PlantSeries(out, layout.generalised(produced), thrusters, info)
