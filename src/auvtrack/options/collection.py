"""What a controller (or a config section) accepts: an ordered collection of
:class:`~.option.Option`.

:class:`Options` checks a controller's keywords (:meth:`Options.resolve`), gives its
constructor's signature, its defaults and a tuner's search box, and hands the collection
to what is derived from it: the parameter vector (:meth:`Options.layout`), the pydantic
model (:meth:`Options.model`) and the documentation's tables.
"""

from __future__ import annotations

import difflib
import inspect
from dataclasses import replace

from .._validation import ConfigError
from .docs import markdown_table, numpydoc
from .option import Option
from .packing import Entry, Layout
from .schema import options_model

__all__ = ["Options"]


class Options:
    """An ordered collection of :class:`Option`: what a controller accepts.

    ``Options(opt_a, opt_b, ...)``; ``a + b`` joins two collections (names must not
    repeat), :meth:`replace` changes fields of some options (e.g. another default).
    """

    def __init__(self, *options: Option):
        self._by_name: dict[str, Option] = {}
        for opt in options:
            if not isinstance(opt, Option):
                raise TypeError(f"Options takes Option declarations, got {opt!r}")
            if opt.name in self._by_name:
                raise ValueError(f"option {opt.name} declared twice")
            self._by_name[opt.name] = opt
        self._model_cache: dict[str, type] = {}

    # --- a collection -----------------------------------------------------------
    def __iter__(self):
        return iter(self._by_name.values())

    def __len__(self) -> int:
        return len(self._by_name)

    def __contains__(self, name) -> bool:
        return name in self._by_name

    def __getitem__(self, name: str) -> Option:
        return self._by_name[name]

    def __add__(self, other: Options) -> Options:
        return Options(*self, *other)

    def __repr__(self) -> str:
        return f"Options({', '.join(self._by_name)})"

    def names(self) -> list[str]:
        return list(self._by_name)

    def replace(self, **changes: dict) -> Options:
        """A copy with ``name={field: value, ...}`` applied to the named options."""
        unknown = set(changes) - set(self._by_name)
        if unknown:
            raise KeyError(f"no options {sorted(unknown)}")
        return Options(*(replace(o, **changes[o.name]) if o.name in changes else o for o in self))

    def layout(self, *entries: str | Entry) -> Layout:
        """The parameter vector of these options: see :class:`Layout`."""
        return Layout(self, *entries)

    def defaults(self) -> dict:
        """``{name: default}`` of every option that has one (not the required ones)."""
        return {o.name: o.default for o in self if not o.required}

    def search_space(self) -> dict[str, tuple[float, float]]:
        """``{name: (low, high)}`` of every tunable number option (the tuner's box)."""
        return {o.name: o.search for o in self if o.search is not None}

    # --- checking ---------------------------------------------------------------
    def unknown_message(self, key: str, owner: str) -> str:
        hint = difflib.get_close_matches(str(key), self.names(), n=1)
        extra = f"; did you mean {hint[0]!r}?" if hint else ""
        return f"{key}: unknown option for controller {owner!r}{extra}"

    def resolve(self, given: dict, owner: str = "controller") -> dict:
        """Every option's value: ``given`` checked, the rest from the defaults.

        Raises :class:`~auvtrack.ConfigError` naming the option (one line): unknown
        names (with a did-you-mean hint), wrong types, values out of bounds.
        """
        for key in given:
            if key not in self._by_name:
                raise ConfigError(self.unknown_message(key, owner))
        out = {}
        for opt in self:
            if opt.required and opt.name not in given:
                raise ConfigError(f"{opt.name}: required")
            value = given.get(opt.name, opt.default)
            try:
                out[opt.name] = opt.check(value)
            except ValueError as exc:
                raise ConfigError(f"{opt.name}: {exc}") from None
        return out

    def signature(self) -> inspect.Signature:
        """``(self, *, name=default, ...)``: the constructor's signature (a required
        option without a default)."""
        params = [inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)]
        params += [
            inspect.Parameter(
                o.name,
                inspect.Parameter.KEYWORD_ONLY,
                default=inspect.Parameter.empty if o.required else o.default,
            )
            for o in self
        ]
        return inspect.Signature(params)

    def model(self, kind: str):
        """The pydantic model of ``[controller]`` for ``controller.kind = kind``
        (:func:`.schema.options_model`, built once per kind)."""
        if kind not in self._model_cache:
            self._model_cache[kind] = options_model(self, kind)
        return self._model_cache[kind]

    # --- documentation ------------------------------------------------------------
    def markdown_table(self) -> str:
        """The options as a Markdown table (:func:`.docs.markdown_table`)."""
        return markdown_table(self)

    def numpydoc(self) -> str:
        """A numpydoc ``Parameters`` section, the class docstring's (:func:`.docs.numpydoc`)."""
        return numpydoc(self)
