"""The search space of a controller: its declared option bounds, and its defaults in them."""

from __future__ import annotations

import numpy as np

from ..._validation import ConfigError
from ...config import controller_option_names
from ...controllers import controller_class

__all__ = ["defaults_in_space", "search_space"]


def search_space(kind: str) -> dict[str, tuple]:
    """Option -> (low, high, log, integer) of controller ``kind``: its declared search bounds.

    From each option's ``search`` interval (``controllers/options/``). A vector
    option is searched as one number for all three channels; one whose default
    differs per channel (e.g. ``initial_inertia``), and a nullable option whose
    default is None (resolved by a rule), are held at their defaults. The scale is
    logarithmic when the interval is positive and spans a factor of 10 or more.
    """
    cls = controller_class(kind)
    out = {}
    for name, (lo, hi) in cls.options.search_space().items():
        opt = cls.options[name]
        d = opt.default
        if d is None or (opt.kind == "vector" and len(set(np.atleast_1d(d).tolist())) > 1):
            continue
        out[name] = (lo, hi, bool(lo > 0 and hi / lo >= 10), opt.kind == "int")
    if not out:
        raise ConfigError(f"--controller: {kind!r} declares no option bounds to tune within")
    return out


def defaults_in_space(kind: str, space: dict) -> dict:
    """The controller's default value of each searched option (trial 0 of a study)."""
    names = controller_option_names(kind)
    out = {}
    for opt, (lo, hi, _, integer) in space.items():
        d = np.atleast_1d(np.asarray(names[opt], dtype=float))[0]
        if lo <= d <= hi:
            out[opt] = int(d) if integer else float(d)
    return out
