"""What the compiled loop reads for one scenario: step counts, grid, reference, noise, x(0).

Shared by :func:`~auvtrack.sim.simulate` and :func:`~auvtrack.sim.simulate_batch`, so a
case of a batch starts from exactly the numbers a single run starts from.
"""

from __future__ import annotations

import numpy as np

from .._validation import array, packed


def step_counts(scenario) -> tuple[int, int]:
    """(plant steps n, plant steps per controller sample) of a scenario."""
    h = scenario.time_step
    n = int(round(scenario.duration / h))
    every = int(round(scenario.controller.sample_time / h))
    return n, max(every, 1)


def time_grid(n: int, h: float) -> np.ndarray:
    """t_k = k h for k = 0..n [s], as the loop computes it."""
    return np.arange(n + 1) * h


def record_steps(n: int, record_every: int) -> np.ndarray:
    """The steps a run records: every ``record_every``-th of 0..n, and always the last."""
    rec_idx = np.arange(0, n + 1, record_every)
    if rec_idx[-1] != n:
        rec_idx = np.append(rec_idx, n)
    return rec_idx


def reference_grid(scenario, t_grid: np.ndarray) -> np.ndarray:
    """The reference on the grid, (n + 1, 9) = [eta_d, eta_d_dot, eta_d_ddot], checked
    (a user's reference) before the compiled loop indexes it."""
    return array(
        f"reference ({scenario.reference.name}).evaluate(t)",
        scenario.reference.evaluate(t_grid).stacked(),
        (t_grid.shape[0], 9),
    )


def noise_window(scenario, t_grid: np.ndarray) -> tuple[int, np.ndarray]:
    """The sensor noise where it is on: (first step k0, rows (m, 6)); (0, (0, 6)) when off.

    The rows of ``sensor_noise.sample`` on the grid (seeded by the scenario, held at the
    controller period where asked) from k0 on; the rest of that array is zero. Drawn
    without the rows after the window where it can be (``SensorNoise.sample_window``).
    """
    sn = scenario.sensor_noise
    if sn is None:
        return 0, np.zeros((0, 6))
    k0, rows = sn.sample_window(
        t_grid,
        np.random.default_rng(scenario.seed),
        controller_period=scenario.controller.sample_time,
    )
    return k0, array("sensor_noise.sample(t)", rows, (rows.shape[0], 6))


def full_noise(n: int, k0: int, rows: np.ndarray) -> np.ndarray:
    """The loop's noise array from a window: (n + 1, 6), zero outside; (1, 6) zeros if none."""
    if rows.shape[0] == 0:
        return np.zeros((1, 6))
    out = np.zeros((n + 1, 6))
    out[k0 : k0 + rows.shape[0]] = rows
    return out


def controller_start(scenario, eta, nu, noise0: np.ndarray):
    """The controller's (parameters p, state x) at t = 0, checked.

    ``noise0`` (6,) is the noise on the first measurement (zero unless the window opens at 0).
    """
    ctrl = scenario.controller
    p = packed(f"{type(ctrl).__name__}.params_vector()", ctrl.params_vector())
    x = packed(
        f"{type(ctrl).__name__}.initial_state()",
        ctrl.initial_state(eta + noise0[:3], nu + noise0[3:]),
    )
    return p, x


def plant_start(scenario, model, n: int):
    """The plant's (parameters pp, state xp at t = 0, input rows w), checked.

    ``w`` has one row per step and one more for the environment series of the last
    record, or a single row when the inputs are constant.
    """
    eta = np.array(scenario.initial_position, dtype=np.float64)
    nu = np.array(scenario.initial_velocity, dtype=np.float64)
    pp = packed("plant_model.params", model.params, allow_inf=True)  # inf: no rate limit
    xp = packed("plant_model.initial_state()", model.initial_state(eta, nu))
    w = np.asarray(model.inputs(scenario.seed).take(n + 1))
    w_rows = 1 if w.shape[:1] == (1,) else n + 1
    w = array("plant_model.inputs().take(n + 1)", w, (w_rows, w.shape[-1] if w.ndim == 2 else 0))
    return pp, xp, w


def applied_index(model) -> tuple[int, int, int]:
    """Per channel, where the applied input is in the plant state (an actuator's state),
    or -1 where the saturated command acts directly (see :mod:`.accumulate`)."""
    from ..environment.kernel import E_INVT

    start = model.actuator_index
    if start is None or model.environment is None or not model.environment.has_actuators:
        return (-1, -1, -1)
    lagged = model.params[E_INVT : E_INVT + 3] != 0.0
    return tuple(start + i if lagged[i] else -1 for i in range(3))  # type: ignore[return-value]
