"""A :class:`Result` from what a loop recorded: its rows cut where the run stopped, named.

Shared by :func:`~auvtrack.simulate`, :func:`~auvtrack.simulate_batch` and the
Python-callback loop, so the three name and cut their records the same way.
"""

from __future__ import annotations

import numpy as np

from ..controllers.base import diagnostic_slices
from ..environment.series import environment_series
from .loop import stop_message
from .result import Result

__all__ = ["assemble_result", "build_result"]


def build_result(pre, status, k, xp, out) -> Result:
    """The Result of a finished loop: status, and its records cut where the run stopped.

    ``pre`` the :class:`~auvtrack.sim.prepare.Prepared` run; ``status``, ``k`` as returned
    by the loop; ``xp`` the plant state it ended in; ``out`` maps the fields of
    :class:`~auvtrack.sim.bundles.Records` to the records as the loop filled them (rows of
    ``pre.rec_idx``).
    """
    scenario, model, rec_idx, t_grid, ref = (
        pre.scenario,
        pre.model,
        pre.rec_idx,
        pre.t_grid,
        pre.ref,
    )
    w = pre.plant.w
    h = scenario.time_step
    n = pre.n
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
    plant_series = environment_series(
        model, w, rec_idx[:rows], out_eta[sl], out_nu[sl], out["out_tau"][sl], out_extra[sl]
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
        tau=plant_series.tau,
        diagnostics=diagnostics,
        environment=plant_series.environment,
        thrusters=plant_series.thrusters,
        thruster_info=plant_series.thruster_info,
    )


def assemble_result(scenario, status, t_stop, *, t, ref, eta, nu, tau_cmd, tau, **series):
    """A Result from a loop's status and its recorded rows (``ref`` (n, 9) those rows of the
    reference); ``series`` are further Result fields (diagnostics, environment, thrusters)."""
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
