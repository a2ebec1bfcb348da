"""The tracking observation of :class:`~auvtrack.envs.TrackingEnv` (defined in
:mod:`auvtrack.controllers.observation`, which the policy controller shares; re-exported
here, its historical place)."""

from __future__ import annotations

from ..controllers.observation import OBS_NAMES, _wrap, tracking_features, tracking_observation

__all__ = ["OBS_NAMES", "tracking_features", "tracking_observation", "_wrap"]
