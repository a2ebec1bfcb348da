"""Named fields of a flat float64 vector, their offsets derived from the declaration.

The compiled kernels read their parameters, inputs and running sums from flat float64
vectors by index. :class:`Fields` declares such a vector once, as ordered (name, width)
pairs, and derives every offset, so an index a kernel uses is a module constant computed
from the declaration (``A_IAE = ACC.at("iae")``), never a number kept by hand.
"""

from __future__ import annotations

__all__ = ["Fields"]


class Fields:
    """An ordered declaration of named fields of a flat vector, starting at ``start``.

    Parameters
    ----------
    *fields : (str, int)
        Name and width (number of float64 entries) of each field, in order.
    start : int
        Index of the first field (a block that follows another block).

    Examples
    --------
    >>> acc = Fields(("t0", 1), ("iae", 3), ("energy", 1))
    >>> acc.at("iae"), acc.at("energy"), acc.size, acc.end
    (1, 4, 5, 5)
    """

    def __init__(self, *fields: tuple[str, int], start: int = 0):
        self.start = int(start)
        self._at: dict[str, int] = {}
        self._width: dict[str, int] = {}
        off = self.start
        for name, width in fields:
            if name in self._at:
                raise ValueError(f"fields: {name} declared twice")
            if int(width) < 0:
                raise ValueError(f"fields: {name} has a negative width {width}")
            self._at[name] = off
            self._width[name] = int(width)
            off += int(width)
        self.end = off
        """Index just past the last field (where a following block starts)."""

    @property
    def size(self) -> int:
        """Number of entries of the block."""
        return self.end - self.start

    def at(self, name: str) -> int:
        """Index of the first entry of field ``name``."""
        return self._at[name]

    def width(self, name: str) -> int:
        """Number of entries of field ``name``."""
        return self._width[name]

    def slice(self, name: str) -> slice:
        """The entries of field ``name``, as a slice of the whole vector."""
        return slice(self._at[name], self._at[name] + self._width[name])

    def names(self) -> tuple[str, ...]:
        """The field names, in order."""
        return tuple(self._at)

    def __contains__(self, name: object) -> bool:
        return name in self._at

    def __repr__(self) -> str:
        inner = ", ".join(f"{n}[{self._at[n]}:{self._at[n] + self._width[n]}]" for n in self._at)
        return f"Fields({inner})"
