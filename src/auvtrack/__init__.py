"""auvtrack: simulate, compare and tune trajectory-tracking controllers of marine vehicles.

The public face: it imports from the layers below (docs/design.md §1) and no module of the
package imports it back.
"""

from typing import TYPE_CHECKING

from . import (
    _jit_cache,  # noqa: F401  (must precede every numba decorator)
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
from ._version import __version__ as __version__
from .actuators import Saturation
from .scenarios import Scenario
from .sensors import SensorNoise
from .sim import BatchResult, Plant, Result, simulate, simulate_batch

if TYPE_CHECKING:
    from .run_folder import write_run


def __getattr__(name: str):
    # write_run lives in the runs layer, above config (pydantic) and plots (matplotlib):
    # `import auvtrack` stays free of both until a run folder is written
    if name == "write_run":
        from .run_folder import write_run  # deferred: config imports pydantic, plots matplotlib

        return write_run
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
