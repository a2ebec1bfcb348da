"""The pydantic model of ``[controller]``, generated from the options of a controller.

:meth:`Options.model <auvtrack.controllers.options.Options.model>` calls
:func:`options_model`; the config's discriminated union on ``controller.kind`` has one
such model per registered controller. pydantic is imported by the two functions here,
when a config is read, not by ``import auvtrack``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np

from .option import Option

if TYPE_CHECKING:
    from .collection import Options

__all__ = ["annotation", "options_model"]

BOUNDS = ("gt", "ge", "lt", "le")


def annotation(opt: Option):
    """The Python type of the option's TOML value (for the pydantic model)."""
    # deferred: pydantic is the config's edge, not imported by `import auvtrack`
    from pydantic import Field

    t: Any  # a type, or a typing form built at run time for pydantic
    if opt.kind == "bool":
        t = bool
    elif opt.kind == "str":
        t = str
    elif opt.kind == "choice":
        t = Literal[tuple(opt.choices or ())]
    elif opt.names:  # a number or one of the names
        t = (int if opt.kind == "int" else float) | Literal[opt.names]
    elif opt.kind == "points":
        t = list[Annotated[list[float], Field(min_length=opt.size, max_length=opt.size)]]
    elif opt.kind == "int":
        t = int
    elif opt.kind == "float":
        t = float
    else:
        bounds = {k: getattr(opt, k) for k in BOUNDS if getattr(opt, k) is not None}
        t = Annotated[
            list[Annotated[float, Field(**bounds)]],
            Field(min_length=opt.size, max_length=opt.size),
        ]
    return t | None if opt.nullable else t


def _validator(opt: Option):
    """``value -> opt.check(value)`` in the model's own form (a vector as a list)."""

    def validate(value):
        v = opt.check(value)
        return v.tolist() if isinstance(v, np.ndarray) else v

    return validate


def options_model(options: Options, kind: str):
    """The pydantic model of ``[controller]`` for ``controller.kind = kind``.

    Fields are the options (typed, with bounds, descriptions and the option's
    unit, symbol, equation and search interval as JSON-schema extras) plus the
    tag ``kind``; unknown keys are refused. Each field is checked by the same
    :meth:`Option.check` as the constructor, so both give the same message.
    """
    # deferred: pydantic is the config's edge, not imported by `import auvtrack`
    from pydantic import BeforeValidator, ConfigDict, Field, create_model

    fields: dict[str, Any] = {"kind": (Literal[kind], Field(kind, description="controller"))}
    for opt in options:
        extra = {
            k: v
            for k, v in (("unit", opt.unit), ("symbol", opt.symbol), ("equation", opt.equation))
            if v
        }
        if opt.search is not None:
            extra["search"] = list(opt.search)
        bounds = (
            {}  # a vector's bounds are its elements'; a name or a point has none (check)
            if opt.kind in ("vector", "points") or opt.names
            else {k: getattr(opt, k) for k in BOUNDS if getattr(opt, k) is not None}
        )
        check = _validator(opt)
        # defaults in the model's own form (a vector: 3); ... makes a required field
        default = ... if opt.required else check(opt.default)
        fields[opt.name] = (
            Annotated[annotation(opt), BeforeValidator(check)],
            Field(default, description=opt.doc, json_schema_extra=extra, **bounds),
        )
    title = "".join(part.capitalize() for part in kind.replace("_", "-").split("-"))
    return create_model(
        f"{title}ControllerConfig", __config__=ConfigDict(extra="forbid", frozen=True), **fields
    )
