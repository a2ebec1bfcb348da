"""Named copies of a jitted template, each with its own globals and its own disk cache.

numba does not reuse its disk cache for a jitted function that receives another jitted
function as an argument or through a closure, and it keys that cache by module and
function name. So a template whose callees differ per use (the RK4 step of each plant,
the closed loop of each controller and plant, the plant kernel of each set of
environment effects) is copied under a name of its own with those callees bound as
globals: :func:`named_copy`. Staleness across edits is handled by :mod:`._jit_cache`.

Below the packages that compose kernels (``environment``) and those that run them
(``sim``), so both use the one mechanism.
"""

from __future__ import annotations

import types

from numba import njit

from ._jit_cache import kernel_tag

__all__ = ["label", "named_copy"]


def named_copy(template, name: str, bindings: dict, **jit):
    """A copy of ``template`` named ``name`` whose globals include ``bindings``, compiled
    with ``njit(cache=True, **jit)``.

    numba's disk cache is keyed by module and function name, so each copy caches on its own.
    """
    glb = dict(template.__globals__)
    glb.update(bindings)
    fn = types.FunctionType(template.__code__, glb, name, template.__defaults__)
    fn.__qualname__ = name
    fn.__module__ = template.__module__
    fn.__doc__ = template.__doc__
    return njit(cache=True, **jit)(fn)


def label(fn) -> str:
    """module_name of a kernel, plus :func:`~auvtrack._jit_cache.kernel_tag` for a plugin's
    (so a copy that inlines a kernel from another package is recompiled when it changes)."""
    py = getattr(fn, "py_func", fn)
    return f"{py.__module__.replace('.', '_')}_{py.__name__}{kernel_tag(py)}"
