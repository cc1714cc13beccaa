"""A real laboratory's files (issue 25): the same records as the package's HDF5 in SI and as the
lab's CSV/TSV files in volts (its own column names, sensitivities, offsets, flipped polarities),
read through a channel map, identify the same model and the same damper parameters."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.identify import frequency_response
from aseismic.io import ChannelMap, read_channel_map, read_tests, write_table, write_tests
from aseismic.io.frf import read_frf_table, write_frf_table, write_frf_uff
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.units import unit_factor
from aseismic.workflows import identify, identify_device

OUTPUTS = ["x1", "a1", "a2", "a3", "f"]
# The lab's channels: signal -> (column, unit, sensitivity in file units per unit, offset, polarity)
BUILDING = {
    "xg_dd": ("TABLE_ACC", "g", 0.5, 0.013, -1),
    "u": ("CMD", "V", 1000.0, -2.0, 1),  # the file holds millivolts
    "x1": ("LVDT_1", "mm", 0.08, 0.21, -1),
    "a1": ("ACC1", "g", 1.02, -0.004, 1),
    "a2": ("ACC2", "cm/s2", 0.00104, 0.0071, -1),
    "a3": ("ACC3", "in/s2", 0.0263, 0.0, 1),
    "f": ("LOAD", "kN", 2.5, 0.05, -1),
}
DAMPER = {
    "x": ("LVDT", "in", 3.9, 0.12, -1),
    "xdot": ("VEL", "cm/s", 0.1, -0.02, 1),
    "v": ("CMD", "V", 1.0, 0.0, 1),
    "f": ("LOADCELL", "lbf", 0.002, 0.03, -1),
}
FIT = """
inputs = ["xg_dd", "u"]
outputs = ["x1", "a1", "a2", "a3", "f"]
[fit]
band = [0.5, 40.0]
poles = { xg_dd = 7, u = 7 }
zeros = { xg_dd = 6, u = 6 }
averages = 8
overlap = 0.5
[reduction]
order = 7
[csi]
force = "f"
poles = 6
"""
DEVICE_FIT = """
fit_tests = ["step", "random-motion"]
validation_tests = ["held-out"]
models = ["generalized", "bingham"]
[fit]
max_evaluations = 8
start = { generalized = "table-9.1" }
"""


def channel_map(lab: dict) -> str:
    return "".join(f'[[channel]]\nname = "{name}"\ncolumn = "{column}"\nunit = "{unit}"\nsensitivity = {s!r}\n'
                   f"offset = {offset!r}\npolarity = {polarity}\nlocation = \"bench\"\n\n"
                   for name, (column, unit, s, offset, polarity) in lab.items())


def lab_columns(record, lab: dict) -> dict:
    """What the lab's acquisition wrote for ``record``: a time column and each channel in file
    units, reading = polarity · value_in_unit · sensitivity + offset."""
    columns = {"TIME": record.time}
    for name, values in record.channels.items():
        column, unit, sensitivity, offset, polarity = lab[name]
        columns[column] = polarity * (values / unit_factor(unit)[0]) * sensitivity + offset
    return columns


def entries(records, suffixes) -> str:
    return "".join(f'\n[[test]]\nname = "{r.name}"\nfile = "{r.name}{suffix}"\nfs = {r.fs!r}\nexcited = "{r.excited}"\n'
                   for r, suffix in zip(records, suffixes))


@pytest.fixture(scope="module")
def building(tmp_path_factory):
    """The same two shake-table tests: tests.h5 (SI) and the lab's ground.csv, command.tsv (volts)."""
    directory = tmp_path_factory.mktemp("lab-building")
    plant = csi_bracing_plant(three_story_mr_benchmark())
    records = [shake_table_test(plant, "xg_dd", OUTPUTS, 120.0, 256.0, 1.0, (0.0, 50.0), seed=1, name="ground"),
               shake_table_test(plant, "u", OUTPUTS, 120.0, 256.0, 1e-3, (0.0, 50.0), seed=2, name="command")]
    write_tests(directory / "tests.h5", records)
    for record, suffix in zip(records, (".csv", ".tsv")):
        write_table(directory / f"{record.name}{suffix}", lab_columns(record, BUILDING), ["lab run 7, volts"])
    (directory / "channels.toml").write_text(channel_map(BUILDING))
    (directory / "si.toml").write_text('data = "tests.h5"\n' + FIT)
    (directory / "lab.toml").write_text('channels = "channels.toml"\n' + FIT + entries(records, (".csv", ".tsv")))
    return directory


def frequency_responses(model, frequencies):
    """inputs x outputs x frequencies."""
    return np.array([frequency_response(model, name, frequencies) for name in model.input_labels])


def largest_difference(model, reference) -> tuple[float, float]:
    """The largest difference (dB, degrees) between two models' responses over the fit band."""
    frequencies = np.linspace(0.5, 40.0, 400)
    ours, theirs = (frequency_responses(m, frequencies) for m in (model, reference))
    return (float(np.max(np.abs(20 * np.log10(np.abs(ours) / np.abs(theirs))))),
            float(np.max(np.abs(np.degrees(np.angle(ours / theirs))))))


def test_si_hdf5_and_lab_csv_in_volts_identify_the_same_model(building):
    found = {name: identify.run(identify.load(building / f"{name}.toml"))[0] for name in ("si", "lab")}
    decibels, degrees = largest_difference(found["lab"].reduced, found["si"].reduced)
    print(f"reduced model, HDF5 (SI) vs CSV/TSV (volts): {decibels:.2e} dB, {degrees:.2e} deg")
    assert decibels < 0.01 and degrees < 0.1
    # the stacked full model agrees far closer (5.5e-11 dB measured): the reduced model's spread is
    # the reduction and refit's own from run to run (two runs on the same SI file differ by ~6e-4 dB)
    full = largest_difference(found["lab"].full, found["si"].full)
    print(f"full model: {full[0]:.2e} dB, {full[1]:.2e} deg")
    assert full[0] < 1e-6 and full[1] < 1e-5
    assert found["lab"].reduced.nstates == found["si"].reduced.nstates == 7
    assert list(found["lab"].reduced.output_labels) == OUTPUTS


def test_a_record_read_through_the_map_is_in_si_and_says_what_it_held(building):
    setup = identify.load(building / "lab.toml")
    records, _ = setup.data.read(lambda: None)
    si, _ = identify.load(building / "si.toml").data.read(lambda: None)
    for name, record in records.items():
        assert set(record.channels) == set(si[name].channels)
        for channel, values in record.channels.items():
            np.testing.assert_allclose(values, si[name][channel], rtol=1e-12, atol=1e-12 * np.abs(values).max())
    calibration = records["ground"].calibration["a2"]
    assert calibration["unit"] == "m/s2" and calibration["column"] == "ACC2"
    assert calibration["source_unit"] == "cm/s2" and calibration["source_polarity"] == -1
    written = write_tests(building / "back.h5", list(records.values()))
    back = read_tests(written)  # the calibration attributes say SI: read back unchanged
    np.testing.assert_array_equal(back["ground"]["a2"], records["ground"]["a2"])
    assert back["ground"].calibration["a2"]["location"] == "bench"


@pytest.fixture(scope="module")
def damper(tmp_path_factory):
    directory = tmp_path_factory.mktemp("lab-damper")
    records = list(section_7_4_tests(preset("table-7.2"), duration=1.0).values())
    write_tests(directory / "damper.h5", records)
    for record in records:
        write_table(directory / f"{record.name}.csv", lab_columns(record, DAMPER))
    (directory / "channels.toml").write_text(channel_map(DAMPER))
    (directory / "si.toml").write_text('data = "damper.h5"\n' + DEVICE_FIT)
    (directory / "lab.toml").write_text('channels = "channels.toml"\n' + DEVICE_FIT
                                        + entries(records, [".csv"] * len(records)))
    return directory


def test_si_hdf5_and_lab_csv_in_volts_give_the_same_damper_parameters(damper):
    fits = {name: identify_device.run(identify_device.load(damper / f"{name}.toml"))[0] for name in ("si", "lab")}
    for model in ("generalized", "bingham"):
        si, lab = (fits[name][model].model.to_dict() for name in ("si", "lab"))
        worst = max(abs(lab[key] - si[key]) / max(abs(si[key]), 1e-300) for key in si)
        print(f"{model}: largest relative parameter difference {worst:.2e}")
        assert worst < 1e-6, json.dumps({"si": si, "lab": lab})


@pytest.mark.parametrize("change, field, words", [
    (('column = "ACC2"', 'column = "ACC9"'), "channel[4].column", "'ACC9' is not in"),
    (('unit = "cm/s2"', 'unit = "furlong/s2"'), "channel[4].unit", "unknown unit 'furlong/s2'"),
    (("sensitivity = 0.5\n", "sensitivity = 0.0\n"), "channel[0].sensitivity", "must be > 0"),
    (("polarity = -1", "polarity = 2"), "channel[0].polarity", "1 or -1"),
])
def test_a_bad_channel_map_names_the_key(building, tmp_path, change, field, words):
    text = (building / "channels.toml").read_text()
    assert change[0] in text
    (tmp_path / "channels.toml").write_text(text.replace(change[0], change[1], 1))
    config = (building / "lab.toml").read_text().replace('file = "', f'file = "{building}/')
    (tmp_path / "lab.toml").write_text(config)
    with pytest.raises(InputError) as error:
        identify.run(identify.load(tmp_path / "lab.toml"))
    assert error.value.field == field and words in error.value.message


@pytest.mark.parametrize("change, field", [
    (("fs = 256.0\n", ""), "test[0].fs"),
    (('excited = "xg_dd"', 'excited = "xg"'), "test[0].excited"),
    (('file = "ground.csv"', 'file = "nowhere.csv"'), "test[0].file"),
    (('name = "command"', 'name = "ground"'), "test[1].name"),
    (('channels = "channels.toml"', 'data = "tests.h5"\nchannels = "channels.toml"'), "data"),
])
def test_a_bad_test_entry_names_the_key(building, tmp_path, change, field):
    text = (building / "lab.toml").read_text()
    assert change[0] in text
    path = building / f"bad-{field}.toml"
    path.write_text(text.replace(change[0], change[1], 1))
    with pytest.raises(InputError) as error:
        identify.run(identify.load(path))
    assert error.value.field == field


@pytest.mark.parametrize("suffix", ["csv", "uff"])
def test_an_analyzers_responses_in_volts_give_the_model_the_records_give(building, suffix):
    """The H1 estimates of the SI records, exported as an analyzer would (the lab's column names,
    V/V; as a table, dB and degrees for one input, real and imaginary parts for the other; or as a
    universal file, datasets 58 of the response and the coherence), read through the channel map
    and fitted: the same model."""
    if suffix == "uff":
        pytest.importorskip("pyuff")
    setup = identify.load(building / "si.toml")
    measured = identify.measure(setup)
    lab = ChannelMap.from_tables([{"name": name, "column": column, "unit": unit, "sensitivity": s, "polarity": p}
                                  for name, (column, unit, s, _, p) in BUILDING.items()])
    entries = ""
    for k, (name, response) in enumerate(measured.items()):
        volts = {lab.channel(o).column: response[o] / lab.response_factor(o, name) for o in response.outputs}
        coherence = {lab.channel(o).column: response.coherence[response.index(o)] for o in response.outputs}
        file = building / f"frf-{name}.{suffix}"
        if suffix == "uff":
            write_frf_uff(file, response.frequency, volts, coherence, lab.channel(name).column)
        else:
            write_frf_table(file, response.frequency, volts, coherence, ("db", "re")[k])
        entries += (f'\n[[frf]]\ninput = "{name}"\nfile = "{file.name}"\naverages = {response.averages}\n'
                    'window = "hann"\n')
    (building / f"frf-{suffix}.toml").write_text('channels = "channels.toml"\n' + FIT + entries)
    found = {name: identify.run(identify.load(building / f"{name}.toml"))[0] for name in ("si", f"frf-{suffix}")}
    decibels, degrees = largest_difference(found[f"frf-{suffix}"].reduced, found["si"].reduced)
    print(f"reduced model, records (SI) vs an analyzer's responses (V/V, {suffix}): {decibels:.2e} dB, "
          f"{degrees:.2e} deg")
    assert decibels < 0.01 and degrees < 0.1


def test_a_universal_file_reads_back_what_was_written_and_refuses_what_it_cannot_fit(tmp_path):
    pytest.importorskip("pyuff")
    frequency = np.arange(0.0, 10.0, 0.125)
    response = np.exp(-1j * frequency) / (1.0 + 1j * frequency) * 1.2345678901234
    path = write_frf_uff(tmp_path / "ground.uff", frequency, {"ACC1": response, "ACC2": 2 * response},
                         {"ACC1": np.full(frequency.size, 0.99), "ACC2": np.full(frequency.size, 0.5)}, "TABLE_ACC")
    table = read_frf_table(path)
    np.testing.assert_array_equal(table.frequency, frequency)
    np.testing.assert_array_equal(table.responses["ACC2"], 2 * response)  # binary: every number a double
    assert table.coherence["ACC2"].tolist() == [0.5] * frequency.size
    command = write_frf_uff(tmp_path / "command.uff", frequency, {"ACC9": response},
                            {"ACC9": np.full(frequency.size, 0.9)}, "CMD")
    (tmp_path / "two.uff").write_bytes(path.read_bytes() + command.read_bytes())
    with pytest.raises(InputError, match="several references") as error:  # one file per excited input
        read_frf_table(tmp_path / "two.uff", "frf[0].file")
    assert error.value.field == "frf[0].file"
    (tmp_path / "times.uff").write_bytes(path.read_bytes().replace(b"ACC1", b"ACC2"))
    with pytest.raises(InputError, match="'ACC2' has two records"):
        read_frf_table(tmp_path / "times.uff")
    (tmp_path / "empty.uff").write_text("    -1\n    58\nnot a dataset\n")
    with pytest.raises(InputError, match="no frequency response") as error:
        read_frf_table(tmp_path / "empty.uff", "frf[1].file")
    assert error.value.field == "frf[1].file"


def test_bad_frf_entries_name_the_key(building, tmp_path):
    (tmp_path / "frf.csv").write_text("frequency,ACC1_re,ACC1_im\n1.0,1.0,0.0\n2.0,1.0,0.0\n")
    base = f'channels = "{building / "channels.toml"}"\n' + FIT
    for entry, field, words in [('input = "xg_dd"\nfile = "frf.csv"\n', "frf[0].file", "no coherence"),
                                ('input = "xg_dd"\nfile = "frf.csv"\nwindow = "flat"\n', "frf[0].window", "hann"),
                                ('input = "u"\nfile = "frf.csv"\n', "inputs", "'xg_dd'")]:
        (tmp_path / "run.toml").write_text(base + "\n[[frf]]\n" + entry)
        with pytest.raises(InputError) as error:
            identify.run(identify.load(tmp_path / "run.toml"))
        assert error.value.field == field and words in error.value.message, error.value


EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "laboratory"


def example_config(name: str, data: Path) -> Path:
    """The example's config ``name`` reading the files in ``data`` (fewer averages: shorter tests)."""
    text = (EXAMPLE / name).read_text().replace("../../aseismic-out/example-laboratory/", f"{data}/")
    text = text.replace('channels = "channels.toml"', f'channels = "{EXAMPLE / "channels.toml"}"')
    path = data / name
    path.write_text(text.replace("averages = 24", "averages = 8"))
    return path


def test_the_example_laboratorys_files_identify_the_true_modes(tmp_path):
    spec = importlib.util.spec_from_file_location("make_data", EXAMPLE / "make_data.py")
    make_data = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_data)
    make_data.main(tmp_path, 120.0)
    true = [5.7699, 16.378, 23.866]
    for name in ("identify.toml", "identify-frf.toml"):
        _, result = identify.run(identify.load(example_config(name, tmp_path)))
        assert [m["frequency_hz"] for m in result.data["modes"]] == pytest.approx(true, rel=0.005), name
    folder = read_tests(tmp_path, channels=read_channel_map(EXAMPLE / "channels.toml"))  # index.csv
    assert sorted(folder) == ["command", "ground"] and folder["command"].excited == "u"
    assert folder["ground"].calibration["a3"]["location"] == "floor 3"
