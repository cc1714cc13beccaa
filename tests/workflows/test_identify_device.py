"""``aseismic identify-device`` as a workflow: parameters that ``aseismic simulate`` accepts."""

import json

import pytest

from aseismic.devices import preset
from aseismic.errors import InputError
from aseismic.io import write_tests
from aseismic.lab.damper_tests import section_7_4_tests
from aseismic.workflows import identify_device as workflow
from aseismic.workflows import simulate

CONFIG = """
data = "{data}"
fit_tests = ["step", "random-motion"]
validation_tests = ["held-out"]
models = ["generalized", "bingham"]
[fit]
max_evaluations = 8
start = {{ generalized = "table-9.1" }}
[fit.bounds.generalized]
eta = [20.0, 2000.0]
"""
SIMULATE = """
[structure]
preset = "three-story-mr-benchmark"
[excitation]
time_scale = 5.0
[device]
type = "mr-damper"
[device.parameters]
{parameters}
[control]
strategies = ["passive-on"]
"""


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    path = tmp_path_factory.mktemp("device") / "damper.h5"
    write_tests(path, section_7_4_tests(preset("table-7.2"), duration=1.0))
    return path


def write(tmp_path, text):
    path = tmp_path / "run.toml"
    path.write_text(text)
    return path


def test_outputs_and_parameters_for_simulate(data, tmp_path):
    setup = workflow.load(write(tmp_path, CONFIG.format(data=data)))
    fits, result = workflow.run(setup)
    paths = {p.name for p in workflow.write(fits, result, tmp_path / "out")}
    assert {"parameters-generalized.json", "parameters-bingham.json", "norms.json", "force-held-out.png",
            "table-error-norms.md"} <= paths
    norms = json.loads((tmp_path / "out" / "norms.json").read_text())
    held_out = {name: m["validation"]["held-out"]["E_t"] for name, m in norms["models"].items()}
    assert held_out["generalized"] < held_out["bingham"]
    table = json.loads((tmp_path / "out" / "parameters-generalized.json").read_text())
    lines = "\n".join(f"{k} = {json.dumps(v)}" for k, v in table.items())
    sim_setup, _, _ = simulate.load(write(tmp_path, SIMULATE.format(parameters=lines)))
    assert sim_setup.damper == fits["generalized"].model


@pytest.mark.parametrize("old, new, field", [
    ("eta = [20.0, 2000.0]", "eta = [300.0, 2000.0]", "fit.bounds.generalized.eta"),
    ('models = ["generalized", "bingham"]', 'models = ["magic"]', "models"),
    ('validation_tests = ["held-out"]', 'validation_tests = ["nine"]', "validation_tests"),
    ("max_evaluations = 8", "max_evaluations = 8\nsplit = 1.5", "fit.split"),
    ("max_evaluations = 8", "max_evaluations = 8\nprior = -0.1", "fit.prior"),
    ("max_evaluations = 8", "max_evaluations = 8\nprior = { magic = 0.1 }", "fit.prior.magic"),
])
def test_malformed_configs_name_the_key(data, tmp_path, old, new, field):
    text = CONFIG.format(data=data)
    assert old in text
    with pytest.raises(InputError) as error:
        workflow.run(workflow.load(write(tmp_path, text.replace(old, new))))
    assert error.value.field == field
