"""``aseismic experiment``: a short run through the command, its outputs, ``aseismic identify`` on
the records it writes, and bad configs refused with one line and exit 2 before anything runs."""

import json
from pathlib import Path

import h5py
import pytest

from aseismic.cli import main
from aseismic.errors import InputError
from aseismic.workflows import experiment as workflow
from aseismic.workflows import identify

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "experiment"
EXAMPLE = EXAMPLES / "chapter-4.toml"

SHORT = {  # a cheaper run than the example's: shorter records and test, a given authority
    "duration = 200.0": "duration = 80.0",
    "averages = 20": "averages = 8",
    "period = 40.0": "period = 10.0",
    "settle = 5.0": "settle = 2.0",
    "force_rms = 167.0         # N: calibrate the authority to this controlled rms force": "control_weight = 1e6",
}


def config(tmp_path, changes=SHORT, extra=""):
    text = EXAMPLE.read_text()
    for old, new in changes.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "experiment.toml"
    path.write_text(text + extra)
    return path


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    directory = tmp_path_factory.mktemp("experiment")
    second = ('\n[[design]]\nname = "Light"\nweights = { a3 = 1.0 }\nmeasurements = ["a1", "a2", "a3"]\n'
              'control_weight = 1e7\n')
    text = config(directory).read_text().replace("[output]", second + "\n[output]")
    (directory / "two.toml").write_text(text)
    main(["experiment", str(directory / "two.toml"), "--out", str(directory / "out")])
    return directory / "out"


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


def test_a_bad_config_is_one_line_and_exit_2(tmp_path, capsys):
    path = config(tmp_path, {"rms = 0.922": "rms = -0.922"})
    with pytest.raises(SystemExit) as exit_:
        main(["experiment", str(path), "--out", str(tmp_path / "out")])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aseismic: error: test.rms:")
    assert not (tmp_path / "out").exists()
