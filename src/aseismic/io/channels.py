"""Channel maps: how a laboratory's columns become the package's signals, in SI.

A channel map says, per channel, the package's signal ``name``, the ``column`` (or dataset, or
.mat field) it is read from, the ``unit`` of the value after calibration (one of
:data:`aseismic.units.UNITS`), the ``sensitivity`` (file units per ``unit``: V per g when the file
holds volts, 1 when it holds the unit), the ``offset`` (file units), the ``polarity`` (+1 or −1)
and, optionally, its ``location`` and ``filter`` (text, carried into the record's calibration).
A reading ``r`` becomes

    value = polarity · (r − offset) / sensitivity   [unit],   value_SI = factor(unit) · value.

In TOML (its own file, or inline in a config as ``[[channel]]`` tables)::

    [[channel]]
    name = "a1"          # the package's signal name
    column = "ACC1"      # column or dataset in the file
    unit = "g"
    sensitivity = 0.1    # V per g: the file holds volts
    offset = 0.0         # V
    polarity = -1

The same attributes on an HDF5 dataset (``unit``, ``sensitivity``, ``offset``, ``polarity``) say
what the dataset holds, and are applied when it is read without a map.

>>> found = ChannelMap.from_tables([{"name": "a1", "column": "ACC1", "unit": "g", "sensitivity": 0.1,
...                                  "offset": 0.01, "polarity": -1}])
>>> values, _ = found.apply({"ACC1": np.array([0.11, -0.09])})
>>> np.round(values["a1"], 5).tolist()
[-9.80665, 9.80665]
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.units import unit_factor

__all__ = ["Channel", "ChannelMap", "read_channel_map", "CALIBRATION_KEYS"]

CALIBRATION_KEYS = ("unit", "sensitivity", "offset", "polarity")
"""The attributes of a dataset that convert its values (the rest only describe it)."""
TEXT_KEYS = ("location", "filter")
KEYS = ("name", "column", *CALIBRATION_KEYS, *TEXT_KEYS)
MAX_MAP_BYTES = 1 << 20


@dataclasses.dataclass(frozen=True)
class Channel:
    """One channel of a map (see the module docstring); ``field`` is where it was written
    (``channel[2]``), for the errors about it.

    Parameters
    ----------
    name, column : str
        The package's signal name; the column, dataset or field in the file.
    unit : str
        The unit after calibration, one of :data:`aseismic.units.UNITS`.
    sensitivity : float
        File units per ``unit`` (> 0).
    offset : float
        File units subtracted before scaling.
    polarity : int
        +1 or −1.
    location, filter : str
        Descriptions, carried into the record's calibration.
    field : str
        Where the channel was written (``channel[2]``), the prefix of its errors' fields.

    Raises
    ------
    InputError
        On ``field.key`` for an unknown unit, a sensitivity that is not > 0, a polarity other than ±1.

    Examples
    --------
    >>> Channel("x1", "LVDT_1", "mm", sensitivity=0.5).convert(np.array([1.0])).tolist()
    [0.002]
    """

    name: str
    column: str
    unit: str
    sensitivity: float = 1.0
    offset: float = 0.0
    polarity: int = 1
    location: str = ""
    filter: str = ""
    field: str = "channel"

    def __post_init__(self):
        for key in ("name", "column", "unit", "location", "filter"):
            value = getattr(self, key)
            if not isinstance(value, str) or (key in ("name", "column") and not value.strip()):
                raise InputError(f"must be {'a non-empty' if key in ('name', 'column') else 'a'} string, got "
                                 f"{value!r}", field=f"{self.field}.{key}")
        unit_factor(self.unit, f"{self.field}.unit")
        sensitivity = _validate.finite_number(self.sensitivity, f"{self.field}.sensitivity")
        if sensitivity <= 0:
            raise InputError(f"must be > 0 (file units per {self.unit}; the sign goes in polarity), got "
                             f"{sensitivity:g}", field=f"{self.field}.sensitivity")
        object.__setattr__(self, "sensitivity", sensitivity)
        object.__setattr__(self, "offset", _validate.finite_number(self.offset, f"{self.field}.offset"))
        if isinstance(self.polarity, bool) or self.polarity not in (1, -1):
            raise InputError(f"must be 1 or -1, got {self.polarity!r}", field=f"{self.field}.polarity")
        object.__setattr__(self, "polarity", int(self.polarity))

    @property
    def si_unit(self) -> str:
        """The SI unit of the converted values (``"m/s2"`` for ``"g"``)."""
        return unit_factor(self.unit)[1]

    def convert(self, readings: np.ndarray) -> np.ndarray:
        """``polarity · (readings − offset) / sensitivity`` in ``unit``, then SI (NaN stays NaN)."""
        factor = unit_factor(self.unit)[0]
        return self.polarity * (np.asarray(readings, dtype=float) - self.offset) * (factor / self.sensitivity)

    def readings(self, values: np.ndarray) -> np.ndarray:
        """The inverse of :meth:`convert`: what the file holds for ``values`` in SI,
        ``polarity · value / factor(unit) · sensitivity + offset`` (to write records in a lab's form).

        Examples
        --------
        >>> channel = Channel("a1", "ACC1", "g", sensitivity=0.1, offset=0.02, polarity=-1)
        >>> round(float(channel.readings(np.array([9.80665]))[0]), 12)
        -0.08
        """
        factor = unit_factor(self.unit)[0]
        return self.polarity * np.asarray(values, dtype=float) * (self.sensitivity / factor) + self.offset

    @property
    def gain(self) -> float:
        """SI per file unit: ``polarity · factor(unit) / sensitivity`` (a response's scale)."""
        return self.polarity * unit_factor(self.unit)[0] / self.sensitivity

    def attributes(self) -> dict:
        """What the converted channel holds and where it came from: the record's calibration."""
        described = {"unit": self.si_unit, "column": self.column, "source_unit": self.unit,
                     "source_sensitivity": self.sensitivity, "source_offset": self.offset,
                     "source_polarity": self.polarity}
        return described | {key: getattr(self, key) for key in TEXT_KEYS if getattr(self, key)}


@dataclasses.dataclass(frozen=True)
class ChannelMap:
    """The channels of a map, by signal name (distinct names).

    Parameters
    ----------
    channels : tuple of Channel
        One per signal.
    source : str
        Where the map was read (a file name), named in its errors.

    Examples
    --------
    >>> ChannelMap.from_tables([{"name": "f", "column": "LOAD", "unit": "kN"}]).names
    ('f',)
    """

    channels: tuple[Channel, ...]
    source: str = ""

    def __post_init__(self):
        if not self.channels:
            raise InputError("names no channel; give one [[channel]] table per channel", field="channel")
        seen = {}
        for channel in self.channels:
            if channel.name in seen:
                raise InputError(f"signal {channel.name!r} is also {seen[channel.name]}.name",
                                 field=f"{channel.field}.name")
            seen[channel.name] = channel.field

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(channel.name for channel in self.channels)

    @classmethod
    def from_tables(cls, tables, source: str = "", key: str = "channel") -> "ChannelMap":
        """The map of a list of ``[[channel]]`` tables (as TOML reads them).

        Parameters
        ----------
        tables : list of dict
            Each with the keys of the module docstring (``name``, ``column``, ``unit`` required).
        source : str
            The file the tables came from (for the errors), empty when inline.
        key : str
            The tables' key as written (``channel``), the head of every error's field.

        Returns
        -------
        ChannelMap

        Raises
        ------
        InputError
            Naming the key as written, e.g. ``channel[2].sensitivity``, for a missing or unknown
            key or a bad value.
        """
        if not isinstance(tables, list) or not all(isinstance(table, dict) for table in tables):
            raise InputError("must be [[channel]] tables", field=key)
        channels = []
        for k, table in enumerate(tables):
            field = f"{key}[{k}]"
            unknown = sorted(set(table) - set(KEYS))
            if unknown:
                raise InputError(f"unknown key(s) {unknown}; known: {list(KEYS)}", field=f"{field}.{unknown[0]}")
            for required in ("name", "column", "unit"):
                if required not in table:
                    raise InputError("is required", field=f"{field}.{required}")
            channels.append(Channel(**table, field=field))
        try:
            return cls(tuple(channels), source)
        except InputError as exc:
            raise exc.with_field(exc.field.replace("channel", key, 1)) from None

    def apply(self, columns: dict) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """The signals (SI) of a file's ``columns`` (column → readings) and their calibration; a
        channel whose column the file lacks is left out (a test need not record every channel:
        :meth:`require` checks that each is found somewhere).

        Parameters
        ----------
        columns : dict
            Column name → 1-D readings, as the file holds them.

        Returns
        -------
        (dict, dict)
            Signal name → values in SI; signal name → :meth:`Channel.attributes`.
        """
        values, calibration = {}, {}
        for channel in self.channels:
            if channel.column in columns:
                values[channel.name] = channel.convert(columns[channel.column])
                calibration[channel.name] = channel.attributes()
        return values, calibration

    def require(self, found, where: str, columns=()) -> None:
        """Every channel is among the signals ``found`` in the files read (``where``).

        Raises
        ------
        InputError
            On ``channel[k].column`` for the first channel no file held, with the ``columns`` seen.
        """
        for channel in self.channels:
            if channel.name not in found:
                seen = f" (columns: {sorted(columns)})" if columns else ""
                raise InputError(f"column {channel.column!r} is not in {where}{seen}", field=channel.field + ".column")

    def channel(self, name: str, field: str = "channel") -> Channel:
        """The channel of signal ``name``.

        Raises
        ------
        InputError
            On ``field`` when the map has no such signal.
        """
        for channel in self.channels:
            if channel.name == name:
                return channel
        raise InputError(f"the channel map has no signal {name!r} (it maps {list(self.names)})", field=field)

    def response_factor(self, output: str, input: str, field: str = "channel") -> float:
        """The factor that turns a measured response of ``output`` to ``input`` (signal names), in
        file units per file unit (V/V), into SI: gain(output) / gain(input) (:attr:`Channel.gain`).

        Raises
        ------
        InputError
            On ``field`` for a signal the map lacks.

        Examples
        --------
        >>> found = ChannelMap.from_tables([{"name": "a1", "column": "A", "unit": "g", "sensitivity": 0.1},
        ...                                 {"name": "xg_dd", "column": "T", "unit": "g", "sensitivity": 0.5}])
        >>> found.response_factor("a1", "xg_dd")
        5.0
        """
        return self.channel(output, field).gain / self.channel(input, field).gain

    def rename(self, column: str) -> str:
        """The signal name of ``column`` (a file's ``excited`` attribute), or ``column`` itself."""
        return next((channel.name for channel in self.channels if channel.column == column), column)


def read_channel_map(path) -> ChannelMap:
    """The channel map in a TOML file of ``[[channel]]`` tables.

    Parameters
    ----------
    path : path-like
        The file (at most 1 MiB).

    Returns
    -------
    ChannelMap

    Raises
    ------
    InputError
        On ``channels`` for a missing, oversized or invalid file; naming the key as written
        (``channel[2].unit``) for a bad entry, the file named in the message.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "channels.toml"
    >>> _ = path.write_text('[[channel]]\\nname = "a1"\\ncolumn = "ACC1"\\nunit = "g"\\nsensitivity = 0.1\\n')
    >>> read_channel_map(path).channels[0].sensitivity
    0.1
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="channels")
    if path.stat().st_size > MAX_MAP_BYTES:
        raise InputError(f"{path} is {path.stat().st_size} bytes; a channel map is at most {MAX_MAP_BYTES}",
                         field="channels")
    try:
        content = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path} is not valid TOML ({exc})", field="channels") from None
    unknown = sorted(set(content) - {"channel"})
    if unknown or "channel" not in content:
        raise InputError(f"{path} must hold [[channel]] tables only, has {sorted(content)}", field="channels")
    try:
        return ChannelMap.from_tables(content["channel"], str(path))
    except InputError as exc:
        raise InputError(f"{exc.message} (in {path})", field=exc.field) from None


def calibrated(columns: dict, attributes: dict, where: str) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
    """Datasets converted by their own attributes (a dataset with a ``unit`` attribute is read as
    :class:`Channel` of that unit, sensitivity, offset and polarity; one without is taken as SI),
    and what each holds afterwards (its other attributes kept)."""
    values, calibration = {}, {}
    for key, readings in columns.items():
        found = _described(attributes.get(key, {}))
        if "unit" not in found:
            values[key] = readings
            if found:
                calibration[key] = found
            continue
        channel = Channel(key, key, **{k: _plain(found[k]) for k in CALIBRATION_KEYS if k in found},
                          field=f"{where}.{key}")
        values[key] = channel.convert(readings)
        described = {k: v for k, v in found.items() if k not in CALIBRATION_KEYS}
        calibration[key] = described | {"unit": channel.si_unit}
        if channel.unit != channel.si_unit or channel.sensitivity != 1 or channel.offset or channel.polarity != 1:
            calibration[key] |= {"source_unit": channel.unit, "source_sensitivity": channel.sensitivity,
                                 "source_offset": channel.offset, "source_polarity": channel.polarity}
    return values, calibration


def _described(attributes: dict) -> dict:
    """A dataset's attributes as plain text and numbers; others (arrays, flags) are left out,
    except the calibration keys, kept as stored for :class:`Channel` to judge."""
    found = {}
    for key, value in attributes.items():
        value = _plain(value)
        if key in CALIBRATION_KEYS or isinstance(value, str) or (
                isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value)):
            found[key] = value
    return found


def _plain(value):
    """An HDF5 attribute as a Python value (bytes → str, 0-d arrays → scalars)."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.reshape(-1)[0]
    if isinstance(value, np.generic):
        value = value.item()
    return value
