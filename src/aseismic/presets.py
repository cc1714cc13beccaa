"""Named presets: a registry per kind of thing (damper models, the start points of a damper fit,
structures, rigs), filled by plugins.

The toolkit ships no presets of its own: :data:`DAMPER_MODELS`, :data:`DAMPER_STARTS`,
:data:`STRUCTURES` and :data:`RIGS` start empty. A package registers its presets through the Python entry
point group ``aseismic.presets``: each entry point names a function of no arguments that calls
:meth:`PresetRegistry.register` on the registries it fills. The entry points are loaded once, on
the first lookup or listing in any registry, so ``import aseismic`` stays light and the toolkit
never names the packages that extend it.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable
from importlib import metadata

from aseismic.errors import InputError, InputTypeError

__all__ = ["DAMPER_MODELS", "DAMPER_STARTS", "ENTRY_POINT_GROUP", "RIGS", "STRUCTURES", "LazyFactory",
           "PresetRegistry"]

ENTRY_POINT_GROUP = "aseismic.presets"
"""The entry point group whose functions register presets."""

_plugins_loaded = False


def _load_plugins() -> None:
    """Call every ``aseismic.presets`` entry point once (one call per entry point value, however many
    distributions declare it)."""
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    loaded = set()
    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        if entry.value not in loaded:
            loaded.add(entry.value)
            entry.load()()


def _key(name: str, field: str) -> str:
    if not isinstance(name, str):
        raise InputTypeError(f"must be a preset name (a string), got {type(name).__name__}", field=field)
    return name.strip().lower().replace(" ", "-")


class PresetRegistry:
    """The presets of one ``kind`` of thing: each a name, a factory of no arguments and its source.

    Names are compared with case and surrounding spaces ignored and inner spaces read as hyphens
    (``" Table 7.2"`` is ``"table-7.2"``). Looking up or listing presets first loads the plugins of
    the entry point group :data:`ENTRY_POINT_GROUP`.

    Parameters
    ----------
    kind : str
        What the presets are, for messages (``"damper model"``, ``"structure"``, ``"rig"``).

    Examples
    --------
    A package of one's own registers its presets from a function of no arguments

    >>> from aseismic import ShearBuilding
    >>> buildings = PresetRegistry("structure")
    >>> def register():
    ...     buildings.register("one-story", lambda: ShearBuilding([1000.0], [[0.0]], [[1.0e6]]),
    ...                        "a 1000 kg, 1 MN/m story")
    >>> register()
    >>> buildings.get("One-Story").mass.shape, buildings.source("one-story")
    ((1, 1), 'a 1000 kg, 1 MN/m story')

    and declares that function in its ``pyproject.toml``, so that the presets are there once it is
    installed, whether or not it is imported::

        [project.entry-points."aseismic.presets"]
        my_lab = "my_lab.presets:register"
    """

    def __init__(self, kind: str):
        self.kind = kind
        self._factories: dict[str, tuple[Callable[[], object], str]] = {}

    def register(self, name: str, factory: Callable[[], object], source: str) -> None:
        """Register ``factory`` under ``name``; registering the same factory again changes nothing.

        Parameters
        ----------
        name : str
            The preset's name, as configs write it (stored in its compared form).
        factory : callable
            Called with no arguments on each :meth:`get`, it returns the preset's object (a
            :class:`LazyFactory` imports its module only then).
        source : str
            Where the preset's values come from, one line.

        Raises
        ------
        InputError
            ``name`` already names another factory, or ``factory`` is not callable.

        Examples
        --------
        >>> registry = PresetRegistry("number")
        >>> registry.register("two", lambda: 2, "arithmetic")
        >>> registry.names()
        ('two',)
        """
        key = _key(name, "name")
        if not callable(factory):
            raise InputTypeError(f"must be callable, got {type(factory).__name__}", field="factory")
        if key in self._factories and self._factories[key][0] != factory:
            raise InputError(f"the {self.kind} preset {key!r} is already registered", field="name")
        self._factories[key] = (factory, str(source))

    def get(self, name: str, field: str = "preset"):
        """A new object of the preset ``name``.

        Parameters
        ----------
        name : str
            A registered name (case and spaces ignored).
        field : str, optional
            The input ``name`` came from, named by the error.

        Returns
        -------
        object
            What the preset's factory returns.

        Raises
        ------
        InputError
            ``name`` is no registered preset (the message lists the known ones) or not a string.

        Examples
        --------
        >>> registry = PresetRegistry("number")
        >>> registry.register("two", lambda: 2, "arithmetic")
        >>> registry.get(" Two ")
        2
        >>> registry.get("three", field="config.number")
        Traceback (most recent call last):
        ...
        aseismic.errors.InputError: config.number: unknown number preset 'three'; choose from ['two']
        """
        return self._entry(name, field)[0]()

    def names(self) -> tuple[str, ...]:
        """The registered names, sorted.

        Returns
        -------
        tuple of str
            Each in its compared form.

        Examples
        --------
        >>> PresetRegistry("number").names()
        ()
        """
        return tuple(sorted(self._factories_loaded()))

    def source(self, name: str, field: str = "preset") -> str:
        """Where the preset ``name``'s values come from.

        Parameters
        ----------
        name : str
            A registered name (case and spaces ignored).
        field : str, optional
            The input ``name`` came from, named by the error.

        Returns
        -------
        str
            The source given to :meth:`register`.

        Raises
        ------
        InputError
            ``name`` is no registered preset.

        Examples
        --------
        >>> registry = PresetRegistry("number")
        >>> registry.register("two", lambda: 2, "arithmetic")
        >>> registry.source("two")
        'arithmetic'
        """
        return self._entry(name, field)[1]

    def __contains__(self, name) -> bool:
        """Whether ``name`` (a string; case and spaces ignored) is a registered preset."""
        return isinstance(name, str) and _key(name, "name") in self._factories_loaded()

    def _factories_loaded(self) -> dict:
        _load_plugins()
        return self._factories

    def _entry(self, name: str, field: str) -> tuple[Callable[[], object], str]:
        key = _key(name, field)
        factories = self._factories_loaded()
        if key not in factories:
            raise InputError(f"unknown {self.kind} preset {name!r}; choose from {sorted(factories)}", field=field)
        return factories[key]


@dataclasses.dataclass(frozen=True)
class LazyFactory:
    """A factory named by ``target``, ``"module:function"``: calling it imports the module and returns
    ``function(*arguments)``, so registering a preset imports nothing heavy.

    Parameters
    ----------
    target : str
        ``"package.module:function"``, as an entry point names an object.
    arguments : tuple, optional
        Passed to the function.

    Examples
    --------
    >>> LazyFactory("math:hypot", (3.0, 4.0))()
    5.0
    """

    target: str
    arguments: tuple = ()

    def __call__(self):
        module, _, name = self.target.partition(":")
        return getattr(importlib.import_module(module), name)(*self.arguments)


DAMPER_MODELS = PresetRegistry("damper model")
"""Damper parameter sets (:mod:`aseismic.devices`), e.g. for a config's ``[device] preset``."""
DAMPER_STARTS = PresetRegistry("damper start")
"""The start point of a damper fit, by parameter class name (:func:`~aseismic.identify.damper.default_start`)."""
STRUCTURES = PresetRegistry("structure")
"""Structures (:mod:`aseismic.structures`), e.g. for a config's ``[structure] preset``."""
RIGS = PresetRegistry("rig")
"""The laboratory's rigs and damper rigs (:mod:`aseismic.lab`), for an experiment's ``[rig] preset``."""
