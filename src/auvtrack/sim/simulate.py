"""simulate(scenario) -> Result: the fixed-step closed loop."""

from __future__ import annotations

import os
from collections.abc import Callable

import numpy as np

from .._validation import ConfigError, steps
from ..controllers.base import check_diag_buffer, diag_buffer, diagnostic_slices
from ..environment.series import environment_series
from .inputs import (
    controller_start,
    full_noise,
    noise_window,
    plant_start,
    record_steps,
    reference_grid,
    step_counts,
    time_grid,
)
from .loop import LOOP_ARGS, compiled_loop, stop_message
from .result import Result

_NO_ACC = np.zeros(0)  # the plain loop copy never touches its metrics vector


_BYTES_PER_STEP = (9 + 6 + 1 + 5) * 8  # reference, noise, time grid and plant input rows


def _physical_memory() -> int:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return 16 * 2**30


def check_run_size(
    duration: float,
    time_step: float,
    record_every: int = 1,
    *,
    n_diag: int = 19,
    field: str = "simulation.duration",
    step_name: str = "time_step",
) -> int:
    """Refuse, before anything is allocated, a run that does not fit in half the memory.

    Returns the number of steps. Raises :class:`ConfigError` naming ``field``
    when ``duration`` is not a countable multiple of ``time_step`` or the
    arrays of the run (reference, noise, time grid and records) would need more
    than half of this machine's memory. ``n_diag``: diagnostics recorded per row
    (the controller's count; 19, the proposed controller's, when not known yet).
    """
    n = steps(field, duration, time_step, step_name=step_name)
    n_rec = n // max(int(record_every), 1) + 2
    # recorded: eta, nu, tau_cmd, tau and the controller's diagnostics, every row
    # recorded: core series, diagnostics, plant states and environment series
    need = (n + 1) * _BYTES_PER_STEP + n_rec * (4 * 3 + n_diag + 4 + 10) * 8
    total = _physical_memory()
    if need > total / 2:
        raise ConfigError(
            f"{field}: {duration:g} s at time_step {time_step:g} s "
            f"is {n + 1:,} steps and needs {need / 2**30:.1f} GiB, more than half of this "
            f"machine's {total / 2**30:.0f} GiB; shorten the run, enlarge time_step or raise "
            f"record_every"
        )
    return n


def simulate(
    scenario, *, progress: Callable[[float], None] | None = None, chunk_seconds: float = 5.0
) -> Result:
    """Run one scenario to its end, or until it diverges.

    The plant (the vehicle in its current, ``scenario.plant_model()``) is integrated
    with fixed-step RK4 at ``scenario.time_step``; the controller is sampled every
    ``controller.sample_time`` and its command held (zero-order hold); eq. (2)
    saturates between controller and plant.

    Parameters
    ----------
    scenario : Scenario
        Vehicle, reference, controller, timing, initial state, noise and seed.
    progress : callable, optional
        Called with the fraction done (0..1) after every chunk.
    chunk_seconds : float
        Simulated time per compiled call when ``progress`` is given [s].

    Returns
    -------
    Result
        With ``status`` "ok", or "diverged" and the time it stopped.
    """
    from ..scenarios import Scenario

    if not isinstance(scenario, Scenario):
        raise ConfigError(f"scenario: expected a Scenario, got {type(scenario).__name__}")
    if getattr(scenario.controller, "python_step", False):
        from .python_loop import simulate_python  # a Python controller, e.g. a policy

        return simulate_python(scenario)
    h = scenario.time_step
    n, control_every = step_counts(scenario)
    record_every = scenario.record_every
    ctrl = scenario.controller
    n_diag = ctrl.n_diagnostics
    check_run_size(scenario.duration, h, record_every, n_diag=n_diag)
    rec_idx = record_steps(n, record_every)
    n_rec = rec_idx.size
    t_grid = time_grid(n, h)
    # what a user's reference, noise model or controller returns is checked (in
    # sim/inputs.py) before the compiled loop indexes it
    ref = reference_grid(scenario, t_grid)
    noise = full_noise(n, *noise_window(scenario, t_grid))
    model = scenario.plant_model()
    pp, xp, w = plant_start(scenario, model, n)
    p, x = controller_start(scenario, xp[0:3], xp[3:6], noise[0])
    a = dict(
        pp=pp,
        w=w,
        p=p,
        x=x,
        ref=ref,
        noise=noise,
        tau_max=np.asarray(scenario.tau_max, dtype=np.float64),
        h=h,
        control_every=control_every,
        record_every=record_every,
        bound=scenario.divergence_bound,
        xp=xp,
        tau_cmd=np.zeros(3),
        tau=np.zeros(3),
        diag=diag_buffer(n_diag),  # n_diag entries, then a sentinel tail that must stay
        meas=np.zeros((2, 3)),
        acc=_NO_ACC,
    )
    # every row is written by the loop, up to where a run stops (see build_result)
    for name in ("out_eta", "out_nu", "out_tau_cmd", "out_tau"):
        a[name] = np.empty((n_rec, 3))
    a["out_diag"] = np.empty((n_rec, n_diag))  # the signals the controller declares
    a["out_extra"] = np.empty((n_rec, xp.shape[0] - 6))  # the plant's own states
    loop = compiled_loop(type(ctrl).kernel, model.kernel)

    chunk = n + 1 if progress is None else max(int(chunk_seconds / h), 1)
    status, k = 0, 0
    k_begin = 0
    while k_begin <= n:
        a["k_begin"], a["k_end"] = k_begin, min(k_begin + chunk, n + 1)
        status, k = loop(*[a[name] for name in LOOP_ARGS])
        if progress is not None:
            progress(min(k / n if n else 1.0, 1.0))
        if status != 0:
            break
        k_begin = a["k_end"]
    check_diag_buffer(a["diag"], type(ctrl))
    return build_result(scenario, model, status, k, rec_idx, t_grid, ref, w, xp, a)


def build_result(scenario, model, status, k, rec_idx, t_grid, ref, w, xp, out) -> Result:
    """The Result of a finished loop: status, and its records cut where the run stopped.

    ``status``, ``k`` as returned by the loop; ``xp`` the plant state it ended in; ``out``
    maps ``out_eta``, ``out_nu``, ``out_tau_cmd``, ``out_tau``, ``out_diag``, ``out_extra``
    to the records as the loop filled them (rows of ``rec_idx``).
    """
    h = scenario.time_step
    n = t_grid.shape[0] - 1
    record_every = scenario.record_every
    ctrl = scenario.controller
    out_eta, out_nu, out_extra = out["out_eta"], out["out_nu"], out["out_extra"]
    if status == 0:
        rows, t_stop = rec_idx.size, n * h
    else:
        t_stop = k * h
        rows = int(np.searchsorted(rec_idx, k, side="right"))
        # the state reached at the stop is the last row, even between records
        if rec_idx[rows - 1] == k:
            # the loop stopped before recording step k: its state, and no input or diagnostics
            out_eta[rows - 1] = xp[0:3]
            out_nu[rows - 1] = xp[3:6]
            out_extra[rows - 1] = xp[6:]
            for name in ("out_tau_cmd", "out_tau", "out_diag"):
                out[name][rows - 1] = np.nan
    sl = slice(0, rows)
    # a slice (a view) when the records are evenly spaced, else the index array
    rec = (
        slice(0, (rows - 1) * record_every + 1, record_every)
        if np.all(rec_idx[:rows] % record_every == 0)
        else rec_idx[:rows]
    )
    d = out["out_diag"][sl]
    diagnostics = {k: d[:, v] for k, v in diagnostic_slices(type(ctrl).diagnostics).items()}
    environment, tau_applied = environment_series(
        model, w, rec_idx[:rows], out_eta[sl], out["out_tau"][sl], out_extra[sl]
    )
    return assemble_result(
        scenario,
        status,
        t_stop,
        t=t_grid[rec],
        ref=ref[rec],
        eta=out_eta[sl],
        nu=out_nu[sl],
        tau_cmd=out["out_tau_cmd"][sl],
        tau=tau_applied,
        diagnostics=diagnostics,
        environment=environment,
    )


def assemble_result(scenario, status, t_stop, *, t, ref, eta, nu, tau_cmd, tau, **series):
    """A Result from a loop's status and its recorded rows (``ref`` (n, 9) those rows of the
    reference); ``series`` are further Result fields (diagnostics, environment)."""
    ctrl = scenario.controller
    return Result(
        t=t,
        eta=eta,
        nu=nu,
        eta_d=ref[:, 0:3],
        eta_d_dot=ref[:, 3:6],
        eta_d_ddot=ref[:, 6:9],
        tau_cmd=tau_cmd,
        tau=tau,
        diagnostic_info={sig.name: sig for sig in type(ctrl).diagnostic_signals()},
        status="ok" if status == 0 else "diverged",
        message=stop_message(status, t_stop, scenario.divergence_bound),
        t_stop=t_stop,
        seed=scenario.seed,
        controller=ctrl.name,
        settings=scenario.describe(),
        **series,
    )
