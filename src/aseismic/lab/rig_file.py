"""A rig as a TOML file: every part of a :class:`~aseismic.lab.rig.Rig` as a table of its
parameters (SI), so a laboratory describes its rig as data, and every preset can be written out.

::

    name = "notre-dame-bracing"
    [frame]                    # the floors' masses (kg), modes (Hz), damping, shapes: any number
    masses = [227.0, 227.0, 227.0]
    ...
    [actuator]                 # the servo-hydraulic actuator and its configuration
    [table]                    # the shake table
    [sensors.a1]               # one table per channel: span (±10 V), noise floor (SI)
    span = 20.0
    noise = 0.002
    [mass_driver]              # optional: the active mass driver, [tendons], [attachment]

:func:`write_rig` writes it (``aseismic experiment CONFIG --write-rig PATH``), :func:`read_rig`
reads it (``[rig] file = "rig.toml"`` in an experiment's config), each part validated by its own
class; a key a part does not have, a missing one, or a value of the wrong kind is an error naming
it (``rig.frame.masses``). A rig has as many floors as ``frame.masses`` holds (its torsion's
``sensor_shape`` one number per floor, its sensors ``a1``…``an``) and one actuator: several
(``[[actuator]]``) are an error naming ``rig.actuator``.

A damper rig (:class:`~aseismic.lab.damper_rig.DamperRig`: the frame with an MR damper in place
of the bracing) is the same file with the rig under ``[rig]`` and the damper beside it::

    name = "notre-dame-damper"
    v_max = 2.25               # V, the largest command
    [damper]                   # the generalized model's parameters (aseismic.devices)
    [driver]                   # the current driver: resistance, inductance, loop_gain, max_current
    [rig]                      # the rig as above, its parts as [rig.frame], [rig.sensors.a1], …
    name = "notre-dame-damper-frame"

>>> import pathlib, tempfile
>>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
>>> path = write_rig(pathlib.Path(tempfile.mkdtemp()) / "rig.toml", notre_dame_bracing())
>>> read_rig(path) == notre_dame_bracing()
True
"""

from __future__ import annotations

import dataclasses
import json
import tomllib
import types
import typing
from pathlib import Path

from aseismic.atomic import write_text
from aseismic.devices.models import GeneralizedParameters
from aseismic.errors import InputError, InputTypeError
from aseismic.lab.damper_rig import CurrentDriver, DamperRig
from aseismic.lab.rig import Rig, Sensor

__all__ = ["read_rig", "rig_from_table", "rig_to_toml", "write_rig"]

MAX_RIG_BYTES = 1 << 20


def rig_to_toml(rig: Rig | DamperRig) -> str:
    """``rig`` as TOML text (see the module docstring).

    Parameters
    ----------
    rig : Rig or DamperRig
        Any rig (a preset, or one changed with :func:`~aseismic.lab.presets.with_parameters`), or
        a damper rig.

    Returns
    -------
    str

    Raises
    ------
    InputError
        On ``rig`` for something that is neither.
    """
    if isinstance(rig, DamperRig):
        lines = [f"# the damper rig {rig.name!r}: every parameter in SI (aseismic.lab.damper_rig)",
                 f"name = {json.dumps(rig.name)}", f"v_max = {_value(rig.v_max)}",
                 "", "[damper]", *_assignments(rig.damper), "", "[driver]", *_assignments(rig.driver),
                 "", "[rig]", f"name = {json.dumps(rig.rig.name)}", *_part_lines(rig.rig, "rig.")]
        return "\n".join(lines) + "\n"
    if not isinstance(rig, Rig):
        raise InputTypeError(f"must be a Rig or a DamperRig, got {type(rig).__name__}", field="rig")
    lines = [f"# the rig {rig.name!r}: every parameter in SI (aseismic.lab.rig)", f"name = {json.dumps(rig.name)}",
             *_part_lines(rig, "")]
    return "\n".join(lines) + "\n"


def _part_lines(rig: Rig, prefix: str) -> list[str]:
    """Each part of ``rig`` as a table, its name prefixed by ``prefix``."""
    lines = []
    for field in dataclasses.fields(rig):
        value = getattr(rig, field.name)
        if field.name == "sensors":
            for channel, sensor in value.items():
                lines += ["", f"[{prefix}sensors.{channel}]", *_assignments(sensor)]
        elif dataclasses.is_dataclass(value):
            lines += ["", f"[{prefix}{field.name}]", *_assignments(value)]
    return lines


def _assignments(part) -> list[str]:
    return [f"{field.name} = {_value(getattr(part, field.name))}" for field in dataclasses.fields(part)]


def _value(value) -> str:
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_value(item) for item in value) + "]"
    if isinstance(value, str):
        return json.dumps(value)
    return repr(float(value))


def write_rig(path, rig: Rig | DamperRig) -> Path:
    """Write ``rig`` (a Rig or a DamperRig) as TOML to ``path`` (atomically); :func:`read_rig`
    reads it back equal.

    Returns
    -------
    Path

    Raises
    ------
    InputError
        On ``rig`` for something that is neither, on ``path`` for an unwritable path.
    """
    return write_text(Path(path), rig_to_toml(rig), "path")


def read_rig(path, field: str = "rig") -> Rig | DamperRig:
    """The rig or damper rig a TOML file describes (at most 1 MiB).

    Parameters
    ----------
    path : path-like
        The file.
    field : str
        The config key it came from, named in the errors about the file itself.

    Returns
    -------
    Rig or DamperRig
        A damper rig where the file has a ``[damper]`` table.

    Raises
    ------
    InputError
        On ``field`` for a missing, oversized or invalid file; naming the key (``rig.frame.masses``)
        for a part's unknown, missing or bad value, the file in the message.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field=field)
    if path.stat().st_size > MAX_RIG_BYTES:
        raise InputError(f"{path} is {path.stat().st_size} bytes; a rig file is at most {MAX_RIG_BYTES}", field=field)
    try:
        table = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path} is not valid TOML ({exc})", field=field) from None
    try:
        return rig_from_table(table)
    except InputError as exc:
        raise InputError(f"{exc.message} (in {path})", field=exc.field) from None


def rig_from_table(table: dict, field: str = "rig") -> Rig | DamperRig:
    """The rig of a TOML table (see the module docstring), each part built and validated by its
    class, or the damper rig of a table with a ``[damper]``; errors name the key under ``field``."""
    if not isinstance(table, dict):
        raise InputTypeError("must be a table", field=field)
    if "damper" in table:
        return _damper_rig(table, field)
    hints = typing.get_type_hints(Rig)
    _known(table, [f.name for f in dataclasses.fields(Rig)], field)
    values = {}
    for part in dataclasses.fields(Rig):
        where = f"{field}.{part.name}"
        if part.name not in table:
            if part.default is dataclasses.MISSING:
                raise InputError("is required", field=where)
            continue
        value = table[part.name]
        if isinstance(value, list) and part.name != "name":
            raise InputError(f"a rig has one {part.name}; {len(value)} given ([[{part.name}]]) are not supported",
                             field=where)
        if part.name == "name":
            if not isinstance(value, str):
                raise InputTypeError(f"must be a string, got {value!r}", field=where)
            values["name"] = value
        elif part.name == "sensors":
            if not isinstance(value, dict) or not value:
                raise InputError("must be one table per channel, [sensors.<channel>]", field=where)
            values["sensors"] = {key: _part(Sensor, item, f"{where}.{key}") for key, item in value.items()}
        else:
            values[part.name] = _part(_class(hints[part.name]), value, where)
    try:
        return Rig(**values)
    except InputError as exc:  # the rig's own fields are rig.<part> or <part>.<key>
        name = exc.field or ""
        raise exc.with_field(field + name[3:] if name.startswith("rig.") else f"{field}.{name}") from None


def _damper_rig(table: dict, field: str) -> DamperRig:
    _known(table, ["name", "v_max", "damper", "driver", "rig"], field)
    for key in ("name", "v_max", "driver", "rig"):
        if key not in table:
            raise InputError("is required", field=f"{field}.{key}")
    if not isinstance(table["name"], str):
        raise InputTypeError(f"must be a string, got {table['name']!r}", field=f"{field}.name")
    if not isinstance(table["rig"], dict) or "damper" in table["rig"]:
        raise InputError("must be the frame's rig table ([rig], [rig.frame], …)", field=f"{field}.rig")
    try:
        return DamperRig(table["name"], rig_from_table(table["rig"], f"{field}.rig"),
                         _part(GeneralizedParameters, table["damper"], f"{field}.damper"),
                         _part(CurrentDriver, table["driver"], f"{field}.driver"),
                         _converted(table["v_max"], f"{field}.v_max"))
    except InputError as exc:
        raise exc if (exc.field or "").startswith(field) else exc.with_field(f"{field}.{exc.field}") from None


def _class(hint):
    """The dataclass of a part's annotation (``MassDriver | None`` → MassDriver)."""
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        return next(arg for arg in typing.get_args(hint) if arg is not type(None))
    return hint


def _part(kind, table, where: str):
    """One part (a dataclass of floats and tuples of floats) from its table."""
    if not isinstance(table, dict):
        raise InputTypeError(f"must be a table of {kind.__name__}'s parameters, got {table!r}", field=where)
    fields = dataclasses.fields(kind)
    _known(table, [f.name for f in fields], where)
    values = {}
    for item in fields:
        if item.name not in table:
            if item.default is dataclasses.MISSING and item.default_factory is dataclasses.MISSING:
                raise InputError("is required", field=f"{where}.{item.name}")
            continue
        values[item.name] = _converted(table[item.name], f"{where}.{item.name}")
    try:
        return kind(**values)
    except InputError as exc:  # a part names its own fields <part>.<key>
        name = exc.field or ""
        raise exc.with_field(where + ("." + name.split(".", 1)[1] if "." in name else "")) from None
    except TypeError as exc:
        raise InputError(f"is not a valid {kind.__name__} ({exc})", field=where) from None


def _converted(value, where: str):
    """A number, or a list (of lists) of numbers as tuples; text and tables are refused."""
    if isinstance(value, list):
        return tuple(_converted(item, where) for item in value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputTypeError(f"must be a number or a list of numbers, got {value!r}", field=where)
    return float(value)


def _known(table: dict, keys, where: str) -> None:
    unknown = sorted(set(table) - set(keys))
    if unknown:
        raise InputError(f"unknown key; known: {list(keys)}", field=f"{where}.{unknown[0]}")
