"""An FE model's matrices from the files the tools that export them write."""

import h5py
import numpy as np
import pytest
import scipy.io

from aseismic.errors import InputError
from aseismic.io import read_matrix

K = np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])


@pytest.mark.parametrize("delimiter", [" ", "\t", ","])
def test_text_matrices_in_each_delimiter(tmp_path, delimiter):
    rows = "\n".join(delimiter.join(f"{value:.17g}" for value in row) for row in K)
    (tmp_path / "K.txt").write_text(f"% exported stiffness\n{rows}\n")
    np.testing.assert_array_equal(read_matrix("K.txt", base=tmp_path), K)


def test_npy_mat_and_hdf5(tmp_path):
    np.save(tmp_path / "K.npy", K)
    scipy.io.savemat(tmp_path / "model.mat", {"K": K, "M": np.eye(3)})
    with h5py.File(tmp_path / "model.h5", "w") as file:
        file["/matrices/K"] = K
    for spec in ("K.npy", "model.mat:K", "model.h5:/matrices/K"):
        np.testing.assert_array_equal(read_matrix(spec, base=tmp_path), K)


def test_a_column_is_a_vector(tmp_path):
    (tmp_path / "r.txt").write_text("1\n0\n1\n")
    assert read_matrix(tmp_path / "r.txt").tolist() == [1.0, 0.0, 1.0]


@pytest.mark.parametrize(("name", "content", "spec", "message"), [
    ("K.txt", "1 2\n3\n", "K.txt", "unequal"),
    ("K.txt", "1 x\n", "K.txt", "line 1"),
    ("K.txt", "1 nan\n2 3\n", "K.txt", "finite"),
    ("model.mat", None, "model.mat", "name one"),
    ("model.mat", None, "model.mat:C", "no variable"),
    ("nothing.txt", "", "missing.txt", "no such file"),
])
def test_bad_files_are_one_error_on_the_field(tmp_path, name, content, spec, message):
    if content is None:
        scipy.io.savemat(tmp_path / name, {"K": K})
    else:
        (tmp_path / name).write_text(content)
    with pytest.raises(InputError, match=message) as error:
        read_matrix(spec, base=tmp_path, field="structure.stiffness")
    assert error.value.field == "structure.stiffness"
