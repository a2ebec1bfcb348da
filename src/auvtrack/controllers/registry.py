"""The controller registry: built-in controllers and plugins, loaded when first asked for.

A controller is registered by name with a ``"module:Class"`` string (the built-ins in
:data:`auvtrack.controllers.BUILTIN`) or through the entry-point group
``auvtrack.controllers`` of another installed package::

    # pyproject.toml of the other package
    [project.entry-points."auvtrack.controllers"]
    my-ctrl = "my_package.controller:MyController"

Then ``controller.kind = "my-ctrl"`` works in a config for ``auvtrack run`` and
``auvtrack sweep``. Entry points are discovered (their names read, nothing imported)
the first time a name is not a built-in; a class is imported the first time it is
asked for. A plugin that fails to import, or is not a
:class:`~auvtrack.controllers.Controller` whose ``name`` is its entry-point name,
raises :class:`PluginError`: one line naming the plugin and the reason. A plugin
cannot replace a built-in of the same name (the built-in wins).
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import MutableMapping

from .._validation import ConfigError
from .base import Controller

GROUP = "auvtrack.controllers"


class PluginError(ConfigError):
    """A registered controller that cannot be used (import error, not a Controller)."""


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def load_spec(spec: str):
    """The object named by ``"module:attr"`` (``attr`` may be dotted)."""
    module, _, attr = spec.partition(":")
    obj = importlib.import_module(module)
    for part in attr.split(".") if attr else ():
        obj = getattr(obj, part)
    return obj


class Registry(MutableMapping):
    """``{name: Controller subclass}``, with lazy ``"module:Class"`` entries and plugins.

    Assigning a class (``CONTROLLERS["mine"] = MyController``) registers it for this
    process; assigning a ``"module:Class"`` string registers it lazily.
    """

    def __init__(self, entries: dict, group: str = GROUP):
        self._specs: dict[str, str] = {}
        self._classes: dict[str, type] = {}
        self._group = group
        self._plugins: dict[str, object] | None = None  # name -> EntryPoint, when discovered
        for name, value in entries.items():
            self[name] = value

    # --- discovery -----------------------------------------------------------------
    def plugins(self) -> dict:
        """Entry points of the group that are not built-in names: ``{name: EntryPoint}``."""
        if self._plugins is None:
            try:
                found = importlib.metadata.entry_points(group=self._group)
            except Exception as exc:  # a broken installation must not break the built-ins
                raise PluginError(
                    f"controller plugins ({self._group}): cannot list "
                    f"entry points: {_first_line(exc)}"
                ) from None
            self._plugins = {
                ep.name: ep
                for ep in found
                if ep.name not in self._specs and ep.name not in self._classes
            }
        return self._plugins

    def refresh(self) -> None:
        """Forget the discovered plugins (e.g. after installing one in this process)."""
        for name in list(self._plugins or ()):
            self._classes.pop(name, None)
        self._plugins = None

    def loaded(self) -> dict:
        """The classes imported so far (built-ins and plugins used), without importing more."""
        return dict(self._classes)

    # --- the mapping -----------------------------------------------------------------
    def __getitem__(self, name):
        if name in self._classes:
            return self._classes[name]
        if name in self._specs:
            cls = self._check(name, load_spec(self._specs[name]), self._specs[name])
        else:
            ep = self.plugins().get(name) if isinstance(name, str) else None
            if ep is None:
                raise KeyError(name)
            try:
                obj = ep.load()
            except Exception as exc:
                raise PluginError(
                    f"controller plugin {name!r} ({ep.value}) does not load: {_first_line(exc)}"
                ) from None
            cls = self._check(name, obj, ep.value)
        self._classes[name] = cls
        return cls

    def _check(self, name: str, obj, where: str):
        if not (isinstance(obj, type) and issubclass(obj, Controller)):
            raise PluginError(
                f"controller plugin {name!r} ({where}) is not a subclass of "
                f"auvtrack.controllers.Controller, got {obj!r}"
            )
        if obj.name != name:
            raise PluginError(
                f"controller plugin {name!r} ({where}): its class has "
                f"name = {obj.name!r}; the registered name must be the same"
            )
        return obj

    def __contains__(self, name) -> bool:
        return (
            name in self._classes
            or name in self._specs
            or (isinstance(name, str) and name in self.plugins())
        )

    def _names(self) -> list[str]:
        names = list(dict.fromkeys([*self._specs, *self._classes]))
        return names + [n for n in self.plugins() if n not in names]

    def __iter__(self):
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    def __setitem__(self, name: str, value) -> None:
        if isinstance(value, str):
            self._specs[name] = value
            self._classes.pop(name, None)
        else:
            self._classes[name] = value
        if self._plugins is not None:
            self._plugins.pop(name, None)

    def __delitem__(self, name: str) -> None:
        if name not in self._specs and name not in self._classes:
            raise KeyError(name)
        self._specs.pop(name, None)
        self._classes.pop(name, None)

    def __repr__(self) -> str:
        return f"Registry({self._names()})"
