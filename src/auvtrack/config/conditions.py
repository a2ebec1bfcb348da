"""The paper's design conditions (ESO, Theorem 2) for the proposed controller of a config."""

from __future__ import annotations

from .._validation import ConfigError
from ..conditions import gain_conditions
from .controller import _make_controller
from .loading import parse_config
from .sections import Config

__all__ = ["check_conditions"]


def check_conditions(config=None) -> list[dict]:
    """Evaluate the checkable conditions for the proposed controller of ``config``.

    Parameters
    ----------
    config : Config or dict, optional
        Default: the paper scenario. ``controller.kind`` must be "proposed".

    Returns
    -------
    list of dict
        The rows of :func:`auvtrack.conditions.gain_conditions` for the config's
        controller options and ``[vehicle]`` inertia.
    """
    cfg = config if isinstance(config, Config) else parse_config(config)
    if cfg.controller.kind != "proposed":
        raise ConfigError(
            f"controller.kind: the conditions are those of the proposed "
            f"controller, got {cfg.controller.kind!r}"
        )
    ctrl = _make_controller("proposed", dict(cfg.controller.options))
    return gain_conditions(ctrl, cfg.vehicle.mass)
