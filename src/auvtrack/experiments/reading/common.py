"""What the analyses of the reading share: the channels' symbols, how a percentage and a
triple of numbers are printed, and the record of a run that finished."""

from __future__ import annotations

import math

from ..runs import RunSpec
from ..tables import fmt

__all__ = ["SYM", "pct", "triple", "ok_record"]

SYM = {"x": "x", "y": "y", "psi": "ψ"}
"""Each channel as the texts print it."""


def pct(v, digits=1) -> str:
    """``v`` as a signed percentage, ``+1.2 %``; "—" when missing or not finite."""
    return "—" if v is None or not math.isfinite(v) else f"{v:+.{digits}f} %"


def triple(vals, f=lambda v: fmt(v, 3)) -> str:
    """The values (one per channel x, y, ψ) printed by ``f`` and joined by commas."""
    return ", ".join(f(v) for v in vals)


def ok_record(records: dict, spec: RunSpec | None) -> dict | None:
    """The record of the run ``spec`` when it ran and finished with status "ok", else None."""
    rec = records.get(spec.name) if spec is not None else None
    return rec if rec is not None and rec["status"] == "ok" else None
