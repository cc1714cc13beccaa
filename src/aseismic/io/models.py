"""Identified linear models on disk.

HDF5 (``.h5``): datasets ``/model/A``, ``/model/B``, ``/model/C``, ``/model/D`` and, on the group
``/model``, the attributes ``inputs`` and ``outputs`` (arrays of signal names). MATLAB (``.mat``):
variables ``A``, ``B``, ``C``, ``D``, ``inputs`` and ``outputs`` (cell arrays of names), so
``load model.mat; sys = ss(A, B, C, D, 'InputName', inputs, 'OutputName', outputs)`` works.
"""

from __future__ import annotations

from pathlib import Path

import control as ct
import h5py
import numpy as np
import scipy.io

from aseismic import _validate
from aseismic.atomic import atomic_file
from aseismic.errors import InputError

__all__ = ["read_model", "write_model"]


def write_model(path, system: ct.StateSpace) -> Path:
    """Write the named ``StateSpace`` to ``path`` (.h5/.hdf5 or .mat), atomically: its matrices
    ``A, B, C, D`` and its input and output names (HDF5: group ``model``, names as attributes).

    Parameters
    ----------
    path : str or os.PathLike
        The file; its folder is made if missing.
    system : control.StateSpace
        The model, with named inputs and outputs.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    InputError
        On ``model`` for a suffix other than .h5, .hdf5 or .mat, or an unwritable path.

    Examples
    --------
    >>> import pathlib, tempfile, control as ct, aseismic as asc
    >>> model = ct.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]], inputs=["u"], outputs=["y"])
    >>> asc.write_model(pathlib.Path(tempfile.mkdtemp()) / "model.h5", model).name
    'model.h5'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    matrices = {key: np.asarray(getattr(system, key), dtype=float) for key in "ABCD"}
    inputs, outputs = list(system.input_labels), list(system.output_labels)
    suffix = path.suffix.lower()
    if suffix not in (".h5", ".hdf5", ".mat"):
        raise InputError(f"unknown format {suffix!r}; use .h5 or .mat", field="model")
    with atomic_file(path, "model") as temporary:
        if suffix == ".mat":
            cells = {key: np.array(names, dtype=object) for key, names in (("inputs", inputs), ("outputs", outputs))}
            scipy.io.savemat(temporary, {**matrices, **cells})
        else:
            with h5py.File(temporary, "w") as file:
                group = file.create_group("model")
                for key, matrix in matrices.items():
                    group.create_dataset(key, data=matrix)
                group.attrs["inputs"] = inputs
                group.attrs["outputs"] = outputs
    return path


def read_model(path) -> ct.StateSpace:
    """The named ``StateSpace`` stored in ``path`` by :func:`write_model`.

    Parameters
    ----------
    path : str or os.PathLike
        A .h5/.hdf5 or .mat file, at most ``ASEISMIC_MAX_FILE_MB`` large.

    Returns
    -------
    control.StateSpace
        The continuous model with its input and output names.

    Raises
    ------
    InputError
        On ``model`` naming the file when it is missing, empty, too large, damaged or foreign.

    Examples
    --------
    >>> import pathlib, tempfile, control as ct, aseismic as asc
    >>> model = ct.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]], inputs=["u"], outputs=["y"])
    >>> found = asc.read_model(asc.write_model(pathlib.Path(tempfile.mkdtemp()) / "model.mat", model))
    >>> found.input_labels, found.output_labels, found.A.tolist()
    (['u'], ['y'], [[-1.0]])
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="model")
    if path.stat().st_size == 0:
        raise InputError(f"{path} is empty (0 bytes)", field="model")
    _validate.bounded_file(path, "model")
    try:
        matrices, names = _read_mat(path) if path.suffix.lower() == ".mat" else _read_hdf5(path)
        a, b, c, d = matrices
        b = b.reshape(a.shape[0], len(names[0]))
        c = c.reshape(len(names[1]), a.shape[0])
        return ct.ss(a, b, c, d.reshape(len(names[1]), len(names[0])), inputs=names[0], outputs=names[1])
    except InputError:
        raise
    except Exception as exc:  # h5py, scipy and python-control raise many kinds on a damaged file
        raise InputError(f"{path} is damaged or not a model file ({type(exc).__name__}: {exc})",
                         field="model") from None


def _read_mat(path: Path):
    content = scipy.io.loadmat(path, squeeze_me=False)
    missing = [key for key in ("A", "B", "C", "D", "inputs", "outputs") if key not in content]
    if missing:
        raise InputError(f"{path} lacks the variable(s) {missing}", field="model")
    matrices = [np.atleast_2d(content[key]).astype(float) for key in "ABCD"]
    names = [[str(np.ravel(item)[0]) for item in np.ravel(content[key])] for key in ("inputs", "outputs")]
    return matrices, names


def _read_hdf5(path: Path):
    with h5py.File(path, "r") as file:
        group = file.get("model")
        if not isinstance(group, h5py.Group):
            raise InputError(f"{path} has no group /model", field="model")
        missing = [key for key in "ABCD" if not isinstance(group.get(key), h5py.Dataset)]
        missing += [key for key in ("inputs", "outputs") if key not in group.attrs]
        if missing:
            raise InputError(f"{path}: /model lacks {missing}", field="model")
        _validate.bounded_size(sum(group[key].size * group[key].dtype.itemsize for key in "ABCD"),
                               f"{path}: /model (its matrices, as read)", "model")
        matrices = [np.atleast_2d(group[key][()]).astype(float) for key in "ABCD"]
        names = [[_text(name) for name in group.attrs[key]] for key in ("inputs", "outputs")]
    return matrices, names


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)
