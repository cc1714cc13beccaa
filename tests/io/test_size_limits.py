"""Big inputs are bounded before they are read (issue 24 §4): a file of gigabytes (a sparse file
here: its size on disk is all that is looked at) is refused by size, with the limit and the
variable that raises it, before it is loaded; an HDF5 dataset that would be gigabytes once read is
refused though its file is small; no loader executes code from a file."""

import re
from pathlib import Path

import h5py
import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.excitation import load_record
from aseismic.io import read_model, read_tests
from aseismic.structures import ShearBuilding
from aseismic.workflows.config import read_toml

GIGABYTES = 3 * 2**30
SOURCE = Path(__file__).resolve().parents[2] / "src" / "aseismic"


def sparse(path: Path, size: int = GIGABYTES) -> Path:
    with open(path, "wb") as file:
        file.truncate(size)
    return path


@pytest.mark.parametrize("name, read, field, variable", [
    ("record.txt", lambda p: load_record(p, dt=0.01, units="g"), "record", "ASEISMIC_MAX_FILE_MB"),
    ("record.at2", load_record, "record", "ASEISMIC_MAX_FILE_MB"),
    ("tests.h5", read_tests, "data", "ASEISMIC_MAX_FILE_MB"),
    ("tests.mat", read_tests, "data", "ASEISMIC_MAX_FILE_MB"),
    ("tests.csv", read_tests, "data", "ASEISMIC_MAX_FILE_MB"),
    ("model.h5", read_model, "model", "ASEISMIC_MAX_FILE_MB"),
    ("run.toml", read_toml, "config", "ASEISMIC_MAX_CONFIG_MB"),
])
def test_a_file_of_gigabytes_is_refused_by_its_size(tmp_path, monkeypatch, name, read, field, variable):
    monkeypatch.delenv(variable, raising=False)
    path = sparse(tmp_path / name)
    with pytest.raises(InputError) as error:
        read(path)
    assert error.value.field == field
    message = error.value.message
    assert str(path) in message and "3221 MB" in message and variable in message
    assert re.search(r"above the limit \d+ MB", message)


def test_the_variable_raises_the_limit(tmp_path, monkeypatch):
    path = tmp_path / "record.txt"
    path.write_text("0.0 0.1 0.2\n" * 2000)  # 24 kB
    monkeypatch.setenv("ASEISMIC_MAX_FILE_MB", "0.01")
    with pytest.raises(InputError) as error:
        load_record(path, dt=0.01, units="g")
    assert "above the limit 0.01 MB" in error.value.message
    monkeypatch.setenv("ASEISMIC_MAX_FILE_MB", "1")
    assert len(load_record(path, dt=0.01, units="g").acceleration) == 6000


def test_an_hdf5_dataset_of_gigabytes_in_a_small_file_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "tests.h5"
    with h5py.File(path, "w") as file:
        group = file.create_group("tests/huge")
        group.attrs["fs"], group.attrs["excited"] = 1000.0, "u"
        group.create_dataset("u", shape=(4 * 10**8,), dtype="f8", chunks=True, compression="gzip")  # never written
    assert path.stat().st_size < 10**6
    with pytest.raises(InputError) as error:
        read_tests(path)
    assert error.value.field == "data" and "/tests/huge" in error.value.message
    assert "3200 MB" in error.value.message and "ASEISMIC_MAX_FILE_MB" in error.value.message


def test_a_model_of_too_many_states_is_refused_before_its_checks(monkeypatch):
    monkeypatch.delenv("ASEISMIC_MAX_STATES", raising=False)
    with pytest.raises(InputError) as error:
        ShearBuilding(mass=[1.0] * 600, stiffness=[1.0] * 600, damping=[0.0] * 600)
    assert error.value.field == "mass" and "1200 states" in error.value.message
    assert "ASEISMIC_MAX_STATES" in error.value.message
    monkeypatch.setenv("ASEISMIC_MAX_STATES", "1200")
    assert ShearBuilding(mass=[1.0] * 600, stiffness=[1.0] * 600, damping=[0.0] * 600).n == 600


def test_no_loader_executes_code_from_a_file():
    """No pickle, no eval or exec, numpy's loaders only with allow_pickle=False."""
    offending = []
    for path in SOURCE.rglob("*.py"):
        for number, line in enumerate(path.read_text().splitlines(), start=1):
            code = line.split("#")[0]
            if re.search(r"\bpickle\b|\beval\(|\bexec\(|allow_pickle\s*=\s*True|marshal\.load|shelve\.", code):
                offending.append(f"{path.relative_to(SOURCE)}:{number}: {line.strip()}")
            if re.search(r"np\.load\(", code) and "allow_pickle=False" not in code:
                offending.append(f"{path.relative_to(SOURCE)}:{number}: {line.strip()}")
    assert offending == []


def test_a_mat_file_with_an_object_array_yields_data_not_code(tmp_path):
    """scipy's MATLAB reader builds arrays only; a struct of strings is names, not code."""
    import scipy.io

    path = tmp_path / "tests.mat"
    scipy.io.savemat(path, {"tests": {"t": {"fs": 100.0, "excited": "__import__('os').system('false')",
                                            "u": np.ones(10), "y": np.zeros(10)}}})
    with pytest.raises(InputError) as error:
        read_tests(path)
    assert error.value.field == "data"


def test_the_command_refuses_a_record_of_gigabytes_in_one_line(tmp_path):
    import subprocess
    import sys

    sparse(tmp_path / "huge.txt")
    example = (Path(__file__).resolve().parents[2] / "examples" / "mr-benchmark.toml").read_text()
    config = example.replace('record = "el-centro"', 'record = "huge.txt"\nformat = "text"\ndt = 0.02\nunits = "g"')
    assert config != example
    (tmp_path / "run.toml").write_text(config)
    command = Path(sys.executable).with_name("aseismic")
    result = subprocess.run([str(command), "simulate", "run.toml", "--out", "out"], cwd=tmp_path, capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    line = result.stderr.strip()
    assert "\n" not in line and line.startswith("aseismic: error: excitation.record: ")
    assert "3221 MB" in line and "ASEISMIC_MAX_FILE_MB" in line and not (tmp_path / "out").exists()
