"""A ``[section]`` of the config declared as controller options are: one
:class:`~auvtrack.controllers.options.Option` per key (name, default, kind, bounds, unit,
description), from which the section's pydantic model, its resolved-TOML comments and its
row of the configuration page's key table are derived.

The model validates with pydantic's own constraints (``gt``, ``ge``, ``le``, a length, a
``Literal``), so a wrong value is reported exactly as by a model written by hand: the
field path, then the reason (:func:`.errors._pydantic_message`). A vector's bounds apply
to each element and name it (``initial.position[1]``); a list of points' to each
coordinate (``reference.waypoints[2][0]``), its count checked after its points; a number
that may be a name (``sensor_noise.hold``) takes a name or else a number checked as any.

A section is written once, as a class with its docstring (and any methods or further
fields) decorated by :func:`declared`, which returns the generated model::

    @declared(SIMULATION)
    class SimulationConfig(Declared):
        '''``[simulation]``: timing, seed and stop rule of one run.'''
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, TypeVar

from pydantic import AfterValidator, Field, PlainSerializer, WrapValidator, create_model

from ..controllers.options import Option, Options
from ..options.option import is_number
from .fields import _length, _Section

__all__ = ["Declared", "declared", "section_keys", "section_model"]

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


def _vector(opt: Option) -> Any:
    if opt.low is None and opt.high is None:  # a vector: its length
        return Annotated[list[float], _length(opt.size)]
    # a vector with bounds on each element, then its length
    return Annotated[list[Annotated[float, Field(**_bounds(opt))]], _length(opt.size)]


def _at_least_count(opt: Option) -> AfterValidator:
    def check(points: list) -> list:
        bad = opt.count_error(len(points))
        if bad:
            raise ValueError(bad)
        return points

    return AfterValidator(check)


def _or_names(opt: Option) -> WrapValidator:
    """One of ``opt.names`` as it is, else a number validated by the field's own type."""

    def check(value, number):
        if isinstance(value, str) and value in opt.names:
            return value
        if not is_number(value):
            raise ValueError(f"expected {opt.number_or_names()}, got {value!r}")
        return number(value)

    return WrapValidator(check, json_schema_input_type=_number_or_names(opt))


def _number_or_names(opt: Option) -> Any:
    return (int if opt.kind == "int" else float) | Literal[opt.names]


def _as_it_is(value):
    return value


def annotation(opt: Option) -> Any:
    """The pydantic type of key ``opt``: its kind, bounds, length, names and extra
    validators."""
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
    elif opt.kind == "points":  # each point a vector, then their count
        point = _vector(opt)
        t = Annotated[list[point], _at_least_count(opt)]  # type: ignore[valid-type]
    else:
        t = _vector(opt)
    if opt.validators:
        t = Annotated[(t, *opt.validators)]
    if opt.names:  # around the number's own checks, so they apply to a number only
        # and written back as it is, a name or a number (the number's type would warn)
        t = Annotated[
            t, _or_names(opt), PlainSerializer(_as_it_is, return_type=_number_or_names(opt))
        ]
    return t | None if opt.nullable else t


def _default(opt: Option):
    # a vector's default in the model's own form (a list, as TOML gives it back)
    if opt.required:
        return ...  # pydantic's required field: "reference.path: required"
    if opt.kind == "points":
        return [list(p) for p in opt.default]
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


D = TypeVar("D", bound=type[Declared])


def declared(options: Options) -> Callable[[D], D]:
    """Class decorator: the model of a ``[section]`` declared by ``options``, from the class
    written.

    The class (a subclass of :class:`Declared`) gives the model its name, module and
    docstring, each written once, and is its base, so its methods and any field written
    by hand (``outages``) are the model's; the declared keys follow them. The type
    checker sees the class as written (keys read as ``Any``, :class:`Declared`).
    """

    def make(cls: D) -> D:
        return section_model(cls.__name__, options, cls.__doc__ or "", cls.__module__, base=cls)

    return make


def section_keys(title: str, options: Options) -> list[str]:
    """The dotted keys of ``[title]`` as the configuration page's key table lists them."""
    return [f"{title}.{opt.name}" for opt in options]
