"""JSON and CSV as auvtrack writes them: strict JSON (NaN and inf become null), CSV with
empty cells for missing or non-finite numbers, both written atomically."""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from .atomic import write_text

__all__ = ["json_clean", "write_json", "csv_text", "write_csv", "csv_columns"]


def json_clean(obj):
    """A copy of ``obj`` that strict JSON can hold.

    numpy arrays and scalars become Python lists and numbers, tuples become
    lists, dict keys become strings and NaN / inf become ``None`` (``null``):
    JSON has no NaN, and ``json.dumps`` would otherwise write the invalid
    token ``NaN`` that most readers refuse.
    """
    if isinstance(obj, dict):
        return {str(k): json_clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_clean(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json(path, obj, *, indent: int | None = 2) -> Path:
    """Write ``json_clean(obj)`` as strict JSON to ``path``, atomically."""
    return write_text(path, json.dumps(json_clean(obj), indent=indent, allow_nan=False) + "\n")


def _cell(value):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, (list, dict)):
        return json.dumps(json_clean(value))
    if isinstance(value, np.floating):
        return "" if not math.isfinite(float(value)) else float(value)
    return value


def csv_columns(rows: Iterable[dict]) -> list[str]:
    """Every key of ``rows``, in the order they first appear."""
    cols: dict[str, None] = {}
    for r in rows:
        for k in r:
            cols.setdefault(k, None)
    return list(cols)


def csv_text(
    rows: Iterable[dict], columns: Sequence[str] | None = None, *, header: bool = True
) -> str:
    """Rows as CSV text: one column per key (``columns`` or every key), empty cells for
    missing values, None and NaN / inf; lists and tables as JSON."""
    rows = list(rows)
    cols = list(columns) if columns is not None else csv_columns(rows)
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    if header:
        writer.writerow(cols)
    for r in rows:
        writer.writerow([_cell(r.get(c)) for c in cols])
    return buf.getvalue()


def write_csv(path, rows: Iterable[dict], columns: Sequence[str] | None = None) -> Path:
    """Write ``rows`` as CSV (see :func:`csv_text`) to ``path``, atomically."""
    return write_text(path, csv_text(rows, columns))
