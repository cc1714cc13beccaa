"""Drive signals as plain text for a real table or actuator controller.

One file per test: a header of ``#`` comment lines (``test``, ``signal``, ``unit``, ``fs`` in Hz,
``samples``, ``duration`` in s), a header row ``value``, then one value per line at the drive's
sample rate (full precision), so that any controller that plays a column of numbers at a fixed rate
can play it, and :func:`read_drive` (or :func:`aseismic.io.read_table`) reads it back.

>>> import pathlib, tempfile
>>> from aseismic.measured import Drive
>>> path = pathlib.Path(tempfile.mkdtemp()) / "ground.txt"
>>> drive = Drive("ground", "table displacement command", "m", 500.0, [0.0, 1e-3, -1e-3])
>>> read_drive(write_drive(path, drive)).values.tolist()
[0.0, 0.001, -0.001]
"""

from __future__ import annotations

from pathlib import Path

from aseismic.errors import InputError, InputTypeError
from aseismic.io.tables import read_table, write_table
from aseismic.measured import Drive

__all__ = ["read_drive", "write_drive"]

HEADER_KEYS = ("test", "signal", "unit", "fs")


def write_drive(path, drive: Drive) -> Path:
    """Write ``drive`` as a plain text file (see the module docstring), atomically.

    Parameters
    ----------
    path : path-like
        A ``.txt``, ``.tsv`` or ``.csv`` file.
    drive : Drive
        The signal.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        On ``drive`` for something that is not a :class:`~aseismic.measured.Drive`, on ``path`` for
        an unwritable path.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> from aseismic.measured import Drive
    >>> drive = Drive("ground", "table displacement command", "m", 1000.0, [0.0, 1e-3, 0.0])  # Hz, m
    >>> path = asc.write_drive(pathlib.Path(tempfile.mkdtemp()) / "ground.txt", drive)
    >>> path.read_text().splitlines()[1:3]
    ['# test: ground', '# signal: table displacement command']
    """
    if not isinstance(drive, Drive):
        raise InputTypeError(f"must be a Drive, got {type(drive).__name__}", field="drive")
    header = ["aseismic drive signal: one value per line at fs", f"test: {drive.test}", f"signal: {drive.signal}",
              f"unit: {drive.unit}", f"fs: {drive.fs!r} Hz", f"samples: {drive.values.size}",
              f"duration: {drive.duration!r} s"]
    return write_table(path, {"value": drive.values}, header)


def read_drive(path) -> Drive:
    """The drive signal in a file :func:`write_drive` wrote.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    Drive
        The signal with its test, kind, unit and rate (Hz) from the header.

    Raises
    ------
    InputError
        On ``data`` naming the file for a missing header line, a column other than ``value``, or
        the faults :func:`aseismic.io.read_table` finds.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> from aseismic.measured import Drive
    >>> drive = Drive("ground", "table displacement command", "m", 1000.0, [0.0, 1e-3, 0.0])
    >>> found = asc.read_drive(asc.write_drive(pathlib.Path(tempfile.mkdtemp()) / "ground.txt", drive))
    >>> found.test, found.fs, found.values.tolist()
    ('ground', 1000.0, [0.0, 0.001, 0.0])
    """
    path = Path(path)
    columns = read_table(path)
    if list(columns) != ["value"]:
        raise InputError(f"{path}: a drive file has one column 'value', got {list(columns)}", field="data")
    found = {}
    with open(path, encoding="utf-8") as file:
        for line in file:
            if not line.startswith("#"):
                break
            key, _, value = line[1:].partition(":")
            found[key.strip()] = value.strip()
    missing = [key for key in HEADER_KEYS if key not in found]
    if missing:
        raise InputError(f"{path}: the header lacks {missing}", field="data")
    try:
        fs = float(found["fs"].split()[0])
    except (ValueError, IndexError):
        raise InputError(f"{path}: fs {found['fs']!r} is not a rate in Hz", field="data") from None
    return Drive(found["test"], found["signal"], found["unit"], fs, columns["value"])
