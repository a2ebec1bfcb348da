"""The step of the tracking environment, as plain arithmetic and compiled for N vehicles.

:class:`~auvtrack.envs.TrackingEnv` (one vehicle, stepped from Python) and
:class:`~auvtrack.envs.TrackingVectorEnv` (N vehicles in one compiled call) compute their
reward and termination with the same function, :func:`step_outcome`, written once in
plain Python on floats: the single environment calls it as it is, the vector environment
through numba (:func:`compiled_step`), so both do the same operations in the same order
and agree to the bit. The observation is the one compiled feature function,
:func:`auvtrack.controllers.observation.observe` (which the single environment calls
through ``tracking_observation`` and the ``mlp`` controller inside ``simulate``), of the
measured state: the true one, or with a measurement model the states of the steps its
samples show (a ring of the recent plant states per sub-environment, as the compiled loop
of :mod:`auvtrack.sim.loop` keeps), plus the sample's noise, plus the Remark 6 noise.

The plant of each sub-environment advances with the RK4 step of the plant kernel that
:class:`~auvtrack.Plant` uses (:func:`auvtrack.sim.integrators.rk4_for`), after the
saturation of eq. (2), with the same time arguments, so a sub-environment's state equals
the single environment's. One compiled copy of the step per plant kernel and threading
(numba caches by module and name, :func:`auvtrack._jit_copy.named_copy`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .. import _jit_cache  # noqa: F401 - numba's cache directory, before the first decorator
from .._jit_copy import label, named_copy
from ..controllers.observation import observe
from ..sim.integrators import rk4_for

__all__ = ["step_outcome", "compiled_step", "load_actions", "observe_all"]


def step_outcome(
    ex_b,
    ey_b,
    epsi,
    eu,
    ev,
    er,
    u0,
    u1,
    u2,
    finite,
    steps_left,
    position_weight,
    heading_weight,
    velocity_weight,
    control_weight,
    bounded,
    termination_penalty,
    max_position_error,
):
    """(reward, terminated) of one step from the body-frame errors and the applied input.

    ``ex_b .. er`` are the errors of :class:`~auvtrack.envs.TrackingEnv`'s table (true
    state, new time), ``u0 .. u2`` the applied tau divided by tau_max, ``finite`` whether
    eta and nu are finite, ``steps_left`` the steps the episode had left, and a negative
    ``termination_penalty`` means the default of the docstring's Reward section.
    """
    tracking = (
        position_weight * (ex_b**2 + ey_b**2)
        + heading_weight * epsi**2
        + velocity_weight * (eu * eu + ev * ev + er * er)
    )
    effort = control_weight * (u0 * u0 + u1 * u1 + u2 * u2)
    step_reward = (math.exp(-tracking) - effort) if bounded else -(tracking + effort)
    position_error = math.sqrt(ex_b * ex_b + ey_b * ey_b)
    terminated = (not finite) or (not position_error <= max_position_error)
    if not terminated:
        return step_reward, False
    penalty = termination_penalty
    if penalty < 0.0:
        # the most the agent could have saved by leaving (bounded), or the least it pays
        # by staying at the bound (quadratic): leaving early never pays
        per_step = 3.0 * control_weight if bounded else position_weight * max_position_error**2
        penalty = per_step * steps_left
    return -penalty + (step_reward if finite else 0.0), True


_step_outcome = njit(cache=True, inline="always")(step_outcome)


@njit(cache=True, inline="always")
def _effort_share(tau, tau_max):
    """tau / tau_max, 0 for a DOF without actuator (tau_max 0, the Otter's sway): no control
    effort there, not 0/0 (the single environment divides the same way)."""
    return tau / tau_max if tau_max > 0.0 else 0.0


@njit(cache=True, inline="always")
def _wrap(a):
    """Angle [rad] wrapped to [-pi, pi) (as :func:`auvtrack.controllers.observation._wrap`)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def _keep(i, x, ring, ring_len, step):
    """Sub-environment i's plant state (eta, nu) at plant ``step`` into its ring row
    ``step % ring_len[i]`` (the compiled loop's ``ring[k % ring_len]``)."""
    slot = step % ring_len[i]
    for j in range(6):
        ring[i, slot, j] = x[i, j]


@njit(cache=True)
def _observe(i, x, noise_row, sensed, ki, tau, applied_idx, ref_row, h, kp, scratch, obs, info):
    """Observation (12,) and info row of sub-environment ``i`` at its current state.

    The observation is :func:`~auvtrack.controllers.observation.observe` of the measured
    state (into sub-environment i's scratch row ``scratch[i]`` (18,): eta_m, nu_m, then the
    12 features in float64): the true state, or, when ``sensed = (measured, meas_src,
    meas_noise, ring, ring_len)`` has ``measured``, the ring's states of the source steps
    of action ``ki`` plus their noise, summed as the compiled loop sums them; then
    ``noise_row`` (the sensor noise of Remark 6 at this instant, zeros without). The info
    is of the true state: t, eta (3), nu (3), eta_d (3), applied tau (3), position error,
    heading error (:data:`auvtrack.envs.vector.INFO_FIELDS`).
    """
    measured, meas_src, meas_noise, ring, ring_len = sensed
    e, n, f = scratch[i, 0:3], scratch[i, 3:6], scratch[i, 6:18]
    if measured:
        sp = meas_src[i, ki, 0] % ring_len[i]
        sv = meas_src[i, ki, 1] % ring_len[i]
        for j in range(3):
            e[j] = ring[i, sp, j] + meas_noise[i, ki, j] + noise_row[j]
            n[j] = ring[i, sv, 3 + j] + meas_noise[i, ki, 3 + j] + noise_row[3 + j]
    else:
        for j in range(3):
            e[j] = x[i, j] + noise_row[j]
            n[j] = x[i, 3 + j] + noise_row[3 + j]
    observe(e, n, ref_row, f)
    o = obs[i]
    for j in range(f.shape[0]):
        o[j] = f[j]  # a float32 value already (observe rounds): the cast is exact
    row = info[i]
    row[0] = kp * h
    for j in range(6):
        row[1 + j] = x[i, j]
    for j in range(3):
        row[7 + j] = ref_row[j]
        a = applied_idx[j]
        row[10 + j] = x[i, a] if a >= 0 else tau[i, j]
    dx, dy = x[i, 0] - ref_row[0], x[i, 1] - ref_row[1]
    row[13] = math.sqrt(dx * dx + dy * dy)
    row[14] = _wrap(x[i, 2] - ref_row[2])


@njit(cache=True)
def observe_all(mask, x, noise, noisy, sensed, tau, applied_idx, ref, k, kp, h, scratch, obs, info):
    """:func:`_observe` for every sub-environment where ``mask`` is set (after a reset);
    ``noise[i, k]`` is sub-environment i's sensor noise at its step k when ``noisy``."""
    for i in range(x.shape[0]):
        if mask[i]:
            ki = k[i]
            row = noise[i, ki] if noisy else noise[i, 0]
            _observe(i, x, row, sensed, ki, tau, applied_idx, ref[ki], h, kp[i], scratch, obs, info)


def rk4(pp, w, t, h, x, tau):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the step binds it to a plant's RK4 step."""
    raise RuntimeError("the vector step template is not meant to be called directly")


def _step_template(
    pending,
    actions,
    tau_max,
    pp,
    w,
    w0,
    varying,
    noise,
    noisy,
    sensed,
    x,
    tau,
    kp,
    k,
    ref,
    h,
    substeps,
    n_steps,
    applied_idx,
    weights,
    bounded,
    termination_penalty,
    max_position_error,
    scratch,
    obs,
    reward,
    terminated,
    truncated,
    info,
):
    """One action period of every sub-environment not ``pending`` a reset; observation and
    info of all; returns how many episodes ended.

    ``pending[i]`` marks a sub-environment reset for this step (its action is ignored); on
    return it marks those whose episode ended in this step. Per stepped sub-environment
    i: ``tau_cmd = actions[i] * tau_max``, eq. (2), ``substeps`` RK4 steps of ``h`` from
    plant step ``kp[i]`` (the input row of plant step m is ``w[i, m - w0[i]]`` when
    ``varying``, else the one row ``w[i, 0]``), then the reward and the episode's end (of
    the true state). One being reset gets reward 0, neither flag, and the observation of its
    new start. The observation adds the sensor noise ``noise[i, k]`` of step k when
    ``noisy``; with a measurement model (``sensed``, see :func:`_observe`) each plant step's
    state goes into the sub-environment's ring, as in the compiled loop.
    """
    n = x.shape[0]
    measured, ring, ring_len = sensed[0], sensed[3], sensed[4]
    ended = 0
    for i in prange(n):
        ki = k[i]
        active = not pending[i]
        if active:
            for j in range(3):  # eq. (2), as auvtrack.actuators.saturate
                cmd = actions[i, j] * tau_max[j]
                if cmd >= tau_max[j]:
                    tau[i, j] = tau_max[j]
                elif cmd <= -tau_max[j]:
                    tau[i, j] = -tau_max[j]
                else:
                    tau[i, j] = cmd
            k0 = kp[i]
            r0 = k0 - w0[i]
            for j in range(substeps):
                rk4(pp[i], w[i, r0 + j] if varying else w[i, 0], (k0 + j) * h, h, x[i], tau[i])
                if measured:
                    _keep(i, x, ring, ring_len, k0 + j + 1)
            kp[i] = k0 + substeps
            ki += 1
            k[i] = ki
        noise_row = noise[i, ki] if noisy else noise[i, 0]
        _observe(
            i, x, noise_row, sensed, ki, tau, applied_idx, ref[ki], h, kp[i], scratch, obs, info
        )
        if not active:
            reward[i] = 0.0
            terminated[i] = False
            truncated[i] = False
            pending[i] = False
            continue
        finite = True
        for j in range(6):
            if not math.isfinite(x[i, j]):
                finite = False
        ref_row = ref[ki]
        psi = x[i, 2]
        c, s = math.cos(psi), math.sin(psi)
        ex, ey = x[i, 0] - ref_row[0], x[i, 1] - ref_row[1]
        nd0 = c * ref_row[3] + s * ref_row[4]
        nd1 = -s * ref_row[3] + c * ref_row[4]
        r, done = _step_outcome(
            c * ex + s * ey,
            -s * ex + c * ey,
            _wrap(psi - ref_row[2]),
            x[i, 3] - nd0,
            x[i, 4] - nd1,
            x[i, 5] - ref_row[5],
            _effort_share(info[i, 10], tau_max[0]),
            _effort_share(info[i, 11], tau_max[1]),
            _effort_share(info[i, 12], tau_max[2]),
            finite,
            n_steps - ki,
            weights[0],
            weights[1],
            weights[2],
            weights[3],
            bounded,
            termination_penalty,
            max_position_error,
        )
        reward[i] = r
        terminated[i] = done
        cut = (not done) and ki >= n_steps
        truncated[i] = cut
        pending[i] = done or cut
        if done or cut:
            ended += 1
    return ended


@njit(cache=True)
def load_actions(actions, out):
    """Copy ``actions`` (N, 3) into the float64 ``out``; the largest |entry| (NaN if any)."""
    big = 0.0
    for i in range(actions.shape[0]):
        for j in range(3):
            v = np.float64(actions[i, j])
            out[i, j] = v
            a = abs(v)
            if not a <= big:
                big = a  # NaN sticks: no later entry compares greater or equal to it
    return big


_STEPS: dict = {}


def compiled_step(plant_kernel, *, parallel: bool):
    """The vector step (:func:`_step_template`) of ``plant_kernel``: threads over the
    sub-environments (``parallel=True``, numba's ``prange``) or a serial loop."""
    key = (parallel,) + tuple(id(f) for f in plant_kernel)
    if key not in _STEPS:
        name = f"vecenv_step_{label(plant_kernel[1])}" + ("_parallel" if parallel else "_serial")
        fn = named_copy(
            _step_template,
            name,
            {"rk4": rk4_for(plant_kernel)},
            nogil=True,
            parallel=parallel,
            error_model="numpy",
        )
        # keep the kernel alive with the copy, so its ids are never reused for another key
        _STEPS[key] = (plant_kernel, fn)
    return _STEPS[key][1]
