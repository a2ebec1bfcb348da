"""Fixed-step integration of a plant kernel.

A plant kernel is a triple of compiled functions with one signature for every
plant (the vehicle in calm water, the vehicle in a current, ...; see
:mod:`auvtrack.environment.plant_model`)::

    load(x) -> s                     # the state vector x (n,) as a tuple of n floats
    rates(pp, w, t, s, tau) -> ds    # ds = f(t, s, tau; w), a tuple of n floats
    project(pp, s) -> s              # after each step: keep bounded states in bounds

``pp`` (parameters) and ``x`` (state: ``x[0:3] = eta``, ``x[3:6] = nu``, then the
plant's own states) are float64 vectors whose layout the plant defines; ``w`` is
the row of the plant's exogenous input series for this step, held over the step;
``tau`` (3,) the applied input, held (zero-order hold). Within a step the state
lives in registers as a tuple: the RK4 arithmetic below is generated for the
tuple's length (:func:`axpy`, :func:`rk4_combine`), as fast as a hand-unrolled
step and, for the paper's AUV, the same operations in the same order as eq. (1)
integrated by hand.

numba does not reuse its disk cache for a jitted function that receives another
jitted function as an argument, so :func:`rk4_for` makes a named copy of the RK4
template whose globals ``load``, ``rates`` and ``project`` are that plant's kernel
(the same scheme as the closed loop in :mod:`auvtrack.sim.loop`): this module
imports no particular plant.
"""

from __future__ import annotations

from numba import types as nbtypes
from numba.extending import overload

from .._jit_copy import label as _label
from .._jit_copy import named_copy

__all__ = ["advance_for", "axpy", "named_copy", "rk4_combine", "rk4_for"]


def _tuple_impl(name: str, args: str, item: str, count: int):
    """A Python function ``name(args)`` returning the tuple of ``item.format(i)``, i < count."""
    body = "".join(item.format(i=i) + ", " for i in range(count))
    namespace: dict = {}
    exec(f"def {name}({args}):\n    return ({body})\n", namespace)  # generated, no user input
    return namespace[name]


def axpy(s, a, k):  # pragma: no cover - replaced by the overload when compiled
    """``s + a k`` elementwise for tuples ``s``, ``k`` of one length and a scalar ``a``."""
    return tuple(si + a * ki for si, ki in zip(s, k, strict=True))


@overload(axpy, inline="always")
def _axpy(s, a, k):
    if isinstance(s, nbtypes.BaseTuple):
        return _tuple_impl("impl", "s, a, k", "s[{i}] + a * k[{i}]", len(s))
    return None


def rk4_combine(s, c, k1, k2, k3, k4):  # pragma: no cover - replaced by the overload
    """``s + c (k1 + 2 k2 + 2 k3 + k4)`` elementwise (the RK4 update, c = h / 6)."""
    return tuple(
        si + c * (a + 2.0 * b + 2.0 * d + e)
        for si, a, b, d, e in zip(s, k1, k2, k3, k4, strict=True)
    )


@overload(rk4_combine, inline="always")
def _rk4_combine(s, c, k1, k2, k3, k4):
    if isinstance(s, nbtypes.BaseTuple):
        return _tuple_impl(
            "impl",
            "s, c, k1, k2, k3, k4",
            "s[{i}] + c * (k1[{i}] + 2.0 * k2[{i}] + 2.0 * k3[{i}] + k4[{i}])",
            len(s),
        )
    return None


def load(x):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the step binds it to a plant's load."""
    raise RuntimeError("the RK4 template is not meant to be called directly")


def rates(pp, w, t, s, tau):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the step binds it to a plant's rates."""
    raise RuntimeError("the RK4 template is not meant to be called directly")


def project(pp, s):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the step binds it to a plant's projection."""
    raise RuntimeError("the RK4 template is not meant to be called directly")


def _rk4_template(pp, w, t, h, x, tau):
    """Classical fourth-order Runge-Kutta step of ``h`` with ``tau`` and ``w`` held.

    Updates the plant state ``x`` (n,) in place, then applies the plant's projection.
    """
    s = load(x)
    half = 0.5 * h
    k1 = rates(pp, w, t, s, tau)
    k2 = rates(pp, w, t + half, axpy(s, half, k1), tau)
    k3 = rates(pp, w, t + half, axpy(s, half, k2), tau)
    k4 = rates(pp, w, t + h, axpy(s, h, k3), tau)
    s = project(pp, rk4_combine(s, h / 6.0, k1, k2, k3, k4))
    for i in range(len(s)):
        x[i] = s[i]


_STEPS: dict = {}


def rk4_for(plant_kernel):
    """The RK4 step ``step(pp, w, t, h, x, tau)`` of ``plant_kernel`` = (load, rates, project).

    Compiled once per kernel, named after its rates function, so numba's disk cache
    keeps one entry per plant.
    """
    key = tuple(id(f) for f in plant_kernel)
    if key not in _STEPS:
        p_load, p_rates, p_project = plant_kernel
        step = named_copy(
            _rk4_template,
            f"rk4_{_label(p_rates)}",
            {"load": p_load, "rates": p_rates, "project": p_project},
        )
        # keep the kernel alive with the copy, so its ids are never reused for another key
        _STEPS[key] = (plant_kernel, step)
    return _STEPS[key][1]


def step(pp, w, t, h, x, tau):  # pragma: no cover - placeholder, rebound per copy
    """Placeholder name; each compiled copy of the advance loop binds it to a plant's step."""
    raise RuntimeError("the advance template is not meant to be called directly")


def _advance_template(pp, w, k0, h, x, tau, n):
    """``n`` RK4 steps of ``h`` from step ``k0`` (t = k h) with ``tau`` held.

    ``w`` holds the exogenous rows of steps k0 .. k0 + n - 1 (one row when constant),
    the rows the closed loop reads at those steps.
    """
    has_w = w.shape[0] > 1
    for j in range(n):
        step(pp, w[j if has_w else 0], (k0 + j) * h, h, x, tau)


_ADVANCE: dict = {}


def advance_for(plant_kernel):
    """``advance(pp, w, k0, h, x, tau, n)``: n RK4 steps of ``plant_kernel``, compiled once."""
    key = tuple(id(f) for f in plant_kernel)
    if key not in _ADVANCE:
        adv = named_copy(
            _advance_template, f"advance_{_label(plant_kernel[1])}", {"step": rk4_for(plant_kernel)}
        )
        _ADVANCE[key] = (plant_kernel, adv)
    return _ADVANCE[key][1]
