"""Experiments built on the simulator: the paper's experiment (tables, figures, report).

The names below are loaded on first use (PEP 562 module ``__getattr__``), so that a worker
process of :func:`reproduce` that imports :mod:`.runs` does not import the figures'
matplotlib, the report and the tuning with it.
"""

from __future__ import annotations

import importlib

__all__ = ["reproduce", "RUNS", "RunSpec", "PAPER_TABLE1", "PAPER_TABLE2", "PAPER_REDUCTIONS"]


def __getattr__(name: str):
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    # deferred: the experiment's face loads paper.py (matplotlib, the report) when read
    value = getattr(importlib.import_module(f"{__name__}.paper"), name)
    globals()[name] = value  # the next read is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
