"""The closed loop for a controller written in Python (no numba kernel), e.g. a learned policy.

Same arithmetic as the compiled loop of :mod:`auvtrack.sim.loop` except for the
controller: at every sample the Python controller is called once with the
measurement (noise drawn exactly as :func:`~auvtrack.simulate` draws it, so the
same seed gives the same noise, and a measurement model's schedule read from the
recorded steps), eq. (2) saturates its command, and a compiled
helper integrates RK4 at ``time_step`` over the hold, recording every step and
stopping on the same divergence rule. So the Result has the same grid and the
metrics the same meaning as for the compiled controllers; the only Python per
step is none, and per sample one call.
"""

from __future__ import annotations

import math

import numpy as np

from ..actuators import saturate
from ..environment.series import environment_series
from .assemble import assemble_result
from .inputs import record_steps
from .integrators import _label, named_copy, rk4_for
from .loop import STATUS_NONFINITE
from .prepare import measured_start, prepare
from .result import Result

__all__ = ["simulate_python"]


def step(pp, w, t, h, xp, tau):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the hold binds it to a plant's RK4 step."""
    raise RuntimeError("the hold template is not meant to be called directly")


def _hold_template(pp, w, xp, tau, h, k0, m, ref, bound, out_eta, out_nu, out_extra):
    """Record then integrate steps k0 .. k0 + m - 1 with ``tau`` held; (status, k).

    ``pp``, ``xp`` and ``w`` are the plant's parameters, state and input rows (one per
    step, or one when constant), as the compiled loop reads them; ``out_extra`` receives
    the plant's own states (after nu).
    """
    has_w = w.shape[0] > 1
    n_extra = out_extra.shape[1]
    for j in range(m):
        k = k0 + j
        for i in range(3):
            out_eta[k, i] = xp[i]
            out_nu[k, i] = xp[3 + i]
        for i in range(n_extra):
            out_extra[k, i] = xp[6 + i]
        step(pp, w[k] if has_w else w[0], k * h, h, xp, tau)
        for i in range(3):
            if not (math.isfinite(xp[i]) and math.isfinite(xp[3 + i])):
                return 1, k + 1
            if abs(xp[3 + i]) > bound:
                return 2, k + 1
        if abs(xp[0] - ref[k + 1, 0]) > bound or abs(xp[1] - ref[k + 1, 1]) > bound:
            return 2, k + 1
    return 0, k0 + m


_HOLDS: dict = {}


def _hold_for(plant_kernel):
    """The hold compiled for one plant kernel (see :mod:`auvtrack.sim.integrators`)."""
    key = tuple(id(f) for f in plant_kernel)
    if key not in _HOLDS:
        _HOLDS[key] = (
            plant_kernel,
            named_copy(
                _hold_template, f"hold_{_label(plant_kernel[1])}", {"step": rk4_for(plant_kernel)}
            ),
        )
    return _HOLDS[key][1]


def simulate_python(scenario) -> Result:
    """Run ``scenario`` whose controller has a Python ``step`` (see module docstring)."""
    pre = prepare(scenario)
    h, n = scenario.time_step, pre.n
    every = pre.run.control_every
    ref, noise, model = pre.ref, pre.run.noise, pre.model
    has_noise = noise.shape[0] > 1
    pp, w, xp = pre.plant
    eta, nu = xp[0:3], xp[3:6]  # views of the plant state
    hold = _hold_for(model.kernel)
    tau_max = pre.run.tau_max
    ctrl = scenario.controller
    sched = pre.schedule
    eta0, nu0 = measured_start(xp, sched)
    ctrl.reset(eta0 + noise[0, :3], nu0 + noise[0, 3:])
    out_eta, out_nu = np.empty((n + 1, 3)), np.empty((n + 1, 3))
    out_cmd, out_tau = np.empty((n + 1, 3)), np.empty((n + 1, 3))
    out_extra = np.empty((n + 1, xp.shape[0] - 6))
    tau = np.zeros(3)
    status, k_stop = 0, n
    for k in range(0, n + 1, every):
        r = k if has_noise else 0
        eta_s, nu_s = eta, nu
        if sched is not None:
            # the steps before k are recorded (every step is); step k is the current state
            c = k // every
            sp, sv = sched.src[c]
            eta_s = (out_eta[sp] if sp < k else eta) + sched.noise[c, :3]
            nu_s = (out_nu[sv] if sv < k else nu) + sched.noise[c, 3:]
        cmd = np.asarray(
            ctrl.step(
                k * h,
                eta_s + noise[r, :3],
                nu_s + noise[r, 3:],
                ref[k, 0:3],
                ref[k, 3:6],
                ref[k, 6:9],
                dt=h * every,  # the compiled loop's controller period
            ),
            dtype=np.float64,
        )
        saturate(cmd, tau_max, tau)
        if not np.all(np.isfinite(cmd)):
            status, k_stop = STATUS_NONFINITE, k
            break
        m = min(every, n - k)
        out_cmd[k : k + max(m, 1)] = cmd
        out_tau[k : k + max(m, 1)] = tau
        if m == 0:
            break
        status, k_stop = hold(
            pp, w, xp, tau, h, k, m, ref, pre.run.bound, out_eta, out_nu, out_extra
        )
        if status:
            break
    if status == 0:
        out_eta[n], out_nu[n], out_extra[n] = eta, nu, xp[6:]
        rows, t_stop = n + 1, n * h
    else:
        rows, t_stop = k_stop + 1, k_stop * h
        out_eta[k_stop], out_nu[k_stop], out_extra[k_stop] = eta, nu, xp[6:]
        out_cmd[k_stop] = out_tau[k_stop] = np.nan
    idx = record_steps(rows - 1, scenario.record_every)
    plant_series = environment_series(
        model, w, idx, out_eta[idx], out_nu[idx], out_tau[idx], out_extra[idx]
    )
    return assemble_result(
        scenario,
        status,
        t_stop,
        t=pre.t_grid[idx],
        ref=ref[idx],
        eta=out_eta[idx],
        nu=out_nu[idx],
        tau_cmd=out_cmd[idx],
        tau=plant_series.tau,
        environment=plant_series.environment,
        thrusters=plant_series.thrusters,
        thruster_info=plant_series.thruster_info,
    )
