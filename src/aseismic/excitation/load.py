"""Reading ground-motion records from files: PEER NGA ``.AT2`` and plain text.

Both readers are the package's own; no third-party parser is used. Ground-motion file formats stay
in ``aseismic.excitation``, beside :class:`GroundMotion` and its provenance, and not in
``aseismic.io`` (measured test records and identified models): that is the package's layering
decision.

An AT2 file's header is parsed for ``NPTS``, ``DT`` and the units (the ``NPTS= ..., DT= ...`` line
must be among the first 10; the standard layout has it 4th); the values after that line are read
one by one (each must be a finite number, its line named if not) and there must be exactly
NPTS of them. A ``dt`` given by the caller may override the header's (recorded in
``provenance["corrections"]``), and ``units``, when given, must agree with the header's.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.excitation.records import GroundMotion
from aseismic.units import acceleration_factor

FORMATS = ("at2", "text")

_NPTS = re.compile(r"NPTS\s*=\s*(\d+)", re.IGNORECASE)
_DT = re.compile(r"DT\s*=\s*([-+0-9.eE]+)", re.IGNORECASE)
_UNITS = re.compile(r"UNITS\s+OF\s+([A-Za-z/0-9^²*]+)", re.IGNORECASE)


def load_record(path, format=None, dt=None, units=None, name=None) -> GroundMotion:
    """Read a ground-acceleration record from ``path`` into a :class:`GroundMotion` (m/s²).

    ``format`` is "at2" (PEER NGA: values in g, dt and NPTS from the header) or "text" (plain
    numbers, row-major, any count a line; ``#`` starts a comment; blank lines are skipped). When it
    is None, a ``.at2`` extension (any case) means "at2" and anything else "text".

    Text files need ``dt`` (s) and ``units`` ("g", "m/s2" or "cm/s2"). For AT2 files ``dt`` may
    override a header dt known to be wrong (the override is recorded in the provenance), and
    ``units``, when given, must agree with the header. ``name`` defaults to the file's stem.

    Parameters
    ----------
    path : str or os.PathLike
        The record file, at most ``ASEISMIC_MAX_FILE_MB`` large.
    format : {"at2", "text"}, optional
        The file format; None guesses it from the extension.
    dt : float, optional
        The sampling interval (s); required for text files.
    units : {"g", "m/s2", "cm/s2"}, optional
        The unit of the file's values; required for text files.
    name : str, optional
        The record's name (default: the file's stem).

    Returns
    -------
    GroundMotion
        The acceleration in m/s², with the file, format, units and any override in its provenance.

    Raises
    ------
    InputError
        On ``record`` when ``path`` is not a readable file of numbers within the size limit; on
        ``format``, ``dt`` or ``units`` when missing, out of range or in conflict with the header.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> file = pathlib.Path(tempfile.mkdtemp()) / "pulse.txt"
    >>> _ = file.write_text("# a pulse, in g\\n0 0.5\\n1 0.5 0\\n")
    >>> load_record(file, dt=0.01, units="g").acceleration.round(4).tolist()
    [0.0, 4.9033, 9.8066, 4.9033, 0.0]
    """
    path = _existing_file(path)
    if format is None:
        format = "at2" if path.suffix.lower() == ".at2" else "text"
    _validate.one_of(format, FORMATS, "format")
    if name is None:
        name = path.stem
    reader = _read_at2 if format == "at2" else _read_text_record
    samples, dt, provenance = reader(path, dt, units)
    return GroundMotion(name, dt, samples, provenance)


def _existing_file(path) -> Path:
    if not isinstance(path, (str, os.PathLike)):
        raise InputError(f"must be a file path, got {type(path).__name__}", field="record")
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {str(path)!r}", field="record")
    return _validate.bounded_file(path, "record")


def _lines(path: Path) -> list[str]:
    try:
        return path.read_text(encoding="utf-8", errors="strict").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read {str(path)!r} as text ({exc})", field="record") from None


def _parse_values(lines, first_line_number: int, path: Path) -> np.ndarray:
    """All numbers in ``lines`` in reading order; ``#`` comments and blank lines are skipped."""
    values = []
    for number, line in enumerate(lines, start=first_line_number):
        for token in line.split("#", 1)[0].replace(",", " ").split():
            try:
                value = float(token)
            except ValueError:
                value = None
            if value is None or not np.isfinite(value):
                problem = "is not a number" if value is None else "is not finite"
                raise InputError(f"{path.name} line {number}: {token!r} {problem}", field="record")
            values.append(value)
    if not values:
        raise InputError(f"{path.name} holds no values", field="record")
    return np.array(values)


def _units_factor(units) -> float:
    if not isinstance(units, str):
        raise InputError(
            f"must be a unit name such as 'g', 'm/s2' or 'cm/s2', got {units!r}", field="units"
        )
    return acceleration_factor(units)


def _base_provenance(path: Path, format: str, units: str, dt_in_file) -> dict:
    return {
        "source": str(path.resolve()),
        "format": format,
        "units_in_file": units,
        "dt_in_file": dt_in_file,
        "corrections": [],
        "amplitude": 1.0,
        "time_scale": 1.0,
    }


def _read_text_record(path: Path, dt, units):
    if dt is None:
        raise InputError("is required for a text record (the file does not state it)", field="dt")
    if units is None:
        raise InputError("is required for a text record: 'g', 'm/s2' or 'cm/s2'", field="units")
    dt = _validate.positive(dt, "dt")
    factor = _units_factor(units)
    samples = _parse_values(_lines(path), 1, path)
    return samples * factor, dt, _base_provenance(path, "text", units, None)


def _read_at2(path: Path, dt, units):
    lines = _lines(path)
    index, npts, file_dt, file_units = _at2_header(lines, path)
    values = _parse_values(lines[index + 1 :], index + 2, path)
    if values.size != npts:
        raise InputError(
            f"{path.name}: header says NPTS={npts} but the file holds {values.size} values",
            field="record",
        )
    factor = _at2_units_factor(file_units, units, path)
    provenance = _base_provenance(path, "at2", file_units, file_dt)
    provenance["npts_in_file"] = npts
    return values * factor, _at2_dt(dt, file_dt, provenance["corrections"]), provenance


def _at2_header(lines, path: Path):
    """(index of the NPTS/DT line, NPTS, DT, units the header names, "g" when it names none)."""
    for index, line in enumerate(lines[:10]):  # noqa: B007 (index is used after the loop)
        npts, dt = _NPTS.search(line), _DT.search(line)
        if npts and dt:
            break
    else:
        raise InputError(f"{path.name}: no 'NPTS= ..., DT= ... SEC' header line", field="record")
    header = " ".join(lines[:index]).upper()
    if re.search(r"VELOCITY|DISPLACEMENT", header) and "ACCEL" not in header:
        raise InputError(f"{path.name}: the header names no acceleration series", field="record")
    try:
        file_dt = float(dt.group(1))
    except ValueError:
        raise InputError(
            f"{path.name} line {index + 1}: unreadable DT {dt.group(1)!r}", field="record"
        ) from None
    if not (np.isfinite(file_dt) and file_dt > 0):
        raise InputError(
            f"{path.name} line {index + 1}: DT must be > 0, got {dt.group(1)}", field="dt"
        )
    named = _UNITS.search(header)
    return index, int(npts.group(1)), file_dt, named.group(1).lower() if named else "g"


def _at2_units_factor(file_units: str, units, path: Path) -> float:
    """Factor to m/s² of the header's units; ``units``, if given, must agree with them."""
    try:
        factor = acceleration_factor(file_units)
    except InputError:
        raise InputError(
            f"{path.name}: unknown units {file_units!r} in the header", field="record"
        ) from None
    if units is not None and _units_factor(units) != factor:
        raise InputError(
            f"{units!r} disagrees with the header's units {file_units!r}", field="units"
        )
    return factor


def _at2_dt(dt, file_dt: float, corrections: list) -> float:
    """The header's dt, or the caller's ``dt`` overriding it (noted in ``corrections``)."""
    if dt is None:
        return file_dt
    dt = _validate.positive(dt, "dt")
    if dt != file_dt:
        corrections.append(f"dt {file_dt:g} s of the header overridden by the caller: {dt:g} s")
    return dt

