"""Gymnasium environments (optional: ``pip install auvtrack[gym]``).

Importing this package registers ``"auvtrack/Tracking-v0"`` with Gymnasium when
Gymnasium is installed; it never needs Gymnasium itself. Using
:class:`TrackingEnv` without Gymnasium raises an ImportError saying what to install.

>>> import gymnasium, auvtrack.envs                      # doctest: +SKIP
>>> env = gymnasium.make("auvtrack/Tracking-v0")         # doctest: +SKIP

``gymnasium.make("auvtrack.envs:auvtrack/Tracking-v0")`` imports this package itself.
"""

from __future__ import annotations

from types import ModuleType

ENV_ID = "auvtrack/Tracking-v0"

_gym: ModuleType | None
try:
    import gymnasium as _gym
except ImportError:  # pragma: no cover - exercised only without the extra
    _gym = None

if _gym is not None and ENV_ID not in _gym.registry:
    _gym.register(id=ENV_ID, entry_point="auvtrack.envs.tracking:TrackingEnv")


def __getattr__(name):
    if name == "TrackingEnv":
        from .tracking import TrackingEnv  # deferred: it needs Gymnasium, an optional extra

        return TrackingEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["ENV_ID", "TrackingEnv"]
