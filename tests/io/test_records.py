"""Test-record files (HDF5, .mat, the damper CSV) and model files: round trips and clear errors."""

import h5py
import numpy as np
import pytest

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.io import read_damper_csv, read_model, read_tests, write_model, write_tests
from aseismic.lab import csi_bracing_plant
from aseismic.measured import TestRecord
from aseismic.units import CM


def record(name="ground", n=64, excited="xg_dd"):
    rng = np.random.default_rng(1)
    return TestRecord(name, 256.0, excited, {"xg_dd": rng.standard_normal(n), "a1": rng.standard_normal(n)})


@pytest.mark.parametrize("suffix", [".h5", ".mat"])
def test_round_trip(tmp_path, suffix):
    tests = [record("ground"), record("command", excited="a1")]
    back = read_tests(write_tests(tmp_path / f"tests{suffix}", tests))
    assert sorted(back) == ["command", "ground"]
    for original in tests:
        copy = back[original.name]
        assert copy.fs == 256.0 and copy.excited == original.excited
        for key, values in original.channels.items():
            np.testing.assert_array_equal(copy[key], values)


def test_hdf5_layout_is_the_documented_one(tmp_path):
    path = write_tests(tmp_path / "t.h5", [record()])
    with h5py.File(path) as file:
        group = file["/tests/ground"]
        assert group.attrs["fs"] == 256.0 and group.attrs["excited"] == "xg_dd"
        assert group["a1"].shape == (64,)


@pytest.mark.parametrize("channels, field, words", [
    ({"xg_dd": np.ones(10), "a1": np.ones(9)}, "tests.t", "unequal lengths"),
    ({"xg_dd": np.r_[np.ones(9), np.nan], "a1": np.ones(10)}, "tests.t.xg_dd", "finite"),
    ({"a1": np.ones(10)}, "tests.t.excited", "missing"),
])
def test_bad_records_name_the_field(channels, field, words):
    with pytest.raises(InputError) as error:
        TestRecord("t", 100.0, "xg_dd", channels)
    assert error.value.field == field and words in str(error.value)


def test_hdf5_with_missing_excited_channel_is_an_error(tmp_path):
    path = tmp_path / "t.h5"
    with h5py.File(path, "w") as file:
        group = file.create_group("tests/ground")
        group.attrs["fs"], group.attrs["excited"] = 100.0, "xg_dd"
        group["a1"] = np.ones(10)
    with pytest.raises(InputError) as error:
        read_tests(path)
    assert error.value.field == "data" and "tests.ground.excited" in error.value.message
    assert str(path) in error.value.message


def test_unknown_format_and_missing_file(tmp_path):
    with pytest.raises(InputError, match="unknown format"):
        write_tests(tmp_path / "t.txt", [record()])
    with pytest.raises(InputError) as error:
        read_tests(tmp_path / "none.h5")
    assert error.value.field == "data"


def test_damper_csv_in_si(ranran_csv):
    path = ranran_csv
    test = read_damper_csv(path)
    assert test.fs == pytest.approx(3004.8) and len(test) == 74068
    assert set(test.channels) == {"x", "xdot", "v", "f"}
    assert test["x"][0] == pytest.approx(0.021147 * CM)
    assert test["xdot"][0] == pytest.approx(7.8095 * CM)
    assert test["f"][0] == pytest.approx(946.961)
    assert test["v"].min() < 0  # kept as measured; the models see max(v, 0)
    assert np.max(np.abs(test["xdot"])) > 0.4  # m/s
    assert read_tests(path)["ranran_50"].excited == "v"


@pytest.mark.parametrize("suffix", [".h5", ".mat"])
def test_model_round_trip(tmp_path, suffix):
    plant = csi_bracing_plant(three_story_mr_benchmark())[["x1", "a1", "f"], :]
    back = read_model(write_model(tmp_path / f"model{suffix}", plant))
    assert list(back.input_labels) == ["xg_dd", "u"] and list(back.output_labels) == ["x1", "a1", "f"]
    for key in "ABCD":
        np.testing.assert_array_equal(getattr(back, key), getattr(plant, key))
