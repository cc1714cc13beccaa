"""``aseismic experiment``: a short run through the command, its outputs, ``aseismic identify`` on
the records it writes, and bad configs refused with one line and exit 2 before anything runs."""

import dataclasses
import importlib.util
import json
from pathlib import Path

import h5py
import numpy as np
import pytest

from aseismic.cli import main
from aseismic.dissertation.chapter_5 import experiment as chapter_5
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.io import read_drive
from aseismic.lab.damper_rig import DamperRig
from aseismic.lab.rig_file import read_rig, write_rig
from aseismic.workflows import experiment as workflow
from aseismic.workflows import identify

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "experiment"
LABORATORY = EXAMPLES.parent / "laboratory"
EXAMPLE = EXAMPLES / "chapter-4.toml"

SHORT = {  # a cheaper run than the example's: shorter records and test, a given authority
    "duration = 200.0": "duration = 80.0",
    "averages = 20": "averages = 8",
    "period = 40.0": "period = 10.0",
    "settle = 5.0": "settle = 2.0",
    "force_rms = 167.0         # N: calibrate the authority to this controlled rms force": "control_weight = 1e6",
}


def edited(example, tmp_path, changes, extra=""):
    """``example`` with each of ``changes`` (old → new, each present) and ``extra`` appended, in ``tmp_path``."""
    text = example.read_text()
    for old, new in changes.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / example.name
    path.write_text(text + extra)
    return path


def config(tmp_path, changes=SHORT, extra=""):
    return edited(EXAMPLE, tmp_path, changes, extra)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    directory = tmp_path_factory.mktemp("experiment")
    second = ('\n[[design]]\nname = "Light"\nweights = { a3 = 1.0 }\nmeasurements = ["a1", "a2", "a3"]\n'
              'control_weight = 1e7\n')
    text = config(directory, {**SHORT, "csi = true": "csi = true\nrefit = false"}).read_text()
    text = text.replace("[output]", second + "\n[output]\ndrives = true")
    (directory / "two.toml").write_text(text)
    main(["experiment", str(directory / "two.toml"), "--out", str(directory / "out")])
    return directory / "out"


def example_laboratory():
    spec = importlib.util.spec_from_file_location("make_experiment_data", LABORATORY / "make_experiment_data.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def on_records(written, path, changes=None):
    """The ``written`` run's config on its records, not its rig: ``[records]`` for ``[rig]`` and
    ``[calibrate]``, no drives; then each of ``changes`` (old → new, each present)."""
    records = (f'[records]\nkind = "bracing"\nidentification = {{ data = "{written / "records.h5"}" }}\n'
               f'closed_loop = {{ data = "{written / "tests.h5"}" }}\n')
    text = example_laboratory().records_config((written.parent / "two.toml").read_text(), records,
                                               str(path.parent / "out"))
    for old, new in (changes or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    path.write_text(text)
    return path


def test_the_experiment_on_the_runs_records_without_its_rig_gives_its_designs_and_table(written, tmp_path, capsys):
    main(["experiment", str(on_records(written, tmp_path / "records.toml")), "--out", str(tmp_path / "out")])
    out = tmp_path / "out"
    exported = sorted(path.name for path in (written / "controllers").iterdir())
    assert exported == ["controlled.c", "controlled.h", "light.c", "light.h"]
    assert sorted(path.name for path in (out / "controllers").iterdir()) == exported
    for name in exported:  # the designs' matrices, to the last digit, as the DSP gets them
        assert (out / "controllers" / name).read_text() == (written / "controllers" / name).read_text()
    rig_table, records_table = (json.loads((where / "table-4.1.json").read_text()) for where in (written, out))
    assert [row["values"] for row in records_table["rows"]] == [row["values"] for row in rig_table["rows"]]
    with h5py.File(written / "model.h5") as rig_model, h5py.File(out / "model.h5") as records_model:
        assert all(np.array_equal(rig_model[f"model/{key}"][()], records_model[f"model/{key}"][()]) for key in "ABCD")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["rig"].startswith("none") and summary["calibrations"] == []
    assert all("needs the rig" in design["note"] for design in summary["designs"].values())
    assert "loop_gain" not in summary["designs"]["Controlled"]  # no experimental loop gain without the rig
    assert "experimental loop gain not measured: it needs the rig" in capsys.readouterr().err


def test_the_example_laboratorys_files_give_the_runs_table_without_the_rig(written, tmp_path):
    config = example_laboratory().main(written, tmp_path / "lab", written.parent / "two.toml")
    header = (tmp_path / "lab" / "logs" / "Controlled.csv").read_text().splitlines()[1]
    assert header == "TIME_S,TABLE_ACC,LVDT_1,ACC1,ACC2,ACC3,LOAD,CMD"  # the lab's columns, in volts
    setup = workflow.load(config)
    found, result = workflow.run(setup)
    rig_table = json.loads((written / "table-4.1.json").read_text())
    for ours, rigs in zip(result.tables[0].rows, rig_table["rows"], strict=True):
        assert [value is None for value in ours.values] == [value is None for value in rigs["values"]]
        assert [v for v in ours.values if v is not None] == pytest.approx([v for v in rigs["values"] if v is not None],
                                                                          rel=1e-9)
    assert [design.control_weight for design in found.designs] == [1e6, 1e7]


def test_the_example_laboratorys_rig_run_loads():
    assert workflow.load(LABORATORY / "experiment-rig.toml").spec.designs[0].control_weight == 1e6


@pytest.mark.parametrize("changes, field", [
    ({'kind = "bracing"': 'kind = "tendons"'}, "records.kind"),
    ({'kind = "bracing"': 'kind = "crane"'}, "records.kind"),
    ({"[identification]": "[calibrate]\nsensor_gain = { peak_hz = 41.5, peak = 3 }\n\n[identification]"},
     "calibrate"),
    ({"control_weight = 1e6": "force_rms = 167.0"}, "design[0].force_rms"),
    ({"[output]": "[output]\ndrives = true"}, "output.drives"),
    ({"[records]": "[rig]\npreset = \"notre-dame-bracing\"\n\n[records]"}, "rig"),
    ({"identification = { data": "identification = { dta"}, "records.identification.dta"),
    ({"records.h5": "missing.h5"}, "records.identification.data"),
    ({'measurements = ["a1", "a2", "a3"]': 'measurements = ["a1", "a4"]'}, "design[1].measurements"),
])
def test_bad_configs_on_records_name_the_key(written, tmp_path, changes, field):
    with pytest.raises(InputError) as error:
        workflow.load(on_records(written, tmp_path / "records.toml", changes))
    assert error.value.field == field


def test_an_experiment_on_records_without_the_closed_loop_logs_says_which(written, tmp_path):
    setup = workflow.load(on_records(written, tmp_path / "records.toml", {"tests.h5": "records.h5"}))
    with pytest.raises(InputError, match="no closed-loop log 'uncontrolled'") as error:
        workflow.run(setup)
    assert error.value.field == "records.closed_loop"


def test_an_experiment_on_records_has_no_rig_to_write(written, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["experiment", str(on_records(written, tmp_path / "records.toml")), "--write-rig",
              str(tmp_path / "rig.toml")])
    assert exit_.value.code == 2
    assert capsys.readouterr().err.strip().startswith("aseismic: error: --write-rig:")


def test_a_short_experiment_writes_its_outputs(written):
    names = {path.name for path in written.iterdir()}
    assert {"records.h5", "model.h5", "tests.h5", "summary.json", "table-4.1.json", "figure-4.17.png",
            "figure-4.21.png", "manifest.json"} <= names
    table = json.loads((written / "table-4.1.json").read_text())
    assert [row["label"] for row in table["rows"]] == ["Uncontrolled", "Zeroed-Control", "Zeroed-Control (% reduction)",
                                                      "Controlled", "Controlled (% reduction)", "Light",
                                                      "Light (% reduction)"]
    assert table["rows"][-1]["seed"] == [None] * 5  # the seed has no such design
    summary = json.loads((written / "summary.json").read_text())
    design = summary["designs"]["Controlled"]
    assert design["control_weight"] == 1e6 and design["rig_closed_loop_spectral_radius"] < 1
    assert summary["designs"]["Light"]["passed_rule"] and "figure-4.17-Light.png" in names
    with h5py.File(written / "tests.h5") as tests:
        assert set(tests["tests"]) == {"uncontrolled", "zeroed-control", "Controlled", "Light"}
        assert tests["tests/Controlled"].attrs["fs"] == 1000.0


def test_the_drives_are_written_for_a_real_table_controller(written):
    names = sorted(path.name for path in (written / "drives").iterdir())
    assert names == ["broadband.txt", "u-test.txt", "xg_dd-test.txt"]
    broadband, command = (read_drive(written / "drives" / name) for name in ("broadband.txt", "u-test.txt"))
    assert broadband.unit == "m" and broadband.signal == "table displacement command"
    assert broadband.duration == pytest.approx(10.0)  # the test's period
    assert command.unit == "V" and command.fs == 4 * 512.0 and command.duration == pytest.approx(80.0)
    assert np.std(command.values) == pytest.approx(0.01, rel=0.02)  # the command test's rms
    with h5py.File(written / "records.h5") as records:  # the records say what they hold
        assert records["tests/xg_dd-test/a1"].attrs["unit"] == "V"
        assert records["tests/xg_dd-test/a1"].attrs["sensor_unit"] == "m/s2"
    with h5py.File(written / "tests.h5") as tests:
        assert tests["tests/Controlled/a1"].attrs["unit"] == "m/s2" and tests["tests/Controlled/u"].attrs["unit"] == "V"


def test_identify_reads_the_records_as_a_real_laboratorys(written, tmp_path):
    text = (EXAMPLES / "identify-records.toml").read_text()
    text = text.replace('"../../aseismic-out/experiment/records.h5"', f'"{written / "records.h5"}"')
    text = text.replace("averages = 20", "averages = 8").replace("order = 14", "order = 14\nrefit = false")
    path = tmp_path / "identify.toml"
    path.write_text(text)
    setup = identify.load(path)
    found, result = identify.run(setup)
    assert found.reduced.nstates == 14
    frequencies = [mode["frequency_hz"] for mode in result.data["modes"]]
    assert min(abs(f / 41.5 - 1) for f in frequencies) < 0.02  # the oil-column mode the sensor gain was set to


@pytest.mark.parametrize("changes, extra, field", [
    ({'preset = "notre-dame-bracing"': 'preset = "notre-dame"'}, "", "rig.preset"),
    ({"# [rig.parameters]": "[rig.parameters]", '# "table.mass" = 150.0': '"table.mas" = 150.0'}, "",
     "rig.parameters.table.mas"),
    ({"# [rig.parameters]": "[rig.parameters]", '# "table.mass" = 150.0': '"table.mass" = -1.0'}, "",
     "rig.parameters.table.mass"),
    ({"# [rig.parameters]": "[rig.parameters]", '# "table.mass" = 150.0': '"sensors.a4.span" = 10.0'}, "",
     "rig.parameters.sensors.a4.span"),
    ({"# [rig.parameters]": "[rig.parameters]", '# "table.mass" = 150.0': '"sensors.a1.noise" = -1.0'}, "",
     "rig.parameters.sensors.a1.noise"),
    ({"rms = 0.922": "rms = -0.922"}, "", "test.rms"),
    ({"fs = 1000.0": "fs = 0.0"}, "", "dsp.fs"),
    ({"output_bits = [16, 16, 12, 12]": "output_bits = [16, 1]"}, "", "dsp.output_bits[1]"),
    ({"total_delay = 700e-6": "total_delay = -1e-3"}, "", "dsp.total_delay"),
    ({"total_delay = 700e-6": 'total_delay = "0.7 ms"'}, "", "dsp.total_delay"),
    ({"above_hz = 50.0": "above_hz = -50.0"}, "", "loop_gain.above_hz"),
    ({"band = [0.0, 100.0]\nperiod": "band = [100.0, 0.0]\nperiod"}, "", "test.band"),
    ({"poles = { xg_dd = 10, u = 12 }": "poles = { xg_dd = 10 }"}, "", "identification.poles"),
    ({"noise_ratio = 50.0": "noise_ratio = 50.0\ncontrol_weight = 1e6"}, "", "design[0]"),
    ({"averages = 20": "avrages = 20"}, "", "identification.avrages"),
    ({"poles = { xg_dd = 10, u = 12 }": "poles = { xg_dd = 10.5, u = 12 }"}, "", "identification.poles.xg_dd"),
    ({"band = [0.0, 100.0]\nground_rms": "band = [0.0, 300.0]\nground_rms"}, "", "identification.band"),
    ({"force_rms = 167.0         # N: calibrate the authority to this controlled rms force": ""}, "", "design[0]"),
    ({'measurements = ["x_p", "a1", "a2", "a3", "f"]': 'measurements = ["x_p", "a4"]'}, "",
     "design[0].measurements"),
    ({'table = { output = "a3", rms = 2.32 }': 'table = { output = "x3", rms = 2.32 }'}, "", "calibrate.table.output"),
])
def test_bad_configs_name_the_key(tmp_path, changes, extra, field):
    with pytest.raises(InputError) as error:
        workflow.load(config(tmp_path, changes, extra))
    assert error.value.field == field


def test_identification_from_rest_is_a_config_key(tmp_path):
    """``periodic = false``: each identification test starts with the rig at rest (a ground test then
    needs a band that starts above 0 Hz, refused otherwise by name)."""
    key = {"csi = true": "csi = true\nperiodic = false"}
    band = {"band = [0.0, 100.0]\nground_rms": "band = [1.0, 100.0]\nground_rms"}
    assert workflow.load(config(tmp_path, {**key, **band})).spec.identification.periodic is False
    assert workflow.load(config(tmp_path)).spec.identification.periodic is True
    with pytest.raises(InputError) as error:
        workflow.load(config(tmp_path, {"csi = true": 'csi = true\nperiodic = "no"'}))
    assert error.value.field == "identification.periodic"
    with pytest.raises(InputError) as error:
        workflow.load(config(tmp_path, key))
    assert error.value.field == "identification.band"


def test_a_bad_config_is_one_line_and_exit_2(tmp_path, capsys):
    path = config(tmp_path, {"rms = 0.922": "rms = -0.922"})
    with pytest.raises(SystemExit) as exit_:
        main(["experiment", str(path), "--out", str(tmp_path / "out")])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aseismic: error: test.rms:")
    assert not (tmp_path / "out").exists()


AMD_EXAMPLE = EXAMPLES / "chapter-6.toml"
AMD_SHORT = {  # the chapter 6 config, cheaper: shorter records, tests and earthquake, given authorities
    "duration = 200.0": "duration = 80.0",
    "averages = 20": "averages = 8",
    "period = 40.0": "period = 10.0",
    "settle = 5.0": "settle = 2.0",
    "speed = 5.0": "speed = 5.0\nperiod = 20.0\ntail = 1.0",
    "command_rms = 0.057       # V: calibrate the authority to this controlled rms command": "control_weight = 1e3",
    "command_rms = 0.055": "control_weight = 100.0",
}


def amd_config(tmp_path, changes=AMD_SHORT):
    return edited(AMD_EXAMPLE, tmp_path, changes)


def test_the_mass_driver_experiment_writes_tables_6_2_and_6_3(tmp_path):
    main(["experiment", str(amd_config(tmp_path)), "--out", str(tmp_path / "out")])
    out = tmp_path / "out"
    tables = {number: json.loads((out / f"table-{number}.json").read_text()) for number in ("6.2", "6.3")}
    for found in tables.values():
        assert [row["label"] for row in found["rows"]] == ["Uncontrolled", "Controller A", "Controller A (% reduction)",
                                                          "Controller B", "Controller B (% reduction)"]
    uncontrolled = tables["6.2"]["rows"][0]["values"]
    assert uncontrolled[2] == pytest.approx(76.0, rel=1e-3)  # the level: ẍa3 in in/s²
    assert tables["6.3"]["rows"][0]["values"][2] == pytest.approx(274.0, rel=0.01)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["designs"]["Controller B"]["control_weight"] == 100.0
    with h5py.File(out / "records.h5") as records:
        assert set(records["tests/u-test"]) >= {"u", "a_m", "a1", "a2", "a3"}
    with h5py.File(out / "tests.h5") as tests:
        assert {"earthquake-Uncontrolled", "earthquake-Controller A", "earthquake-Controller B"} <= set(tests["tests"])


@pytest.mark.parametrize("changes, field", [
    ({'channel = "a3"            # the level': 'channel = "a9"            # the level'}, "test.channel"),
    ({'uncontrolled = "zeroed"': 'uncontrolled = "removed"'}, "test.uncontrolled"),
    ({'calibrate = { channel = "a3", peak = 6.9596 }': 'calibrate = { channel = "x3", peak = 6.9596 }'},
     "earthquake.calibrate.channel"),
    ({'calibrate = { channel = "a3", peak = 6.9596 }': 'calibrate = { channel = "a3", peak = -1.0 }'},
     "earthquake.calibrate.peak"),
    ({"speed = 5.0": "speed = 5.0\nperiod = 5.0"}, "earthquake.period"),
    ({'record = "el-centro"': 'record = "missing.at2"'}, "earthquake.record"),
    ({"rolloff = { corner_hz = 35.0, gain = 10.0 }": "rolloff = { corner_hz = 35.0 }"}, "design[1].rolloff.gain"),
    ({"rolloff = { corner_hz = 35.0, gain = 10.0 }": "rolloff = { corner_hz = -35.0, gain = 10.0 }"},
     "design[1].rolloff.corner_hz"),
    ({"command_rms = 0.055": "command_rms = 0.055\nforce_rms = 100.0"}, "design[1]"),
    ({"command_rms = 0.055": "command_rms = -0.055"}, "design[1].command_rms"),
    ({'weights = { a2 = 1.0, a3 = 1.0 }\nmeasurements = ["a_m", "a1", "a2", "a3"]\nground_filter = { omega_g = 78.0, '
      'zeta_g = 0.6 }\nrolloff': 'weights = { a2 = 1.0, a3 = 1.0 }\nmeasurements = ["a_m", "a1", "a2", "a3"]\n'
      'ground_filter = { omega_g = 78.0 }\nrolloff'}, "design[1].ground_filter.zeta_g"),
    ({'measurements = ["a_m", "a1", "a2", "a3"]\nground_filter = { omega_g = 78.0, zeta_g = 0.6 }   #':
      'measurements = ["x_p", "a1"]\nground_filter = { omega_g = 78.0, zeta_g = 0.6 }   #'}, "design[0].measurements"),
])
def test_bad_mass_driver_configs_name_the_key(tmp_path, changes, field):
    with pytest.raises(InputError) as error:
        workflow.load(amd_config(tmp_path, changes))
    assert error.value.field == field


TENDON_EXAMPLE = EXAMPLES / "chapter-5.toml"
TENDON_DESIGN_C_D = TENDON_EXAMPLE.read_text().split("[[design]]")[3:5]
TENDON_SHORT = {  # the chapter 5 config, cheaper: shorter records and tests, given authorities (about the
    # calibrated), designs A, B (displacements, a combination) and E (the ground measured) only
    "duration = 800.0": "duration = 400.0",
    "period = 20.0\nsettle = 8.0": "period = 10.0\nsettle = 4.0",
    "command_rms = 0.162": "control_weight = 220.0",
    "command_rms = 0.125": "control_weight = 110.0",
    "[[design]]" + TENDON_DESIGN_C_D[0] + "[[design]]" + TENDON_DESIGN_C_D[1]: "",
    "command_rms = 0.22": "control_weight = 0.61",
}


def tendon_config(tmp_path, changes=TENDON_SHORT):
    return edited(TENDON_EXAMPLE, tmp_path, changes)


def test_the_chapter_5_example_is_the_presets_experiment():
    loaded, preset = workflow.load(TENDON_EXAMPLE).spec, chapter_5.spec()
    for name in ("rig", "identification", "designs", "dsp_fs", "board", "rule", "uncontrolled", "drift",
                 "relative_displacements"):
        assert getattr(loaded, name) == getattr(preset, name), name
    assert loaded.test.rms == pytest.approx(preset.test.rms, rel=1e-12)  # 53.0 in/s² written in m/s²
    assert dataclasses.replace(loaded.test, rms=preset.test.rms) == preset.test
    quake, expected = loaded.earthquake, preset.earthquake
    assert (quake.channel, quake.peak, quake.amplitude, quake.speed, quake.tail, quake.period) == (
        expected.channel, expected.peak, expected.amplitude, expected.speed, expected.tail, expected.period)


def test_the_tendon_experiment_writes_tables_5_2_5_3_and_5_5(tmp_path):
    main(["experiment", str(tendon_config(tmp_path)), "--out", str(tmp_path / "out")])
    out = tmp_path / "out"
    tables = {number: json.loads((out / f"table-{number}.json").read_text()) for number in ("5.2", "5.3", "5.5")}
    labels = ["uncontrolled", "A", "B", "C", "D", "E"]
    assert [row["label"] for row in tables["5.2"]["rows"] if row["section"] == "Experimental"] == labels
    assert [row["label"] for row in tables["5.5"]["rows"]] == ["uncontrolled", "A", "B", "E"]
    uncontrolled = tables["5.2"]["rows"][0]["values"]
    assert uncontrolled[2] == pytest.approx(53.0, rel=1e-3)  # the level: ẍa3 in in/s²
    run = {row["label"]: row["values"] for row in tables["5.2"]["rows"][1:6]}
    assert all(run[label][2] < uncontrolled[2] for label in "ABE")
    assert all(value is None for value in run["C"] + run["D"])  # not in this config
    summary = json.loads((out / "summary.json").read_text())
    assert summary["designs"]["E"]["control_weight"] == 0.61
    assert set(summary["disconnected_sensor_E"]) == {"x_a", "a1", "a2", "a3", "xg_dd"}
    with h5py.File(out / "tests.h5") as tests:
        assert {"earthquake-Uncontrolled", "earthquake-E"} <= set(tests["tests"])


@pytest.mark.parametrize("changes, field", [
    ({"amplitude = 0.25": "amplitude = 0.25\ncalibrate = { channel = \"a3\", peak = 4.0 }"}, "earthquake"),
    ({"amplitude = 0.25": "amplitude = -0.25"}, "earthquake.amplitude"),
    ({"drift = 0.01": "drift = 0.7"}, "test.drift"),
    ({'amplitude = 0.25\nchannel = "a3"': 'amplitude = 0.25\nchannel = "x9"'}, "earthquake.channel"),
    ({"search_tolerance = 0.02": "search_tolerance = -0.02"}, "test.search_tolerance"),
    ({"relative_displacements = true": 'relative_displacements = "yes"'}, "identification.relative_displacements"),
    ({"d2 = { x2 = 1000.0, x1 = -1000.0 }": 'd2 = { x2 = 1000.0, x1 = "minus" }'}, "design[1].weights.d2.x1"),
    ({'measurements = ["x_a", "a1", "a2", "a3", "xg_dd"]': 'measurements = ["x_a", "x_g"]'},
     "design[4].measurements"),
])
def test_bad_tendon_configs_name_the_key(tmp_path, changes, field):
    with pytest.raises(InputError) as error:
        workflow.load(tendon_config(tmp_path, changes))
    assert error.value.field == field


CH9_EXAMPLE = EXAMPLES / "chapter-9.toml"
CH9_SHORT = {  # the chapter 9 config, cheaper: a shorter identification, one design at a given weight, one
    # earthquake amplitude, one short broadband test on a flat spectrum
    "duration = 200.0\nband = [0.0, 50.0]": "duration = 20.0\nband = [0.0, 50.0]",
    "averages = 20": "averages = 4",
    "amplitudes = [1.2, 0.8]": "amplitudes = [0.8]",
    "levels = [1.96133, 1.2748645, 0.588399]": "levels = [0.588399]",
    "duration = 200.0\nseed = 9": "duration = 10.0\nseed = 9",
    'calibrate = { channel = "x3", rms = 0.00467, level = 1.96133 }': "exponent = 1.0",
    "peak_force = 696.0": "control_weight = 1e-4",
}


def test_the_chapter_9_example_is_the_studys_procedure():
    from aseismic.dissertation.chapter_9 import tables
    from aseismic.dissertation.chapter_9.experiment import identification_plan

    spec = workflow.load(CH9_EXAMPLE).spec
    assert spec.identification == identification_plan()
    assert [(d.name, d.weights, d.peak_force) for d in spec.designs] == [
        (d.name, d.weights, d.peak_force) for d in tables.DESIGNS]
    assert spec.earthquakes == tuple(tables.EARTHQUAKES.values()) and spec.speed == 5.0
    assert spec.exponent_target == ("x3", pytest.approx(tables.UNCONTROLLED_X3, rel=1e-15),
                                    pytest.approx(tables.RANDOM["9.5"] * 9.80665, rel=1e-15))
    assert spec.random_levels == pytest.approx([level * 9.80665 for level in tables.RANDOM.values()])


def test_the_chapter_9_rig_is_written_as_a_file_that_the_config_runs_on(tmp_path, capsys):
    """``--write-rig`` on the chapter 9 config writes its damper rig (rig, damper, driver); a config
    naming that file (``[rig] file``) loads the same procedure on the same rig."""
    main(["experiment", str(CH9_EXAMPLE), "--write-rig", str(tmp_path / "damper-rig.toml")])
    assert capsys.readouterr().err.startswith("wrote ")
    written = read_rig(tmp_path / "damper-rig.toml")
    assert written == notre_dame_damper() and isinstance(written, DamperRig)
    config = tmp_path / "on-file.toml"
    config.write_text(CH9_EXAMPLE.read_text().replace('preset = "notre-dame-damper"', 'file = "damper-rig.toml"'))
    assert workflow.load(config).spec.rig == notre_dame_damper()
    assert workflow.load(config).spec.designs == workflow.load(CH9_EXAMPLE).spec.designs


@pytest.mark.parametrize("old, new, field", [
    ("k1 = ", "k_one = ", "rig.damper.k_one"),
    ("resistance = 4.0", "resistance = -4.0", "rig.driver.resistance"),
    ("v_max = 2.25\n", "", "rig.v_max"),
    ("masses = [", "masses = [-1.0, ", "rig.rig.frame.masses"),
])
def test_a_bad_damper_rig_file_names_the_key(tmp_path, old, new, field):
    path = write_rig(tmp_path / "damper-rig.toml", notre_dame_damper())
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError) as error:
        read_rig(path)
    assert error.value.field.startswith(field), error.value.field


def test_a_short_chapter_9_experiment_writes_its_tables_and_controllers(tmp_path):
    text = CH9_EXAMPLE.read_text()
    for old, new in CH9_SHORT.items():
        assert old in text, old
        text = text.replace(old, new)
    start = text.index('[[design]]\nname = "Clipped-opt. B"')
    path = tmp_path / "chapter-9.toml"
    path.write_text(text[:start] + text[text.index("[output]"):])
    main(["experiment", str(path), "--out", str(tmp_path / "out")])
    table = json.loads((tmp_path / "out" / "table-earthquake-0.8.json").read_text())
    assert [row["label"] for row in table["rows"]] == ["Uncontrolled", "Passive-off", "Passive-on", "Clipped-opt. A"]
    x3 = {row["label"]: row["values"][2] for row in table["rows"]}
    assert x3["Passive-on"] < x3["Uncontrolled"] and x3["Clipped-opt. A"] < x3["Uncontrolled"]  # the damper helps
    assert sorted(path.name for path in (tmp_path / "out" / "controllers").iterdir()) == [
        "clipped_opt__a.c", "clipped_opt__a.h"]
    assert (tmp_path / "out" / "table-random-0.588399.json").is_file()


@pytest.mark.parametrize("changes, field", [
    ({"peak_force = 696.0": "peak_force = 696.0\ncontrol_weight = 1e-4"}, "design[0]"),
    ({"peak_force = 696.0": "peak_force = -696.0"}, "design[0].peak_force"),
    ({"poles = { xg_dd = 6, f = 6 }": "poles = { xg_dd = 6, u = 6 }"}, "identification.poles"),
    ({"amplitudes = [1.2, 0.8]": "amplitudes = [1.2, -0.8]"}, "earthquake.amplitudes"),
    ({"seed = 9": "seed = 9\nexponent = 1.0"}, "random"),
    ({"weights = { a3 = 1.0 }\npeak_force = 668.0": "weights = { a3 = \"one\" }\npeak_force = 668.0"},
     "design[1].weights.a3"),
])
def test_bad_chapter_9_configs_name_the_key(tmp_path, changes, field):
    with pytest.raises(InputError) as error:
        workflow.load(edited(CH9_EXAMPLE, tmp_path, changes))
    assert error.value.field == field
