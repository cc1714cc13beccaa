"""Config-driven runs: the example reproduces the study, malformed configs are named."""

import json
from pathlib import Path

import pytest

from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.errors import InputError
from aseismic.report import write_result
from aseismic.simulation.strategies import run_strategies
from aseismic.workflows import simulate as workflow

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "mr-benchmark.toml"
TWO_STORY = """
[structure]
mass = [[200.0, 0.0], [0.0, 150.0]]
stiffness = [[4e5, -2e5], [-2e5, 2e5]]
damping = [[300.0, -100.0], [-100.0, 100.0]]
[excitation]
record = "el-centro"
time_scale = 2.0
amplitude = 0.5
[device]
type = "mr-damper"
floor = 2
v_max = 2.0
[device.parameters]
model = "bouc-wen"
c0 = 5000.0
k0 = 2500.0
x0 = 0.0
alpha = 8.8e4
gamma = 1e6
beta = 1e6
A = 120.0
n = 2.0
[control]
strategies = ["none", "passive-on"]
"""


def write(tmp_path, text, name="run.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_example_is_the_seed_setup():
    setup, strategies, directory = workflow.load(EXAMPLE)
    reference = table_8_1.setup(table_8_1.Options())
    assert strategies == ["none", "passive-off", "passive-on", "clipped-optimal", "ideal-active"]
    assert directory == Path("aseismic-out/mr-benchmark")
    assert setup.damper == reference.damper
    assert setup.measured() == reference.measured() and setup.regulated() == reference.regulated()
    ours = run_strategies(setup, ["clipped-optimal"])["clipped-optimal"].response.peaks()
    study = run_strategies(reference, ["clipped-optimal"])["clipped-optimal"].response.peaks()
    assert ours == pytest.approx(study, rel=1e-12)


def test_any_building_writes_the_summary_schema(tmp_path):
    setup, strategies, _ = workflow.load(write(tmp_path, TWO_STORY))
    result = workflow.run(setup, strategies)
    write_result(result, tmp_path / "out")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["units"] == "SI"
    assert set(summary["cases"]) == {"none", "passive-on"}
    assert set(summary["cases"]["passive-on"]["peaks"]) == {"x1", "x2", "d1", "d2", "a1", "a2", "f"}
    assert set(summary["cases"]["none"]["rms"]) == {"x1", "x2", "d1", "d2", "a1", "a2"}
    assert summary["provenance"]["record"] == "el-centro"
    assert (tmp_path / "out" / "time-histories.png").is_file()
    on, none = summary["cases"]["passive-on"]["peaks"], summary["cases"]["none"]["peaks"]
    assert on["x2"] < none["x2"]


@pytest.mark.parametrize("old, new, field", [
    ('strategies = ["none", "passive-on"]', 'strategies = ["none", "semi-passive"]', "control.strategies"),
    ('strategies = ["none", "passive-on"]', 'strategies = ["none"]\nweights = { a9 = 1.0 }', "control.weights"),
    ('strategies = ["none", "passive-on"]', 'strategies = ["none"]\nr = 0.0', "control.r"),
    ("floor = 2", "floor = 3", "device.floor"),
    ("v_max = 2.0", "v_max = 0.0", "device.v_max"),
    ("v_max = 2.0", "v_max = 2.0\ncolour = 1", "device.colour"),
    ('model = "bouc-wen"', 'model = "magic"', "device.parameters.model"),
    ("c0 = 5000.0", "c0 = -5000.0", "device.parameters.c0"),
    ("n = 2.0", "n = 0.5", "device.parameters.n"),
    ("stiffness = [[4e5, -2e5], [-2e5, 2e5]]", "stiffness = [[4e5, -2e5], [-2e5, -2e5]]", "structure.stiffness"),
    ("mass = [[200.0, 0.0], [0.0, 150.0]]", "", "structure.mass"),
    ('record = "el-centro"', 'record = "missing.dat"\ndt = 0.01\nunits = "g"', "excitation.record"),
    ("time_scale = 2.0", "time_scale = -2.0", "excitation.time_scale"),
    ("amplitude = 0.5", "amplitude = nan", "excitation.amplitude"),
])
def test_malformed_configs_name_the_field(tmp_path, old, new, field):
    assert old in TWO_STORY
    with pytest.raises(InputError) as error:
        setup, strategies, _ = workflow.load(write(tmp_path, TWO_STORY.replace(old, new)))
        workflow.run(setup, strategies)
    assert error.value.field == field


def test_preset_and_parameters_are_exclusive(tmp_path):
    text = TWO_STORY.replace('type = "mr-damper"', 'type = "mr-damper"\npreset = "table-7.2"')
    with pytest.raises(InputError) as error:
        workflow.load(write(tmp_path, text))
    assert error.value.field == "device"


def test_unknown_preset_and_bad_toml(tmp_path):
    with pytest.raises(InputError) as error:
        workflow.load(write(tmp_path, EXAMPLE.read_text().replace('"table-7.2"', '"table-7.3"')))
    assert error.value.field == "device.preset"
    with pytest.raises(InputError) as error:
        workflow.load(write(tmp_path, "[structure\nmass = 1"))
    assert error.value.field == "config"
