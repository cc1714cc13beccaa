"""Channel maps and a laboratory's record formats (issue 25): CSV/TSV with a header, a folder with
an index, MATLAB files with one struct per test, HDF5 datasets that say what they hold."""

import re

import h5py
import numpy as np
import pytest
import scipy.io

from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
from aseismic.errors import InputError
from aseismic.io import (
    Channel,
    ChannelMap,
    read_channel_map,
    read_frf_table,
    read_table,
    read_test,
    read_tests,
    write_frf_table,
    write_table,
    write_tests,
)
from aseismic.lab.records import identification_test
from aseismic.measured import TestRecord
from aseismic.units import INCH, LBF, UNITS, G

MAP = [{"name": "xg_dd", "column": "TABLE", "unit": "g", "sensitivity": 0.5, "offset": 0.01, "polarity": -1},
       {"name": "x1", "column": "LVDT_1", "unit": "mm", "sensitivity": 0.2},
       {"name": "f", "column": "LOAD", "unit": "lbf", "sensitivity": 0.001, "offset": -0.2}]


def lab_columns(n=50, seed=0):
    rng = np.random.default_rng(seed)
    return {"TIME": np.arange(n) / 100.0, "TABLE": rng.standard_normal(n), "LVDT_1": rng.standard_normal(n),
            "LOAD": rng.standard_normal(n)}


def expected(columns):
    return {"xg_dd": -(columns["TABLE"] - 0.01) / 0.5 * G, "x1": columns["LVDT_1"] / 0.2 * 1e-3,
            "f": (columns["LOAD"] + 0.2) / 0.001 * LBF}


@pytest.mark.parametrize("unit, si, factor", [("g", "m/s2", G), ("cm/s2", "m/s2", 0.01), ("in/s2", "m/s2", INCH),
                                              ("mm", "m", 1e-3), ("in", "m", INCH), ("kN", "N", 1e3),
                                              ("lbf", "N", LBF), ("V", "V", 1.0), ("mV", "V", 1e-3)])
def test_a_reading_becomes_polarity_times_reading_less_offset_over_sensitivity_in_si(unit, si, factor):
    channel = Channel("s", "S", unit, sensitivity=0.25, offset=0.5, polarity=-1)
    assert channel.si_unit == si and UNITS[unit] == (factor, si)
    np.testing.assert_allclose(channel.convert(np.array([1.5, 0.5])), [-4.0 * factor, 0.0])


@pytest.mark.parametrize("key, value, words", [
    ("unit", "furlong", "unknown unit 'furlong'"), ("sensitivity", 0.0, "must be > 0"),
    ("sensitivity", -0.1, "must be > 0"), ("polarity", 0, "1 or -1"), ("polarity", True, "1 or -1"),
    ("offset", "0.1", "must be a number"), ("column", "", "non-empty"), ("colour", "red", "unknown key"),
])
def test_a_bad_channel_is_an_error_naming_its_key(key, value, words):
    tables = [dict(entry) for entry in MAP]
    tables[2][key] = value
    with pytest.raises(InputError) as error:
        ChannelMap.from_tables(tables)
    assert error.value.field == f"channel[2].{key}" and words in error.value.message


def test_a_channel_map_file_and_its_errors(tmp_path):
    path = tmp_path / "channels.toml"
    path.write_text('[[channel]]\nname = "a1"\ncolumn = "ACC1"\nunit = "g"\nsensitivity = 0.1\n'
                    '[[channel]]\nname = "a1"\ncolumn = "ACC2"\nunit = "g"\n')
    with pytest.raises(InputError) as error:
        read_channel_map(path)
    assert error.value.field == "channel[1].name" and str(path) in error.value.message
    path.write_text('[[channel]]\nname = "a1"\ncolumn = "ACC1"\n')
    with pytest.raises(InputError) as error:
        read_channel_map(path)
    assert error.value.field == "channel[0].unit"
    path.write_text("name = 3\n")
    with pytest.raises(InputError, match="channel"):
        read_channel_map(path)


@pytest.mark.parametrize("suffix", [".csv", ".tsv", ".txt"])
def test_a_table_in_volts_read_through_a_map_is_in_si(tmp_path, suffix):
    columns = lab_columns()
    path = write_table(tmp_path / f"ground{suffix}", columns, ["acquired 2026-12-21", "volts"])
    record = read_test(path, "ground", 100.0, "xg_dd", ChannelMap.from_tables(MAP))
    assert set(record.channels) == {"xg_dd", "x1", "f"} and record.excited == "xg_dd" and record.fs == 100.0
    for name, values in expected(columns).items():
        np.testing.assert_allclose(record[name], values, rtol=1e-13)
    assert record.calibration["f"]["unit"] == "N" and record.calibration["f"]["source_unit"] == "lbf"


def test_table_faults_are_errors_naming_the_line(tmp_path):
    path = tmp_path / "ground.csv"
    path.write_text("A,B\n1,2\n3,volts\n")
    with pytest.raises(InputError, match="line 3, column 2"):
        read_table(path)
    path.write_text("A,A\n1,2\n3,4\n")
    with pytest.raises(InputError, match="every column once"):
        read_table(path)
    path.write_text("A;B\n1;2\n3;\n")  # a semicolon table with a missing sample
    assert np.isnan(read_table(path)["B"][1])
    with pytest.raises(InputError) as error:
        read_test(path, "ground", excited="A")
    assert error.value.field == "fs"


def test_a_missing_column_names_the_channel_and_the_file(tmp_path):
    columns = lab_columns()
    del columns["LOAD"]
    path = write_table(tmp_path / "ground.csv", columns)
    with pytest.raises(InputError) as error:
        read_test(path, "ground", 100.0, "xg_dd", ChannelMap.from_tables(MAP))
    assert error.value.field == "channel[2].column" and "'LOAD'" in error.value.message
    assert str(path) in error.value.message


def test_a_folder_with_an_index(tmp_path):
    first, second = lab_columns(seed=1), lab_columns(seed=2)
    write_table(tmp_path / "run1.csv", first)
    write_table(tmp_path / "run2.tsv", second)
    (tmp_path / "index.csv").write_text("name,file,excited,fs\nground,run1.csv,TABLE,100\nagain,run2.tsv,xg_dd,200\n")
    tests = read_tests(tmp_path, channels=ChannelMap.from_tables(MAP))
    assert list(tests) == ["ground", "again"] and tests["again"].fs == 200.0
    assert tests["ground"].excited == "xg_dd"  # the column's name, mapped
    np.testing.assert_allclose(tests["again"]["x1"], expected(second)["x1"])
    (tmp_path / "index.csv").write_text("name,file,excited\nground,run1.csv,TABLE\n")
    with pytest.raises(InputError, match="index.csv"):
        read_tests(tmp_path)


def test_a_mat_file_with_one_struct_per_test_and_a_mat_file_of_one_test(tmp_path):
    columns = lab_columns()
    scipy.io.savemat(tmp_path / "runs.mat", {"ground": {"fs": 100.0, "excited": "TABLE", **columns},
                                             "other": {"fs": 100.0, "excited": "TABLE", **lab_columns(seed=3)}})
    tests = read_tests(tmp_path / "runs.mat", channels=ChannelMap.from_tables(MAP))
    assert sorted(tests) == ["ground", "other"]
    np.testing.assert_allclose(tests["ground"]["f"], expected(columns)["f"])
    scipy.io.savemat(tmp_path / "one.mat", columns)
    record = read_test(tmp_path / "one.mat", "ground", 100.0, "xg_dd", ChannelMap.from_tables(MAP))
    np.testing.assert_allclose(record["xg_dd"], expected(columns)["xg_dd"])


def test_a_matlab_73_file_is_read_as_the_hdf5_it_is(tmp_path):
    columns = lab_columns()
    with h5py.File(tmp_path / "v73.mat", "w", userblock_size=512) as file:  # column vectors are (1, n)
        group = file.create_group("ground")
        for key, values in columns.items():
            group.create_dataset(key, data=values.reshape(1, -1))
        group.create_dataset("fs", data=np.array([[100.0]]))
        group.create_dataset("excited", data=np.array([[ord(c)] for c in "TABLE"], dtype=np.uint16))
        group["excited"].attrs["MATLAB_class"] = np.bytes_("char")
    with open(tmp_path / "v73.mat", "r+b") as file:  # MATLAB's header in the user block
        file.write(b"MATLAB 7.3 MAT-file, Platform: GLNXA64".ljust(116) + b"\0" * 8 + b"\x00\x02IM")
    tests = read_tests(tmp_path / "v73.mat", channels=ChannelMap.from_tables(MAP))
    assert tests["ground"].excited == "xg_dd"
    np.testing.assert_allclose(tests["ground"]["x1"], expected(columns)["x1"])


def test_hdf5_datasets_are_converted_by_their_own_attributes(tmp_path):
    columns = lab_columns()
    with h5py.File(tmp_path / "lab.h5", "w") as file:
        group = file.create_group("tests/ground")
        group.attrs.update({"fs": 100.0, "excited": "xg_dd"})
        group.create_dataset("xg_dd", data=columns["TABLE"]).attrs.update(
            {"unit": "g", "sensitivity": 0.5, "offset": 0.01, "polarity": -1, "location": "table"})
        group.create_dataset("x1", data=columns["LVDT_1"]).attrs.update(  # no unit: SI as stored
            {"serial": b"LV-0042", "coefficients": [1.0, 2.0], "checked": True})  # what is no text or number is left
    record = read_tests(tmp_path / "lab.h5")["ground"]
    np.testing.assert_allclose(record["xg_dd"], expected(columns)["xg_dd"])
    np.testing.assert_array_equal(record["x1"], columns["LVDT_1"])
    assert record.calibration["xg_dd"]["unit"] == "m/s2" and record.calibration["xg_dd"]["location"] == "table"
    assert record.calibration["x1"] == {"serial": "LV-0042"}
    back = read_tests(write_tests(tmp_path / "again.h5", [record]))["ground"]  # written in SI, says so
    np.testing.assert_array_equal(back["xg_dd"], record["xg_dd"])
    with h5py.File(tmp_path / "lab.h5", "a") as file:
        file["tests/ground/xg_dd"].attrs["sensitivity"] = 0.0
    with pytest.raises(InputError, match="tests.ground.xg_dd.sensitivity"):
        read_tests(tmp_path / "lab.h5")


def test_the_labs_records_say_what_they_hold_and_a_map_of_it_gives_si(tmp_path):
    rig = notre_dame_bracing()
    record = identification_test(rig, "xg_dd", rms=0.5, band=(0.0, 100.0), duration=2.0, fs=500.0, seed=4)
    path = write_tests(tmp_path / "records.h5", [record])
    with h5py.File(path) as file:
        attributes = dict(file["tests/xg_dd-test/a2"].attrs)
    assert attributes["unit"] == "V" and attributes["sensor_unit"] == "m/s2" and attributes["location"] == "floor 2"
    assert attributes["sensor_sensitivity"] == rig.sensors["a2"].gain
    volts = read_tests(path)["xg_dd-test"]
    np.testing.assert_array_equal(volts["a2"], record["a2"])  # V, as recorded
    tables = [{"name": name, "column": name, "unit": found["sensor_unit"], "sensitivity": found["sensor_sensitivity"]}
              for name, found in volts.calibration.items()]
    si = read_tests(path, channels=ChannelMap.from_tables(tables))["xg_dd-test"]
    np.testing.assert_allclose(si["a2"], record["a2"] / rig.sensors["a2"].gain, rtol=1e-15)


def test_a_record_calibration_must_name_its_channels():
    with pytest.raises(InputError) as error:
        TestRecord("t", 10.0, "", {"a": [0.0, 1.0]}, {"b": {"unit": "V"}})
    assert error.value.field == "tests.t.calibration.b"


def test_an_analyzers_frf_table_in_its_three_forms_and_its_faults(tmp_path):
    path = tmp_path / "frf.tsv"
    path.write_text("frequency_hz\tA_mag\tA_deg\tA_coh\tB_re\tB_im\tB_coh\n"
                    "1.0\t2.0\t-90.0\t0.9\t0.5\t0.5\t1.0\n2.0\t1.0\t180.0\t0.8\t0.0\t-1.0\t0.95\n")
    table = read_frf_table(path)
    np.testing.assert_allclose(table.responses["A"], [-2j, -1.0], atol=1e-15)
    np.testing.assert_allclose(table.responses["B"], [0.5 + 0.5j, -1j])
    back = read_frf_table(write_frf_table(tmp_path / "again.csv", table.frequency, table.responses, table.coherence))
    np.testing.assert_allclose(back.responses["B"], table.responses["B"], rtol=1e-14)
    for text, words in [("frequency,A_re,A_im,A_coh\n2.0,1,0,1\n1.0,1,0,1\n", "increasing"),
                        ("frequency,A_re,A_im,A_coh\n1.0,1,0,1.5\n2.0,1,0,1\n", "within [0, 1]"),
                        ("frequency,A_re,A_im,A_coh,NOTE\n1.0,1,0,1,3\n2.0,1,0,1,4\n", "['NOTE']"),
                        ("f,A_re,A_im,A_coh\n1.0,1,0,1\n2.0,1,0,1\n", "no frequency column")]:
        path.write_text(text.replace(",", "\t"))
        with pytest.raises(InputError, match=re.escape(words)):
            read_frf_table(path)
