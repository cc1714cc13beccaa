"""Files of measured test records (:class:`~aseismic.measured.TestRecord`).

Files hold several tests:

- HDF5 (``.h5``, ``.hdf5``): one group per test, ``/tests/<name>``, with attributes ``fs`` and
  ``excited`` and one 1-D dataset per channel;
- MATLAB (``.mat``): a struct ``tests`` with one field per test, each a struct with fields ``fs``,
  ``excited`` and one vector per channel;
- CSV of the prototype MR damper tests (``.csv``, see :mod:`aseismic.io.damper_csv`): one test;
- a folder with one table per test (CSV/TSV with a header row, :mod:`aseismic.io.tables`) and an
  ``index.csv`` with columns ``name``, ``file``, ``excited``, ``fs`` (Hz), one row per test.

:func:`read_test` reads a file that holds one test (a table, a .mat file of one test's variables,
an HDF5 file of one test). Either reads through a channel map (:mod:`aseismic.io.channels`), which
names the columns, datasets or fields and converts them to SI; without one, an HDF5 dataset with a
``unit`` attribute is converted by its own attributes (``sensitivity``, ``offset``,
``polarity``), and every other channel is taken as it is stored. A record's ``calibration`` is
written as its datasets' attributes (HDF5), so a record says what it holds.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import h5py
import numpy as np
import scipy.io

from aseismic import _validate
from aseismic.atomic import atomic_file
from aseismic.errors import InputError
from aseismic.io.channels import ChannelMap, calibrated
from aseismic.io.damper_csv import read_damper_csv
from aseismic.io.tables import TABLE_SUFFIXES, check_size, read_table
from aseismic.measured import RESERVED, TestRecord

__all__ = ["read_test", "read_tests", "write_tests", "INDEX"]

HDF5_SUFFIXES = (".h5", ".hdf5")
INDEX = "index.csv"
INDEX_COLUMNS = ("name", "file", "excited", "fs")
MAT_HEADERS = ("__header__", "__version__", "__globals__")


@dataclasses.dataclass
class _Raw:
    """A test as a file stores it: columns by their stored names, each dataset's attributes."""

    name: str
    fs: object
    excited: object
    columns: dict
    attributes: dict = dataclasses.field(default_factory=dict)


def read_tests(path, screen=None, channels: ChannelMap | None = None) -> dict[str, TestRecord]:
    """The tests in ``path`` (HDF5, .mat, the damper CSV layout or a folder with an index), by name.

    Parameters
    ----------
    path : path-like
        The file or folder (see the module docstring).
    screen : callable, optional
        ``screen(name, fs, channels) -> channels``, called with each test's channels (SI, NaN and
        unequal lengths as stored) before the record is built, to find and mend faults
        (:mod:`aseismic.measure.faults`); without it such channels are an error.
    channels : ChannelMap, optional
        Applied to every test: its columns are the stored names, the records hold its signals in SI.

    Returns
    -------
    dict
        Test name → :class:`~aseismic.measured.TestRecord`.

    Raises
    ------
    InputError
        Every fault of the file (empty, damaged, not the layout above, a channel that is no record)
        about ``data`` naming the file and what is wrong; a column the channel map names and no
        test holds about that channel's key (``channel[2].column``).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "tests.h5"
    >>> _ = write_tests(path, [TestRecord("ground", 100.0, "xg_dd", {"xg_dd": [0.0, 1.0], "a1": [0.5, 0.0]})])
    >>> read_tests(path)["ground"]["a1"].tolist()
    [0.5, 0.0]
    """
    path = Path(path)
    if path.is_dir():
        return _guarded(path, "folder", lambda: _read_folder(path, screen, channels))
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="data")
    suffix = path.suffix.lower()
    readers = {**dict.fromkeys(HDF5_SUFFIXES, _raw_hdf5), ".mat": _raw_mat}
    if suffix == ".csv" and channels is None:
        check_size(path)
        return _guarded(path, "CSV", lambda: _read_csv(path, screen))
    if suffix not in readers:
        hint = " (a table holds one test: name it in a [[test]] entry with fs and excited)" \
            if suffix in TABLE_SUFFIXES else ""
        raise InputError(f"unknown format {suffix!r} of {path}; use .h5/.hdf5, .mat, .csv or a folder with "
                         f"{INDEX}{hint}", field="data")
    check_size(path)
    kind = "MATLAB" if suffix == ".mat" else "HDF5"
    return _guarded(path, kind, lambda: _built(path, readers[suffix](path), channels, screen))


def read_test(path, name: str, fs=None, excited=None, channels: ChannelMap | None = None,
              screen=None, require: bool = True) -> TestRecord:
    """The one test in ``path``: a table (CSV/TSV with a header row), a .mat file (its variables,
    or the fields of its one struct, are the columns) or an HDF5 file (the group ``/tests/<name>``,
    the only group of ``/tests``, or the datasets at its root).

    Parameters
    ----------
    path : path-like
        The file.
    name : str
        The test's name.
    fs : float, optional
        Sample rate (Hz); required where the file does not say (a table), and used over the file's.
    excited : str, optional
        The package's name of the excited input (a column's name is mapped through ``channels``);
        used over the file's.
    channels : ChannelMap, optional
        Maps the columns to signals in SI (see :func:`read_tests`).
    screen : callable, optional
        As for :func:`read_tests`.
    require : bool
        Whether every channel of ``channels`` must be in the file (a caller reading several files,
        each with some of the channels, checks that across them: :meth:`ChannelMap.require`).

    Returns
    -------
    TestRecord

    Raises
    ------
    InputError
        About ``data`` for a missing, empty, oversized or damaged file; ``fs`` or ``excited`` when
        neither the file nor the arguments give them; ``channel[k].column`` for a column the map
        names and the file lacks.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "ground.csv"
    >>> _ = path.write_text("XG,ACC1\\n0.0,0.1\\n0.2,0.0\\n")
    >>> read_test(path, "ground", fs=200.0, excited="XG").channels["ACC1"].tolist()
    [0.1, 0.0]
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}" + (" (a directory)" if path.is_dir() else ""), field="data")
    suffix = path.suffix.lower()
    readers = {**dict.fromkeys(TABLE_SUFFIXES, _raw_table), **dict.fromkeys(HDF5_SUFFIXES, _raw_one_hdf5),
               ".mat": _raw_one_mat}
    if suffix not in readers:
        raise InputError(f"unknown format {suffix!r} of {path}; use .csv/.tsv/.txt, .mat or .h5/.hdf5",
                         field="data")
    check_size(path)
    kind = {".mat": "MATLAB"}.get(suffix, "HDF5" if suffix in HDF5_SUFFIXES else "table")

    def read() -> TestRecord:
        raw = readers[suffix](path, name)
        raw.fs = raw.fs if fs is None else fs
        raw.excited = raw.excited if excited is None else excited
        for key in RESERVED:
            if getattr(raw, key) is None:
                raise InputError(f"{path} does not say the test's {key}; give {key} with the test", field=key)
        return _built(path, [raw], channels, screen, require)[name]

    return _guarded(path, kind, read, keep=(f"tests.{name}.fs", f"tests.{name}.excited"))


def _guarded(path: Path, kind: str, read, keep=()):
    """``read()``, its errors about ``data`` naming the file (a channel map's keys, the arguments'
    and the fields ``keep`` kept), a damaged file's exceptions as such."""
    try:
        return read()
    except InputError as exc:
        if exc.field in ("data", *RESERVED, *keep) or (exc.field or "").startswith("channel"):
            raise
        raise InputError(f"{path}: {exc}", field="data") from None
    except Exception as exc:  # a damaged file: h5py, scipy and numpy raise many kinds
        raise InputError(f"{path} is damaged or not a {kind} test file ({type(exc).__name__}: {exc})",
                         field="data") from None


def _built(path: Path, raws, channels: ChannelMap | None, screen, require: bool = True) -> dict[str, TestRecord]:
    """The records of the raw tests: mapped (or converted by their attributes), screened; with
    ``require``, every channel of the map must be found in one of them."""
    tests = {}
    if channels is not None and require:
        columns = {column for raw in raws for column in raw.columns}
        channels.require({channel.name for channel in channels.channels if channel.column in columns}, str(path),
                         columns)
    for raw in raws:
        if channels is not None:
            values, calibration = channels.apply(raw.columns)
            excited = channels.rename(_text(raw.excited))
        else:
            values, calibration = calibrated(raw.columns, raw.attributes, f"tests.{raw.name}")
            excited = _text(raw.excited)
        fs = _scalar(raw.fs, f"tests.{raw.name}.fs")
        values = _screened(raw.name, fs, values, screen)
        tests[raw.name] = TestRecord(raw.name, fs, excited, values,
                                     {key: found for key, found in calibration.items() if key in values})
    return _non_empty(tests, path)


def write_tests(path, tests) -> Path:
    """Write ``tests`` to ``path`` (.h5 or .mat), atomically.

    Parameters
    ----------
    path : path-like
        ``.h5``/``.hdf5`` (each record's ``calibration`` becomes its datasets' attributes; the
        channels are read back in the record's order) or ``.mat``.
    tests : iterable of TestRecord, or dict
        The records (or a name → record mapping).

    Returns
    -------
    Path

    Raises
    ------
    InputError
        About ``data`` for another suffix or an unwritable path.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> record = TestRecord("ground", 100.0, "xg_dd", {"xg_dd": [0.0, 1.0]}, {"xg_dd": {"unit": "m/s2"}})
    >>> write_tests(pathlib.Path(tempfile.mkdtemp()) / "tests.h5", [record]).name
    'tests.h5'
    """
    path = Path(path)
    records = list(tests.values()) if isinstance(tests, dict) else list(tests)
    suffix = path.suffix.lower()
    if suffix not in (*HDF5_SUFFIXES, ".mat"):
        raise InputError(f"unknown format {suffix!r}; use .h5/.hdf5 or .mat", field="data")
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_file(path, "data") as temporary:
        if suffix == ".mat":
            content = {r.name: {"fs": r.fs, "excited": r.excited, **r.channels} for r in records}
            scipy.io.savemat(temporary, {"tests": content}, do_compression=True)
        else:
            with h5py.File(temporary, "w") as file:
                for record in records:  # the channels read back in the record's order
                    _write_group(file.create_group(f"tests/{record.name}", track_order=True), record)
    return path


def _write_group(group, record: TestRecord) -> None:
    group.attrs["fs"] = record.fs
    group.attrs["excited"] = record.excited
    for key, values in record.channels.items():
        dataset = group.create_dataset(key, data=values)
        for name, value in record.calibration.get(key, {}).items():
            dataset.attrs[name] = value


def _read_csv(path: Path, screen=None) -> dict[str, TestRecord]:
    """The damper CSV layout (:mod:`aseismic.io.damper_csv`): one test."""
    record = read_damper_csv(path, screen)
    return {record.name: record}


def _screened(name: str, fs: float, channels: dict, screen) -> dict:
    return channels if screen is None else screen(name, fs, channels)


def _open_hdf5(path: Path):
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise InputError(f"{path} is not an HDF5 file ({exc})", field="data") from None


def _raw_group(name: str, group, require: bool = True) -> _Raw:
    """A test group: its datasets (as stored) and their attributes, ``fs`` and ``excited``."""
    field = f"tests.{name}"
    if not isinstance(group, h5py.Group):
        raise InputError("is a dataset, not a group of channels (/tests/<name>/<channel>)", field=field)
    for key in RESERVED if require else ():
        if key not in group.attrs:
            raise InputError(f"attribute {key!r} is missing", field=field)
    datasets = {key: item for key, item in group.items() if isinstance(item, h5py.Dataset)}
    _validate.bounded_size(sum(item.size * item.dtype.itemsize for item in datasets.values()),
                           f"/tests/{name} (its datasets, as read)", "data")
    return _Raw(name, group.attrs.get("fs"), group.attrs.get("excited"),
                {key: np.asarray(item[()]) for key, item in datasets.items()},
                {key: dict(item.attrs) for key, item in datasets.items() if item.attrs})


def _raw_hdf5(path: Path) -> list[_Raw]:
    with _open_hdf5(path) as file:
        if "tests" not in file or not isinstance(file["tests"], h5py.Group):
            raise InputError(f"{path} has no group /tests", field="data")
        return [_raw_group(name, group) for name, group in file["tests"].items()]


def _raw_one_hdf5(path: Path, name: str) -> _Raw:
    """The group ``/tests/<name>``, the only group of ``/tests``, or the datasets at the root."""
    with _open_hdf5(path) as file:
        tests = file.get("tests")
        if isinstance(tests, h5py.Group) and (name in tests or len(tests) == 1):
            key = name if name in tests else next(iter(tests))
            found = _raw_group(name, tests[key], require=False)
        else:
            found = _raw_group(name, file, require=False)
    if not found.columns:
        raise InputError(f"{path} holds no datasets for test {name!r}", field="data")
    return found


def _raw_table(path: Path, name: str) -> _Raw:
    return _Raw(name, None, None, read_table(path))


def _load_mat(path: Path) -> dict:
    if h5py.is_hdf5(path):  # a v7.3 file: HDF5 behind a 512-byte MATLAB header
        return _load_mat_73(path)
    try:
        content = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    except (ValueError, OSError, NotImplementedError) as exc:
        raise InputError(f"{path} is not a MATLAB file ({exc})", field="data") from None
    return {key: value for key, value in content.items() if key not in MAT_HEADERS}


def _load_mat_73(path: Path) -> dict:
    """A MATLAB v7.3 file's variables: a group is a struct (a dict), a dataset an array, a char
    array (uint16 with the MATLAB_class attribute ``char``) a string."""
    def value(item):
        if isinstance(item, h5py.Group):
            return {key: value(child) for key, child in item.items()}
        data = np.asarray(item[()])
        if _text(item.attrs.get("MATLAB_class", b"")) == "char":
            return "".join(map(chr, data.reshape(-1)))
        return data.reshape(-1) if data.ndim == 2 and 1 in data.shape else data

    with _open_hdf5(path) as file:
        return {key: value(item) for key, item in file.items() if not key.startswith("#")}


def _fields(value) -> dict | None:
    """A struct's fields (scipy's mat_struct or a v7.3 group), or None when ``value`` is no struct."""
    if isinstance(value, dict):
        return value
    if hasattr(value, "_fieldnames"):
        return {key: getattr(value, key) for key in value._fieldnames}
    return None


def _raw_struct(name: str, fields: dict, require: bool = True) -> _Raw:
    for key in RESERVED if require else ():
        if key not in fields:
            raise InputError(f"field {key!r} is missing", field=f"tests.{name}")
    columns = {key: np.atleast_1d(np.asarray(value)) for key, value in fields.items() if key not in RESERVED}
    return _Raw(name, fields.get("fs"), fields.get("excited"), columns)


def _raw_mat(path: Path) -> list[_Raw]:
    """The struct ``tests`` with one struct per test, or one top-level struct per test."""
    content = _load_mat(path)
    if "tests" in content:
        root = _fields(content["tests"])
        if root is None:
            raise InputError(f"{path}: 'tests' is not a struct of tests", field="data")
    else:
        root = {key: value for key, value in content.items() if _fields(value) is not None}
        if not root:
            raise InputError(f"{path} has no variable 'tests' and no struct per test", field="data")
    tests = []
    for name, test in root.items():
        fields = _fields(test)
        if fields is None:
            raise InputError("is not a struct of channels", field=f"tests.{name}")
        tests.append(_raw_struct(name, fields))
    return tests


def _raw_one_mat(path: Path, name: str) -> _Raw:
    """A .mat file of one test: its one struct's fields, or its variables, are the columns."""
    content = _load_mat(path)
    structs = [fields for value in content.values() if (fields := _fields(value)) is not None]
    if len(content) == 1 and structs:
        return _raw_struct(name, structs[0], require=False)
    return _raw_struct(name, content, require=False)


def _read_folder(path: Path, screen, channels: ChannelMap | None) -> dict[str, TestRecord]:
    """A folder of one table per test and :data:`INDEX` (columns name, file, excited, fs)."""
    index = path / INDEX
    if not index.is_file():
        raise InputError(f"{path} is a folder without {INDEX} (columns {', '.join(INDEX_COLUMNS)})", field="data")
    check_size(index)
    with open(index, newline="", encoding="utf-8-sig") as file:
        rows = [row for row in csv.reader(file) if any(cell.strip() for cell in row)]
    header = [cell.strip() for cell in rows[0]] if rows else []
    if sorted(header) != sorted(INDEX_COLUMNS):
        raise InputError(f"{index}: the header must name the columns {list(INDEX_COLUMNS)}, got {header}",
                         field="data")
    tests = {}
    for number, row in enumerate(rows[1:], 2):
        entry = dict(zip(header, (cell.strip() for cell in row)))
        if len(row) != len(header) or not all(entry.values()):
            raise InputError(f"{index}: line {number} must give {', '.join(INDEX_COLUMNS)}, got {row}", field="data")
        if entry["name"] in tests:
            raise InputError(f"{index}: line {number} names test {entry['name']!r} again", field="data")
        try:
            fs = float(entry["fs"])
        except ValueError:
            raise InputError(f"{index}: line {number}: fs {entry['fs']!r} is not a number (Hz)", field="data") from None
        tests[entry["name"]] = read_test(path / entry["file"], entry["name"], fs, entry["excited"], channels, screen,
                                         require=False)
    if channels is not None:
        channels.require({key for record in tests.values() for key in record.channels}, f"the files of {path}")
    return _non_empty(tests, path)


def _scalar(value, field: str) -> float:
    return _validate.finite_number(np.asarray(value).reshape(-1)[0] if np.size(value) == 1 else value, field)


def _text(value) -> str:
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray):
        return "" if value.size == 0 else str(value.reshape(-1)[0])
    return str(value)


def _non_empty(tests: dict, path: Path) -> dict[str, TestRecord]:
    if not tests:
        raise InputError(f"{path} holds no tests", field="data")
    return tests
