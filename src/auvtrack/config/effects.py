"""A ``[section]`` per registered environment effect that declares its keys, derived from
:data:`auvtrack.environment.registry.EFFECTS`: nothing here names an effect.

An effect with ``options`` (see :class:`~auvtrack.environment.effects.Effect`) gets a
section titled by its name, with an ``enabled`` key first (off by default; on when the
table is given, :func:`auvtrack.config.environment.switch_on_given`) and then its own
keys. The section's model is generated from that declaration (:func:`.declared.section_model`),
so its errors read as every section's ("wind.speed: ..."); :class:`.sections.Config` gets
a field per section, the loader builds every enabled one with the effect's
``from_section`` (:func:`effect_settings`) and the resolved TOML writes every one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..environment.registry import EFFECTS
from ..options import Option, Options
from .declared import Declared, section_model

__all__ = ["EFFECT_SECTIONS", "effect_settings"]


def _model_name(title: str) -> str:
    return "".join(part.title() for part in title.split("_")) + "Config"


def _section(effect) -> type[Declared]:
    enabled = Option(
        "enabled", False, doc=f"add the {effect.name} force (on when [{effect.name}] is given)"
    )
    model = section_model(
        _model_name(effect.name),
        Options(enabled, *effect.options),
        effect.section_doc or f"``[{effect.name}]``: the {effect.name} force.",
        __name__,
    )
    globals()[model.__name__] = model  # bound in this module, so a config pickles by reference
    return model


EFFECT_SECTIONS: dict[str, Any] = {e.name: _section(e) for e in EFFECTS if e.options is not None}
"""The section model of each registered effect that declares its keys, by its title."""

# an effect declares options and from_section together (Effect.__post_init__)
_FROM_SECTION: dict[str, Callable[[Any], Any]] = {
    e.name: e.from_section for e in EFFECTS if e.from_section is not None
}


def effect_settings(cfg) -> tuple:
    """The settings of every registered effect whose section of ``cfg`` is enabled, in the
    registry's order (a :class:`~auvtrack.environment.Environment`'s ``effects``)."""
    out = []
    for title, build in _FROM_SECTION.items():
        section = getattr(cfg, title)
        if section.enabled:
            out.append(build(section))
    return tuple(out)
