"""Input checks shared by every layer: one clear message naming the field."""

from __future__ import annotations

import numpy as np


class ConfigError(ValueError):
    """Bad user input. The message names the field and the reason."""


def vector(name: str, value, size: int, *, positive: bool = False,
           nonnegative: bool = False) -> np.ndarray:
    """Return ``value`` as a finite float64 vector of length ``size``.

    A scalar is broadcast. Raises :class:`ConfigError` naming ``name``.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected numbers, got {value!r}") from None
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    if arr.shape != (size,):
        raise ConfigError(f"{name}: expected {size} values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name}: values must be finite, got {arr.tolist()}")
    if positive and np.any(arr <= 0):
        raise ConfigError(f"{name}: values must be positive, got {arr.tolist()}")
    if nonnegative and np.any(arr < 0):
        raise ConfigError(f"{name}: values must be non-negative, got {arr.tolist()}")
    return arr.copy()


def scalar(name: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    """Return ``value`` as a finite float, raising :class:`ConfigError` naming ``name``."""
    if isinstance(value, bool):
        raise ConfigError(f"{name}: expected a number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected a number, got {value!r}") from None
    if not np.isfinite(out):
        raise ConfigError(f"{name}: must be finite, got {out}")
    if positive and out <= 0:
        raise ConfigError(f"{name}: must be positive, got {out}")
    if nonnegative and out < 0:
        raise ConfigError(f"{name}: must be non-negative, got {out}")
    return out


def choice(name: str, value: str, options) -> str:
    """Check that ``value`` is one of ``options``."""
    if value not in options:
        raise ConfigError(f"{name}: expected one of {sorted(options)}, got {value!r}")
    return value
