"""Matrix files: an FE model's M, C, K (or an influence vector) as the tools that export them write.

A matrix is named by a path, with the variable or dataset after a colon where the file holds
several:

- whitespace or comma separated text, one row per line (MATLAB's ``dlmwrite``/``writematrix``,
  OpenSees's ``printA``; ``#`` or ``%`` starts a comment): ``"K.txt"``;
- NumPy's ``.npy``: ``"K.npy"``;
- MATLAB ``.mat`` (v5 or v7.3): ``"model.mat:K"``;
- HDF5: ``"model.h5:/K"`` (a dataset path).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aseismic.errors import InputError
from aseismic.io.tables import check_size

__all__ = ["read_matrix"]

_HDF5_SUFFIXES = (".h5", ".hdf5", ".hdf")


def read_matrix(spec, base=None, field: str = "matrix") -> np.ndarray:
    """Read one matrix (or vector) from a file.

    Parameters
    ----------
    spec : str or path-like
        ``"PATH"`` for a text or ``.npy`` file, ``"PATH:NAME"`` for a variable of a ``.mat`` file
        or a dataset of an HDF5 file (see the module docstring).
    base : str or path-like, optional
        The folder a relative path is taken from (a config file's folder); default: the current
        directory.
    field : str
        The name of the argument or config key in error messages.

    Returns
    -------
    numpy.ndarray
        The values as floats, in the file's units (2-D for a matrix, 1-D for a single row or
        column).

    Raises
    ------
    InputError
        A missing, empty, oversized (``ASEISMIC_MAX_FILE_MB``) or damaged file, a missing variable
        or dataset, rows of unequal length, or a value that is not a finite number; on ``field``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "K.txt").write_text("2 -1\\n-1 1\\n")
    >>> read_matrix("K.txt", base=folder).tolist()
    [[2.0, -1.0], [-1.0, 1.0]]
    """
    path, name = _split(str(spec), field)
    path = Path(base or ".") / path
    if not path.is_file():
        raise InputError(f"no such file: {path}", field=field)
    check_size(path, field)
    suffix = path.suffix.lower()
    try:
        if suffix == ".mat":
            values = _from_mat(path, _named(name, path, field), field)
        elif suffix in _HDF5_SUFFIXES:
            values = _from_hdf5(path, _named(name, path, field), field)
        elif suffix == ".npy":
            values = np.load(path, allow_pickle=False)
        else:
            values = _from_text(path, field)
    except InputError:
        raise
    except Exception as exc:  # a damaged file: numpy, scipy and h5py raise many kinds
        raise InputError(f"{path} could not be read ({type(exc).__name__}: {exc})", field=field) from None
    return _finite(values, path, field)


def _split(spec: str, field: str) -> tuple[str, str | None]:
    """``PATH`` and ``NAME`` of ``PATH:NAME``; a Windows drive letter is part of the path."""
    head, colon, tail = spec.rpartition(":")
    if not colon or (len(head) == 1 and head.isalpha()) or not head:
        return spec, None
    if not tail:
        raise InputError(f"names no variable after ':' in {spec!r}", field=field)
    return head, tail


def _named(name: str | None, path: Path, field: str) -> str:
    if name is None:
        raise InputError(f"{path.name} holds several variables: name one, e.g. \"{path.name}:K\"", field=field)
    return name


def _from_text(path: Path, field: str) -> np.ndarray:
    rows = []
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
        text = line.split("#")[0].split("%")[0].replace(",", " ").strip()
        if not text:
            continue
        try:
            rows.append([float(token) for token in text.split()])
        except ValueError:
            raise InputError(f"{path}, line {number}: not a row of numbers: {line.strip()[:60]!r}",
                             field=field) from None
    if not rows:
        raise InputError(f"{path} holds no numbers", field=field)
    widths = {len(row) for row in rows}
    if len(widths) > 1:
        raise InputError(f"{path}: rows of unequal length {sorted(widths)}", field=field)
    return np.array(rows)


def _from_mat(path: Path, name: str, field: str) -> np.ndarray:
    import h5py
    import scipy.io

    if h5py.is_hdf5(path):  # v7.3: HDF5 behind a MATLAB header, arrays stored transposed
        return _from_hdf5(path, name, field).T
    content = scipy.io.loadmat(path, variable_names=[name])
    if name not in content:
        raise InputError(f"{path} has no variable {name!r}", field=field)
    return np.asarray(content[name], dtype=float)


def _from_hdf5(path: Path, name: str, field: str) -> np.ndarray:
    import h5py

    with h5py.File(path, "r") as file:
        item = file.get(name)
        if not isinstance(item, h5py.Dataset):
            raise InputError(f"{path} has no dataset {name!r}", field=field)
        return np.asarray(item[()], dtype=float)


def _finite(values, path: Path, field: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim == 2 and 1 in array.shape and array.size > 1:
        array = array.reshape(-1)
    if array.ndim > 2 or array.size == 0:
        raise InputError(f"{path}: expected a matrix or a vector, got shape {array.shape}", field=field)
    if not np.all(np.isfinite(array)):
        raise InputError(f"{path}: holds values that are not finite numbers", field=field)
    return array
