"""Blocks shared by the sections of the reproduction report.

The report (:mod:`.report`) is a list of blocks rendered by :mod:`auvtrack.io.blocks`;
the sections written elsewhere (the paper read closer in :mod:`.reading`, the table of
every controller tuned equally in :mod:`.tuned`) build their blocks with the helpers
here, so the report imports those modules and none of them imports the report.
"""

from __future__ import annotations

from collections.abc import Sequence

from .tables import fmt

__all__ = ["table_block"]


def table_block(rows: Sequence[dict], columns: Sequence[tuple[str, str]]) -> tuple:
    """A ``("table", header, rows)`` block: one row per dict, cells formatted by :func:`fmt`.

    Parameters
    ----------
    rows : sequence of dict
        The table's rows; a key a row lacks is printed as "—".
    columns : sequence of (key, header)
        Which key of each row goes in which column, in order.
    """
    return ("table", [h for _, h in columns], [[fmt(r.get(k)) for k, _ in columns] for r in rows])
