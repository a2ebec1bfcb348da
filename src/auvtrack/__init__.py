"""auvtrack: simulate, compare and tune trajectory-tracking controllers of marine vehicles."""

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
from .actuators import Saturation
from .io import write_run
from .scenarios import Scenario
from .sensors import SensorNoise
from .sim import BatchResult, Plant, Result, simulate, simulate_batch

__version__ = "0.1.0"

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
