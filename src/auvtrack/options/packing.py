"""The parameter vector a compiled kernel reads, laid out from the options.

A :class:`Layout` lists the entries of the vector in order (options by name, derived
quantities as :class:`Entry`) and gives each a constant offset, which the kernels read as
compile-time constants.
"""

from __future__ import annotations

# The kernels' parameter offsets are computed here (Layout), so this file is part of the
# JIT cache key: _jit_cache.source_digest hashes every file that mentions njit.
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .option import Option

if TYPE_CHECKING:
    from .collection import Options

__all__ = ["Entry", "Layout"]


@dataclass(frozen=True)
class Entry:
    """A derived entry of a parameter vector: ``size`` floats computed by ``value(ctrl)``.

    ``size`` is an int, or the name of an integer option whose value is the size
    (such entries sit at the end of a :class:`Layout`).
    """

    name: str
    size: int | str
    value: Callable[[Any], Any]
    doc: str = ""


class Layout:
    """The parameter vector a kernel reads: named entries in order, offsets derived.

    Each entry is an option name (packed by :meth:`Option.code`: the value, a
    choice's code, a flag as 1/0) or an :class:`Entry`. Entries whose size is an
    option (e.g. ``n_neurons`` RBF centres) come last; :meth:`offset` is a constant
    for every entry up to the first of them, which is what a kernel needs.
    """

    def __init__(self, options: Options, *entries: str | Entry):
        self.options = options
        self.entries: list[Entry | Option] = []
        seen = set()
        variable = False
        for e in entries:
            item = options[e] if isinstance(e, str) else e
            if item.name in seen:
                raise ValueError(f"layout: entry {item.name} twice")
            if isinstance(item, Entry) and item.name in options:
                raise ValueError(
                    f"layout: entry {item.name} has an option's name; "
                    f"name the option itself instead"
                )
            seen.add(item.name)
            size = self._size_of(item)
            if isinstance(size, str):
                variable = True
            elif variable:
                raise ValueError(f"layout: fixed-size entry {item.name} after a variable one")
            self.entries.append(item)
        self._offsets: dict[str, int] = {}
        off = 0
        for item in self.entries:
            self._offsets[item.name] = off
            size = self._size_of(item)
            if isinstance(size, str):
                break
            off += size
        self.fixed_size = off
        """Number of leading entries of constant size (the first variable entry starts here)."""

    @staticmethod
    def _size_of(item) -> int | str:
        if isinstance(item, Entry):
            return item.size
        return item.size if item.kind == "vector" else 1

    def offset(self, name: str) -> int:
        """Offset of entry ``name``; only for entries before and at the first variable one."""
        if name not in self._offsets:
            raise KeyError(f"layout: {name} has no constant offset")
        return self._offsets[name]

    def names(self) -> list[str]:
        return [e.name for e in self.entries]

    def pack(self, ctrl) -> np.ndarray:
        """The parameter vector of ``ctrl`` (float64, one entry after the other)."""
        parts = []
        for item in self.entries:
            size = self._size_of(item)
            n = int(getattr(ctrl, size)) if isinstance(size, str) else size
            if isinstance(item, Entry):
                v = np.asarray(item.value(ctrl), dtype=np.float64).reshape(-1)
            else:
                v = np.atleast_1d(item.code(getattr(ctrl, item.name)))
            if v.shape != (n,):
                raise ValueError(f"layout: entry {item.name} has {v.size} values, expected {n}")
            parts.append(v)
        return np.concatenate(parts) if parts else np.zeros(0)

    def markdown_table(self) -> str:
        """Offsets and sizes, for the documentation."""
        rows = ["| offset | entry | size |", "|---|---|---|"]
        for item in self.entries:
            off = self._offsets.get(item.name)
            rows.append(f"| {'' if off is None else off} | `{item.name}` | {self._size_of(item)} |")
        return "\n".join(rows)
