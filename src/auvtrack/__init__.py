"""auvtrack: simulate, compare and tune trajectory-tracking controllers of marine vehicles.

The public face: it imports from the layers below (docs/design.md §1) and no module of the
package imports it back.

Every public name is loaded on first use (PEP 562 module ``__getattr__``): ``import auvtrack``
loads neither numba nor numpy, so ``auvtrack --help`` and a script that only needs one corner
answer at once (issue 20 item 3). ``auvtrack.simulate`` imports the simulator, and with it
numba, the first time it is read; ``dir(auvtrack)`` and ``__all__`` list every name as before.

numba's compiled-code cache must be pointed at its directory before the first
``@njit(cache=True)`` decorator of the package runs (:mod:`auvtrack._jit_cache`). The package
used to import ``_jit_cache`` here, which imported numba (0.4-0.7 s) on every ``import
auvtrack``; instead a one-shot import hook runs ``_jit_cache`` the moment numba itself has been
imported, by whichever module of the package imports it first.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import sys

from ._version import __version__ as __version__

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing (10-40 ms)

if TYPE_CHECKING:
    from . import (
        controllers,
        environment,
        io,
        metrics,
        observers,
        references,
        scenarios,
        vehicles,
    )
    from ._validation import ConfigError
    from .actuators import Saturation
    from .run_folder import write_run
    from .scenarios import Scenario
    from .sensors import SensorNoise
    from .sim import BatchResult, Plant, Result, simulate_batch
    from .sim.simulate import simulate

_NAMES = {
    "BatchResult": "sim",
    "ConfigError": "_validation",
    "Plant": "sim",
    "Result": "sim",
    "Saturation": "actuators",
    "Scenario": "scenarios",
    "SensorNoise": "sensors",
    "simulate": "sim",
    "simulate_batch": "sim",
    # the runs layer, above config (pydantic) and plots (matplotlib)
    "write_run": "run_folder",
}
"""Public name -> the module (relative to the package) that defines it."""

_MODULES = frozenset(
    {
        "controllers",
        "environment",
        "io",
        "metrics",
        "observers",
        "references",
        "scenarios",
        "vehicles",
    }
)
"""Public subpackages and modules, importable as attributes (``auvtrack.vehicles``)."""

__all__ = [
    "BatchResult",
    "ConfigError",
    "Plant",
    "Result",
    "Saturation",
    "Scenario",
    "SensorNoise",
    "controllers",
    "environment",
    "io",
    "metrics",
    "observers",
    "references",
    "scenarios",
    "simulate",
    "simulate_batch",
    "vehicles",
    "write_run",
]


def __getattr__(name: str):
    if name in _MODULES:
        # deferred: a public subpackage is imported when it is first read (numba, numpy)
        module = importlib.import_module(f"{__name__}.{name}")
    elif name in _NAMES:
        # deferred: the module defining a public name is imported when it is first read
        module = importlib.import_module(f"{__name__}.{_NAMES[name]}")
        module = getattr(module, name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = module  # the next read is a plain attribute
    return module


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


class _ConfigureJitCacheAfterNumba:
    """Import :mod:`auvtrack._jit_cache` right after numba's own ``__init__`` has run.

    A finder (the protocol of :class:`importlib.abc.MetaPathFinder`, not the class: importing
    ``importlib.abc`` costs 60 ms) for the name ``numba`` only: it finds numba as the path
    finder would and wraps its loader so that, once numba is executed, ``_jit_cache``
    configures numba's cache directory and its validation before the importing module
    reaches its first decorator.
    It removes itself at its first use, so it costs nothing afterwards.
    """

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "numba":
            return None
        _remove_hook()
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None:
            return spec
        spec.loader = _ThenJitCache(spec.loader)  # type: ignore[assignment]  # the protocol
        return spec


class _ThenJitCache:
    """numba's loader, followed by the import of :mod:`auvtrack._jit_cache`."""

    def __init__(self, loader) -> None:
        self.loader = loader

    def create_module(self, spec):
        return self.loader.create_module(spec)

    def exec_module(self, module) -> None:
        # numba's module keeps its own loader: tools that read __loader__ see no difference
        module.__loader__ = self.loader
        if module.__spec__ is not None:
            module.__spec__.loader = self.loader
        self.loader.exec_module(module)
        importlib.import_module(f"{__name__}._jit_cache")


def _remove_hook() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _ConfigureJitCacheAfterNumba)]


if "numba" in sys.modules:  # numba came first (the user's own import): configure it now
    importlib.import_module(f"{__name__}._jit_cache")
else:
    sys.meta_path.insert(0, _ConfigureJitCacheAfterNumba())
