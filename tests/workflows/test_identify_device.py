"""``aseismic identify-device`` as a workflow: parameters that ``aseismic simulate`` accepts."""

import json
from pathlib import Path

import numpy as np
import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.errors import InputError
from aseismic.io import write_tests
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


RANRAN = Path(__file__).resolve().parents[3] / "shared" / "data" / "mr-damper" / "ranran_50.csv"


def ranran_csv(path, seconds, saturated_tail=0):
    """The first ``seconds`` of ranran_50.csv in its own layout; with ``saturated_tail`` samples
    appended in which the load cell sits at 4545.45 N and the velocity spikes past 60 cm/s (a
    stand-in for the second measured test's fault, which the shared data do not hold)."""
    table = np.genfromtxt(RANRAN, delimiter=",", names=True, dtype=float, encoding="utf-8")
    fs = float(table["fs"][0])
    n = int(seconds * fs)
    columns = {key: table[key][:n].copy() for key in ("t", "D", "V", "Y", "F")}
    if saturated_tail:
        extra = {key: table[key][n:n + saturated_tail].copy() for key in columns}
        extra["F"][:] = 4545.45
        extra["V"][5:9] = [62.0, 71.0, 66.0, 64.0]
        columns = {key: np.concatenate([columns[key], extra[key]]) for key in columns}
    lines = ["t,D,V,Y,F,fs,"]
    for k in range(columns["t"].size):
        row = ",".join(f"{columns[key][k]:.7g}" for key in ("t", "D", "V", "Y", "F"))
        lines.append(f"{row},{fs if k == 0 else ''},")
    path.write_text("\n".join(lines) + "\n")
    return path


DEVICE = """
data = {data}
models = ["bingham"]
{extra}
[fit]
max_evaluations = 10
"""


@pytest.mark.skipif(not RANRAN.is_file(), reason="shared data not present")
def test_a_saturated_tail_is_found_reported_and_left_out(tmp_path):
    clean = ranran_csv(tmp_path / "clean.csv", 3.0)
    faulty = ranran_csv(tmp_path / "faulty.csv", 3.0, saturated_tail=229)
    runs = {}
    for name, data, extra in [("clean", clean, ""), ("excluded", faulty, ""), ("kept", faulty, 'faults = "keep"')]:
        setup = workflow.load(write(tmp_path, DEVICE.format(data=json.dumps(str(data)), extra=extra)))
        fits, result = workflow.run(setup)
        workflow.write(fits, result, tmp_path / name)
        runs[name] = (setup, fits["bingham"], json.loads((tmp_path / name / "norms.json").read_text()))
    setup, fit, norms = runs["excluded"]
    kinds = {(f["channel"], f["kind"]) for f in norms["faults"]}
    assert kinds == {("f", "saturated"), ("xdot", "spike")}
    saturation = next(f for f in norms["faults"] if f["kind"] == "saturated")
    assert saturation["samples"] == 229 and saturation["left_out"] and saturation["value"] == 4545.45
    assert "channel 'f'" in saturation["message"] and "229 samples" in saturation["message"]
    e_clean = runs["clean"][1].norms["clean"].E_t
    e_excluded = fit.norms["faulty"].E_t
    assert abs(e_excluded / e_clean - 1) < 0.01
    assert setup.fit_tests[0].time.size == runs["clean"][0].fit_tests[0].time.size
    kept = runs["kept"]
    assert not any(f["left_out"] for f in kept[2]["faults"]) and len(kept[2]["faults"]) == 2
    assert kept[1].norms["faulty"].E_t > 1.2 * e_clean  # the fault dominates the norm when kept
    assert runs["clean"][2]["faults"] == []


@pytest.mark.skipif(not RANRAN.is_file(), reason="shared data not present")
def test_data_as_a_list_of_files(tmp_path):
    one = ranran_csv(tmp_path / "one.csv", 1.0)
    two = ranran_csv(tmp_path / "two.csv", 1.5)
    text = DEVICE.format(data=json.dumps([str(one), str(two)]), extra='validation_tests = ["two"]\nfit_tests = ["one"]')
    setup = workflow.load(write(tmp_path, text))
    assert [t.name for t in setup.fit_tests] == ["one"] and [t.name for t in setup.validation_tests] == ["two"]
    for data, extra, field in [([str(one), str(tmp_path / "missing.csv")], "", "data"),
                               ([str(one), str(two)], 'validation_tests = ["three"]', "validation_tests"),
                               ([str(one), str(one)], "", "data"),
                               ([], "", "data"),
                               ([str(one)], 'faults = "maybe"', "faults")]:
        with pytest.raises(InputError) as error:
            workflow.load(write(tmp_path, DEVICE.format(data=json.dumps(data), extra=extra)))
        assert error.value.field == field, (data, extra)


def onset_csv(path, seconds):
    """The first ``seconds`` of ranran_50.csv with issue 24's fault appended (``fault_patterns.with_fault``:
    a velocity burst, a displacement step, the displacement flat under a ±2 kN swing, the load cell
    at its rail), in the CSV layout (cm, cm/s)."""
    from fault_patterns import with_fault

    from aseismic.io.records import read_tests

    record = read_tests(RANRAN)["ranran_50"]
    channels = with_fault(record.channels, int(seconds * record.fs))
    lines = ["t,D,V,Y,F,fs,"]
    for k in range(channels["x"].size):
        x, xdot, v, f = (channels[name][k] for name in ("x", "xdot", "v", "f"))
        values = (k / record.fs, x / 0.01, xdot / 0.01, v, f)
        lines.append(",".join(f"{value:.7g}" for value in values) + f",{record.fs if k == 0 else ''},")
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.skipif(not RANRAN.is_file(), reason="shared data not present")
def test_a_fault_is_left_out_from_its_onset_and_the_norms_are_the_clean_parts(tmp_path):
    """Issue 24 §1: the burst, step and inconsistent channels before the saturation are flagged from
    the onset and left out with it; the norm is the clean part's (the record before the onset), and
    norms.json says where each segment starts and ends."""
    clean = ranran_csv(tmp_path / "clean.csv", 2.99)
    faulty = onset_csv(tmp_path / "faulty.csv", 3.0)
    runs = {}
    for name, data in [("clean", clean), ("faulty", faulty)]:
        setup = workflow.load(write(tmp_path, DEVICE.format(data=json.dumps(str(data)), extra="")))
        fits, result = workflow.run(setup)
        workflow.write(fits, result, tmp_path / name)
        runs[name] = (setup, fits["bingham"], json.loads((tmp_path / name / "norms.json").read_text()))
    setup, fit, norms = runs["faulty"]
    kinds = {(f["channel"], f["kind"]) for f in norms["faults"]}
    assert {("xdot", "burst"), ("x", "step"), ("f", "inconsistent"), ("f", "saturated")} <= kinds, kinds
    assert all(f["left_out"] for f in norms["faults"])
    first = min(f["start_s"] for f in norms["faults"])
    assert 2.97 <= first <= 3.0
    segment = norms["segments"]["faulty"]
    assert segment["start_s"] == 0.0 and segment["stop_s"] == pytest.approx(first, abs=1e-9)
    assert segment["samples"] == setup.fit_tests[0].time.size
    assert runs["clean"][2]["segments"]["clean"]["stop_s"] == pytest.approx(int(2.99 * 3004.8) / 3004.8)
    e_clean, e_faulty = runs["clean"][1].norms["clean"].E_t, fit.norms["faulty"].E_t
    assert abs(e_faulty / e_clean - 1) < 0.01  # the clean part is (within 9 ms) the clean record
    assert norms["models"]["bingham"]["fit"]["faulty"]["E_t"] == e_faulty
