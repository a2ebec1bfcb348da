"""What a case gives back: an outcome dict, and the one for a case that raised.

An outcome has ``status`` ("ok", "diverged" or "error"), ``t_stop``, ``message`` and
every metric of :data:`METRIC_COLUMNS` (summed in the loop at every step). A stack of
many runs turns each outcome into its row (a sweep's, a campaign's).
"""

from __future__ import annotations

from ..sim.accumulate import METRICS as METRIC_COLUMNS

__all__ = ["METRIC_COLUMNS", "error_outcome"]


def error_outcome(exc: BaseException) -> dict:
    """The outcome of a case that raised: ``status = "error"``, the error in ``message``."""
    return {"status": "error", "message": f"{type(exc).__name__}: {exc}"}
