"""Files of measured test records (:class:`~aseismic.measured.TestRecord`).

Files hold several tests:

- HDF5 (``.h5``, ``.hdf5``): one group per test, ``/tests/<name>``, with attributes ``fs`` and
  ``excited`` and one 1-D dataset per channel;
- MATLAB (``.mat``): a struct ``tests`` with one field per test, each a struct with fields ``fs``,
  ``excited`` and one vector per channel;
- CSV of the prototype MR damper tests (``.csv``, see :mod:`aseismic.io.damper_csv`): one test.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import scipy.io

from aseismic import _validate
from aseismic.atomic import atomic_file
from aseismic.errors import InputError
from aseismic.io.damper_csv import read_damper_csv
from aseismic.measured import RESERVED, TestRecord

__all__ = ["read_tests", "write_tests"]

HDF5_SUFFIXES = (".h5", ".hdf5")


def read_tests(path, screen=None) -> dict[str, TestRecord]:
    """The tests in ``path`` (HDF5, .mat or the damper CSV layout), by name.

    ``screen``: optional ``screen(name, fs, channels) -> channels``, called with each test's raw
    channels (NaN and unequal lengths as stored) before the record is built, to find and mend
    faults (:mod:`aseismic.measure.faults`); without it such channels are an error.

    Every fault of the file (empty, damaged, not the layout above, a channel that is no record)
    is an :class:`~aseismic.errors.InputError` about ``data`` naming the file and what is wrong.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}" + (" (a directory)" if path.is_dir() else ""), field="data")
    suffix = path.suffix.lower()
    readers = {**dict.fromkeys(HDF5_SUFFIXES, _read_hdf5), ".mat": _read_mat, ".csv": _read_csv}
    if suffix not in readers:
        raise InputError(f"unknown format {suffix!r} of {path}; use .h5/.hdf5, .mat or .csv", field="data")
    if path.stat().st_size == 0:
        raise InputError(f"{path} is empty (0 bytes)", field="data")
    _validate.bounded_file(path, "data")
    try:
        return readers[suffix](path, screen)
    except InputError as exc:
        if exc.field == "data":
            raise
        raise InputError(f"{path}: {exc}", field="data") from None
    except Exception as exc:  # a damaged file: h5py, scipy and numpy raise many kinds
        kind = {".mat": "MATLAB"}.get(suffix, "HDF5" if suffix in HDF5_SUFFIXES else "CSV")
        raise InputError(f"{path} is damaged or not a {kind} test file ({type(exc).__name__}: {exc})",
                         field="data") from None


def _read_csv(path: Path, screen=None) -> dict[str, TestRecord]:
    record = read_damper_csv(path, screen)
    return {record.name: record}


def write_tests(path, tests) -> Path:
    """Write ``tests`` (TestRecords, or a name → TestRecord mapping) to ``path`` (.h5 or .mat)."""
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
                for record in records:
                    group = file.create_group(f"tests/{record.name}")
                    group.attrs["fs"] = record.fs
                    group.attrs["excited"] = record.excited
                    for key, values in record.channels.items():
                        group.create_dataset(key, data=values)
    return path


def _screened(name: str, fs: float, channels: dict, screen) -> dict:
    return channels if screen is None else screen(name, fs, channels)


def _read_hdf5(path: Path, screen=None) -> dict[str, TestRecord]:
    try:
        file = h5py.File(path, "r")
    except OSError as exc:
        raise InputError(f"{path} is not an HDF5 file ({exc})", field="data") from None
    with file:
        if "tests" not in file or not isinstance(file["tests"], h5py.Group):
            raise InputError(f"{path} has no group /tests", field="data")
        tests = {}
        for name, group in file["tests"].items():
            field = f"tests.{name}"
            if not isinstance(group, h5py.Group):
                raise InputError("is a dataset, not a group of channels (/tests/<name>/<channel>)", field=field)
            for key in RESERVED:
                if key not in group.attrs:
                    raise InputError(f"attribute {key!r} is missing", field=field)
            datasets = {key: item for key, item in group.items() if isinstance(item, h5py.Dataset)}
            _validate.bounded_size(sum(item.size * item.dtype.itemsize for item in datasets.values()),
                                   f"{path}: /tests/{name} (its datasets, as read)", "data")
            channels = {key: np.asarray(item[()]) for key, item in datasets.items()}
            fs = _scalar(group.attrs["fs"], f"{field}.fs")
            tests[name] = TestRecord(name, fs, _text(group.attrs["excited"]), _screened(name, fs, channels, screen))
    return _non_empty(tests, path)


def _read_mat(path: Path, screen=None) -> dict[str, TestRecord]:
    try:
        content = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    except (ValueError, OSError) as exc:
        raise InputError(f"{path} is not a MATLAB file ({exc})", field="data") from None
    if "tests" not in content:
        raise InputError(f"{path} has no variable 'tests'", field="data")
    root = content["tests"]
    if not hasattr(root, "_fieldnames"):
        raise InputError(f"{path}: 'tests' is not a struct of tests", field="data")
    tests = {}
    for name in root._fieldnames:
        test = getattr(root, name)
        if not hasattr(test, "_fieldnames"):
            raise InputError("is not a struct of channels", field=f"tests.{name}")
        fields = test._fieldnames
        for key in RESERVED:
            if key not in fields:
                raise InputError(f"field {key!r} is missing", field=f"tests.{name}")
        channels = {key: np.atleast_1d(np.asarray(getattr(test, key))) for key in fields if key not in RESERVED}
        fs = _scalar(test.fs, f"tests.{name}.fs")
        tests[name] = TestRecord(name, fs, _text(test.excited), _screened(name, fs, channels, screen))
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
