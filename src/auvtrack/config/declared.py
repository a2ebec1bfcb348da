"""A ``[section]`` of the config declared as controller options are: one
:class:`~auvtrack.controllers.options.Option` per key (name, default, kind, bounds, unit,
description), from which the section's pydantic model, its resolved-TOML comments and its
row of the configuration page's key table are derived.

The model validates with pydantic's own constraints (``gt``, ``ge``, ``le``, a length, a
``Literal``), so a wrong value is reported exactly as by a model written by hand: the
field path, then the reason (:func:`.errors._pydantic_message`). A vector's bounds apply
to each element and name it (``initial.position[1]``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal

from pydantic import Field, create_model

from ..controllers.options import Option, Options
from .fields import _length, _Section

__all__ = ["Declared", "section_keys", "section_model"]

BOUNDS = ("gt", "ge", "lt", "le")


class Declared(_Section):
    """Base of a section generated from its declaration (:attr:`declaration`)."""

    declaration: ClassVar[Options] = Options()
    """The keys of the section, one :class:`~auvtrack.controllers.options.Option` each."""

    if TYPE_CHECKING:
        # the fields are made at run time from the declaration: for the type checker only
        def __getattr__(self, name: str) -> Any: ...


def _bounds(opt: Option) -> dict:
    return {k: getattr(opt, k) for k in BOUNDS if getattr(opt, k) is not None}


def _bounded(t: Any, opt: Option) -> Any:
    bounds = _bounds(opt)
    return Annotated[t, Field(**bounds)] if bounds else t


def annotation(opt: Option) -> Any:
    """The pydantic type of key ``opt``: its kind, bounds, length and extra validators."""
    t: Any
    if opt.kind == "bool":
        t = bool
    elif opt.kind == "str":
        t = str
    elif opt.kind == "choice":
        t = Literal[tuple(opt.choices or ())]
    elif opt.kind == "int":
        t = _bounded(int, opt)
    elif opt.kind == "float":
        t = _bounded(float, opt)
    elif opt.low is None and opt.high is None:  # a vector: its length
        t = Annotated[list[float], _length(opt.size)]
    else:  # a vector with bounds on each element, then its length
        t = Annotated[list[Annotated[float, Field(**_bounds(opt))]], _length(opt.size)]
    if opt.validators:
        t = Annotated[(t, *opt.validators)]
    return t | None if opt.nullable else t


def _default(opt: Option):
    # a vector's default in the model's own form (a list, as TOML gives it back)
    return list(opt.default) if opt.kind == "vector" else opt.default


def section_model(
    name: str, options: Options, doc: str, module: str, base: type[Declared] = Declared
) -> Any:
    """The pydantic model of a ``[section]`` declared by ``options``: a subclass of
    ``base`` (:class:`Declared` or a subclass of it adding methods; frozen, unknown keys
    refused, no coercion) called ``name``, to be bound to that name in ``module`` (so it
    pickles by reference)."""
    fields: dict[str, Any] = {
        opt.name: (annotation(opt), Field(_default(opt), description=opt.doc)) for opt in options
    }
    model = create_model(name, __base__=base, __doc__=doc, __module__=module, **fields)
    model.declaration = options
    return model


def section_keys(title: str, options: Options) -> list[str]:
    """The dotted keys of ``[title]`` as the configuration page's key table lists them."""
    return [f"{title}.{opt.name}" for opt in options]
