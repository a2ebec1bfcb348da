"""The recorded environment series of a run, from the loop's plant states and input rows."""

from __future__ import annotations

import numpy as np

from .._layout import Fields
from .kernel import N_INPUTS, W0, forces_along

ENVIRONMENT_SERIES = Fields(("nu_c", 3), ("tau_env", 3), ("wave_elevation", 1), ("tau_sat", 3))
"""The environment series a run may record, with their widths (for memory estimates)."""
MAX_INPUT_COLUMNS = W0 + N_INPUTS
"""The widest input row of a plant: the current's column, then the environment's."""
MAX_EXTRA_STATES = 1 + 3
"""The most states a plant has after nu: the current's speed and three actuator states."""


def environment_series(model, w, idx, eta, tau_sat, extra):
    """Named series of what the plant model switched on, and the applied input.

    Parameters
    ----------
    model : PlantModel
    w : (n_steps + 1, n_w) input rows of every step
    idx : (n,) recorded step indices
    eta : (n, 3) recorded pose
    tau_sat : (n, 3) recorded saturated command of eq. (2)
    extra : (n, n_state - 6) recorded plant states after nu

    Returns
    -------
    series : dict
        ``nu_c`` (n, 3) the current in the body frame [m/s, m/s, rad/s] (with a current);
        ``tau_env`` (n, 3) the body-frame force of waves and disturbance series over
        step k [N, N, N m] (inputs at the step's midpoint, heading at t_k) and
        ``wave_elevation`` (n,) [m] (with waves); ``tau_sat`` (n, 3) the saturated
        command that drives the actuators (with actuator dynamics).
    tau : (n, 3)
        The applied input: ``tau_sat``, or the actuator states where they act.
    """
    out = {}
    if model.current is not None:
        cur = model.current
        rel = cur.direction - eta[:, 2]
        speed = extra[:, 0]
        out["nu_c"] = np.stack(
            [speed * np.cos(rel), speed * np.sin(rel), np.zeros_like(speed)], axis=-1
        )
    env = model.environment
    if env is None:
        return out, tau_sat
    if env.has_forcing:
        rows = w[idx]
        out["tau_env"] = forces_along(model.params, rows, eta[:, 2])
        if env.waves is not None:
            out["wave_elevation"] = rows[:, 1].copy()
    if not env.has_actuators:
        return out, tau_sat
    out["tau_sat"] = tau_sat.copy()
    state = np.concatenate([eta, np.zeros_like(eta), extra], axis=1)  # indices of the state
    return out, model.applied(state, tau_sat)
