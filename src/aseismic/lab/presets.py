"""Rigs by name (the registry :data:`~aseismic.presets.RIGS`, filled by the packages that register
presets, :mod:`aseismic.presets`) and a rig with some of its parameters changed (:func:`with_parameters`)."""

from __future__ import annotations

import dataclasses

from aseismic.errors import InputError
from aseismic.lab.rig import Rig
from aseismic.presets import RIGS

__all__ = ["PARTS", "RIGS", "preset", "with_parameters"]

PARTS = ("frame", "torsion", "actuator", "table", "tendons")
"""The parts of a :class:`~aseismic.lab.rig.Rig` whose fields :func:`with_parameters` sets."""


def preset(name: str):
    """The rig registered as ``name`` (case and spaces ignored), a new one per call.

    Parameters
    ----------
    name : str
        A name of :data:`RIGS`.

    Returns
    -------
    Rig or DamperRig
        What the preset's factory builds.

    Raises
    ------
    InputError
        ``name`` is not registered (field ``rig.preset``; the message lists the names).

    Examples
    --------
    >>> preset("no-such-rig")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    aseismic.errors.InputError: rig.preset: unknown rig preset 'no-such-rig'; choose from [...]
    """
    return RIGS.get(name, field="rig.preset")


def with_parameters(rig: Rig, parameters: dict) -> Rig:
    """``rig`` with ``parameters`` replaced: dotted names ``<part>.<field>`` of a part of
    :data:`PARTS` (e.g. ``"table.mass"``) or ``"sensors.<channel>.span"``/``".noise"``.

    Parameters
    ----------
    rig : Rig
        The rig to change.
    parameters : dict
        Dotted name → value, SI; a vector parameter takes a list.

    Returns
    -------
    Rig
        A new rig.

    Raises
    ------
    InputError
        An unknown name or a bad value, naming ``rig.parameters.<name>`` (the message lists the
        names the rig has).

    Examples
    --------
    >>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing  # a rig to change
    >>> heavier = with_parameters(notre_dame_bracing(), {"table.mass": 300.0, "frame.damping": [0.005, 0.004, 0.004]})
    >>> heavier.table.mass, heavier.frame.damping
    (300.0, (0.005, 0.004, 0.004))
    """
    for name, value in parameters.items():
        field = f"rig.parameters.{name}"
        part, _, key = name.partition(".")
        if part == "sensors":
            rig = _with_sensor(rig, key, value, field)
            continue
        component = _component(rig, part)
        if component is None or key not in {f.name for f in dataclasses.fields(component)}:
            raise InputError(f"unknown rig parameter; known: {_settable(rig)}", field=field)
        current = getattr(component, key)
        if isinstance(current, tuple) != isinstance(value, list):
            raise InputError(f"must be {'a list' if isinstance(current, tuple) else 'a number'}, got {value!r}",
                             field=field)
        new = tuple(value) if isinstance(value, list) else value
        try:
            rig = dataclasses.replace(rig, **{part: dataclasses.replace(component, **{key: new})})
        except InputError as exc:
            raise exc.with_field(field) from None
    return rig


def _component(rig: Rig, part: str):
    """The rig's part ``part`` whose fields a parameter may set (None: not such a part)."""
    return getattr(rig, part, None) if part in PARTS else None


def _settable(rig: Rig) -> list[str]:
    """The dotted names :func:`with_parameters` can set on ``rig``'s parts."""
    return sorted(f"{part}.{field.name}" for part in PARTS if (component := _component(rig, part)) is not None
                  for field in dataclasses.fields(component))


def _with_sensor(rig: Rig, key: str, value, field: str) -> Rig:
    channel, _, attribute = key.partition(".")
    if channel not in rig.sensors or attribute not in ("span", "noise"):
        raise InputError(f"must be sensors.<channel>.span or .noise, channels {sorted(rig.sensors)}", field=field)
    try:
        sensor = dataclasses.replace(rig.sensors[channel], **{attribute: value})
    except InputError as exc:
        raise exc.with_field(field) from None
    return dataclasses.replace(rig, sensors={**rig.sensors, channel: sensor})
