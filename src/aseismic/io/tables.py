"""Delimited text tables with a header row: the files an acquisition system writes per test.

A table is UTF-8 text: optional comment lines starting with ``#``, one header row of distinct
column names, then one row of numbers per sample. ``.csv`` files are comma-separated (a
semicolon-separated header makes the whole file semicolon-separated), ``.tsv`` and ``.txt`` files
tab-separated. An empty field is a missing sample (NaN, which the fault screen reports as a
dropout). Files larger than ``ASEISMIC_MAX_FILE_MB`` (default 256 MB) are refused before they are
read.

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "ground.csv"
>>> _ = path.write_text("# lab run 3\\nTIME,ACC1\\n0.0,0.5\\n0.001,0.25\\n")
>>> read_table(path)["ACC1"].tolist()
[0.5, 0.25]
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from aseismic._validate import bounded_file
from aseismic.atomic import atomic_file
from aseismic.errors import InputError

__all__ = ["read_table", "write_table", "check_size", "TABLE_SUFFIXES"]

TABLE_SUFFIXES = {".csv": ",", ".tsv": "\t", ".txt": "\t"}
def check_size(path: Path, field: str = "data") -> None:
    """Refuse an empty file, or one above the data-file limit (``ASEISMIC_MAX_FILE_MB``,
    :func:`aseismic._validate.bounded_file`), before reading it.

    Raises
    ------
    InputError
        On ``field``, naming the file, its size and the limit's variable.
    """
    if path.stat().st_size == 0:
        raise InputError(f"{path} is empty (0 bytes)", field=field)
    bounded_file(path, field)


def read_table(path, field: str = "data") -> dict[str, np.ndarray]:
    """The columns of a delimited text table with a header row (see the module docstring).

    Parameters
    ----------
    path : path-like
        A ``.csv``, ``.tsv`` or ``.txt`` file.
    field : str
        The config key the file came from, for the errors.

    Returns
    -------
    dict
        Column name → 1-D float array (NaN where a field is empty), in the file's order.

    Raises
    ------
    InputError
        On ``field``, naming the file and what is wrong: no header, repeated column names, a row of
        another length or a field that is not a number (with its line), fewer than two rows.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> path = asc.write_table(pathlib.Path(tempfile.mkdtemp()) / "test.csv", {"t": [0.0, 0.01], "a1": [0.5, 0.25]})
    >>> {name: values.tolist() for name, values in asc.read_table(path).items()}
    {'t': [0.0, 0.01], 'a1': [0.5, 0.25]}
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field=field)
    check_size(path, field)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path} is not UTF-8 text ({exc.reason} at byte {exc.start})", field=field) from None
    lines = text.splitlines()
    start = next((k for k, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")), None)
    if start is None:
        raise InputError(f"{path} has no header row", field=field)
    delimiter = _delimiter(path, lines[start])
    names = [name.strip().strip('"') for name in lines[start].split(delimiter)]
    if len(names) > 1 and not names[-1]:
        names.pop()  # a trailing delimiter
    if not all(names) or len(set(names)) != len(names):
        raise InputError(f"{path}: the header row must name every column once, got {names}", field=field)
    body = [(number, line) for number, line in enumerate(lines[start + 1:], start + 2)
            if line.strip() and not line.lstrip().startswith("#")]
    if len(body) < 2:
        raise InputError(f"{path} has {len(body)} data row(s); a test needs at least 2", field=field)
    rows = _rows(path, body, delimiter, len(names), field)
    return {name: np.ascontiguousarray(rows[:, k]) for k, name in enumerate(names)}


def _delimiter(path: Path, header: str) -> str:
    delimiter = TABLE_SUFFIXES.get(path.suffix.lower(), ",")
    if delimiter == "," and ";" in header and "," not in header:
        return ";"
    return delimiter


def _rows(path: Path, body: list[tuple[int, str]], delimiter: str, width: int, field: str) -> np.ndarray:
    """The data rows (line number, text) as a float array; a bad row is an error naming its line."""
    fields = []
    for number, line in body:
        items = line.split(delimiter)
        if len(items) == width + 1 and not items[-1].strip():
            items.pop()  # a trailing delimiter
        if len(items) != width:
            raise InputError(f"{path}: line {number} has {len(items)} field(s), the header {width}", field=field)
        fields.append(items)
    try:  # the fast path: numbers only
        text = "\n".join(delimiter.join(items) for items in fields)
        return np.loadtxt(io.StringIO(text), delimiter=delimiter, dtype=float, ndmin=2, comments=None)
    except ValueError:
        pass
    rows = np.empty((len(fields), width))
    for k, ((number, _), items) in enumerate(zip(body, fields)):
        for j, item in enumerate(items):
            item = item.strip().strip('"')
            try:
                rows[k, j] = float(item) if item else np.nan
            except ValueError:
                raise InputError(f"{path}: line {number}, column {j + 1}: {item[:40]!r} is not a number",
                                 field=field) from None
    return rows


def write_table(path, columns: dict, header: list[str] | tuple[str, ...] = (), field: str = "path") -> Path:
    """Write ``columns`` (name → equal-length 1-D values) as a table :func:`read_table` reads.

    Parameters
    ----------
    path : path-like
        The file (``.csv`` comma-separated, ``.tsv``/``.txt`` tab-separated); written atomically.
    columns : dict
        Column name → values (full precision, ``%.17g``).
    header : sequence of str
        Comment lines written first, each prefixed with ``#`` and a space.
    field : str
        The input's name in the errors.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        On ``field`` for no columns, unequal lengths or an unwritable path.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> path = asc.write_table(pathlib.Path(tempfile.mkdtemp()) / "test.tsv", {"u": [0.0, 1.0]}, header=["rig 1"])
    >>> path.read_text().splitlines()
    ['# rig 1', 'u', '0', '1']
    """
    path = Path(path)
    delimiter = TABLE_SUFFIXES.get(path.suffix.lower())
    if delimiter is None:
        raise InputError(f"unknown format {path.suffix!r}; use {sorted(TABLE_SUFFIXES)}", field=field)
    arrays = [np.asarray(values, dtype=float).reshape(-1) for values in columns.values()]
    if not arrays or len({a.size for a in arrays}) != 1:
        raise InputError(f"needs columns of one length, got {[a.size for a in arrays]}", field=field)
    comments = "".join(f"# {line}\n" for line in header)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_file(path, field) as temporary:
        with open(temporary, "w", encoding="utf-8") as file:
            file.write(comments + delimiter.join(columns) + "\n")
            np.savetxt(file, np.column_stack(arrays), fmt="%.17g", delimiter=delimiter)
    return path
