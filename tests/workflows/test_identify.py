"""``aseismic identify`` as a workflow: the example's schema, outputs, and errors naming keys."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.io import read_model, write_tests
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.workflows import identify as workflow

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "identify" / "identify.toml"
OUTPUTS = ["x1", "a1", "a2", "a3", "f"]


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """Shorter tests than the example's 600 s (the statistics allow it for these checks)."""
    plant = csi_bracing_plant(three_story_mr_benchmark())
    tests = [shake_table_test(plant, "xg_dd", OUTPUTS, 200.0, 256.0, 1.0, (0.0, 50.0), seed=1, name="ground"),
             shake_table_test(plant, "u", OUTPUTS, 200.0, 256.0, 1e-3, (0.0, 50.0), seed=2, name="command")]
    directory = tmp_path_factory.mktemp("identify")
    write_tests(directory / "tests.h5", tests)
    write_tests(directory / "tests.mat", tests)
    return directory


def config(data, old="", new="", name="tests.h5"):
    text = EXAMPLE.read_text().replace('"../../aseismic-out/example-identify/tests.h5"', f'"{data / name}"')
    text = text.replace("averages = 36", "averages = 12")
    assert old in text
    path = data / "run.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("name", ["tests.h5", "tests.mat"])
def test_example_config_writes_the_documented_outputs(data, tmp_path, name):
    setup = workflow.load(config(data, name=name))
    found, result = workflow.run(setup)
    paths = workflow.write(found, result, tmp_path)
    assert {p.name for p in paths} >= {"model.h5", "model.mat", "fit.json", "bode-u-f.png", "bode-xg_dd-a3.png"}
    with h5py.File(tmp_path / "model.h5") as file:
        assert file["/model/A"].shape == (7, 7) and file["/model/B"].shape == (7, 2)
        assert list(file["/model"].attrs["inputs"]) == ["xg_dd", "u"]
        assert list(file["/model"].attrs["outputs"]) == OUTPUTS
    for path in ("model.h5", "model.mat"):
        np.testing.assert_allclose(read_model(tmp_path / path).A, found.reduced.A)
    fit = json.loads((tmp_path / "fit.json").read_text())
    assert fit["reduced_order"] == 7 and fit["full_order"] == 14
    true = [5.7699, 16.378, 23.866]
    assert [m["frequency_hz"] for m in fit["modes"]] == pytest.approx(true, rel=0.005)
    assert fit["errors"]["reduced"]["u"]["f"]["lines"] > 100
    assert len(fit["csi"]["structure_modes"]) == 3
    assert fit["hold"] == {"xg_dd": "none", "u": "none"}  # analog channels through matched filters


@pytest.mark.parametrize("old, new, field", [
    ("order = 7", "order = 15", "reduction.order"),
    ("poles = { xg_dd = 7, u = 7 }", "poles = { xg_dd = 7, u = 900 }", "fit.poles.u"),
    ("poles = { xg_dd = 7, u = 7 }", "poles = { xg_dd = 7 }", "fit.poles"),
    ('inputs = ["xg_dd", "u"]', 'inputs = ["xg_dd", "u2"]', "fit.poles"),
    ('force = "f"', 'force = "f9"', "csi.force"),
    ("averages = 12", "averages = 60000", "fit.averages"),
    ("band = [0.5, 40.0]", "band = [0.5]", "fit.band"),
    ("[output]", "colour = 1\n[output]", "csi.colour"),
    ("order = 7", "order = 7\nrefit = 1", "reduction.refit"),
    ("averages = 12", 'averages = 12\nhold = "foh"', "fit.hold"),
    ("averages = 12", "averages = 12\nhold = { u = 1 }", "fit.hold.u"),
    ("averages = 12", 'averages = 12\nhold = { w = "zoh" }', "fit.hold"),
])
def test_malformed_configs_name_the_key(data, old, new, field):
    with pytest.raises(InputError) as error:
        workflow.run(workflow.load(config(data, old, new)))
    assert error.value.field == field


def test_a_missing_excited_test_is_named(data, tmp_path):
    with h5py.File(data / "tests.h5") as source, h5py.File(tmp_path / "one.h5", "w") as target:
        source.copy("tests/ground", target, "tests/ground")
    path = config(data).read_text().replace(str(data / "tests.h5"), str(tmp_path / "one.h5"))
    (tmp_path / "run.toml").write_text(path)
    with pytest.raises(InputError) as error:
        workflow.run(workflow.load(tmp_path / "run.toml"))
    assert error.value.field == "inputs" and "no test excites input 'u'" in str(error.value)


def test_refit_can_be_turned_off_for_the_plain_truncation(data):
    refitted, _ = workflow.run(workflow.load(config(data)))
    plain, _ = workflow.run(workflow.load(config(data, "order = 7", "order = 7\nrefit = false")))
    assert plain.refit is False and refitted.refit is True
    np.testing.assert_allclose(plain.reduced.A, plain.truncated.A)
    assert np.sort_complex(np.linalg.eigvals(plain.reduced.A)) == pytest.approx(
        np.sort_complex(np.linalg.eigvals(refitted.truncated.A)))


def test_faults_are_reported_in_fit_json_and_left_out(data, tmp_path):
    """A command test with a saturated a3, a dropout of f and a spike in a1: one entry each in
    fit.json, left out of the estimate (fewer averages); ``faults = "keep"`` only reports them."""
    from aseismic.io import read_tests

    tests = read_tests(data / "tests.h5")
    command = tests["command"]
    channels = {k: v.copy() for k, v in command.channels.items()}
    fs = command.fs
    top = 1.2 * np.max(channels["a3"])
    channels["a3"][int(50 * fs):int(52 * fs)] = top
    channels["a3"][channels["a3"] > top] = top
    channels["f"][int(120 * fs):int(121 * fs)] = 0.0
    channels["a1"][int(150 * fs)] = 10 * np.max(np.abs(channels["a1"]))
    from aseismic.measured import TestRecord

    write_tests(tmp_path / "faulty.h5", [tests["ground"], TestRecord("command", fs, "u", channels)])
    base = config(data).read_text().replace(str(data / "tests.h5"), str(tmp_path / "faulty.h5"))
    results = {}
    for option in ("exclude", "keep"):
        path = tmp_path / f"{option}.toml"
        path.write_text(f'faults = "{option}"\n' + base)
        found, result = workflow.run(workflow.load(path))
        workflow.write(found, result, tmp_path / option)
        results[option] = (found, json.loads((tmp_path / option / "fit.json").read_text()))
    found, fit = results["exclude"]
    assert {(f["channel"], f["kind"]) for f in fit["faults"]} == {("a3", "saturated"), ("f", "dropout"),
                                                                   ("a1", "spike")}
    assert all(f["left_out"] and f["test"] == "command" and f["message"] for f in fit["faults"])
    assert fit["averages"]["u"] < fit["averages"]["xg_dd"] == 12
    kept = results["keep"][1]
    assert not any(f["left_out"] for f in kept["faults"]) and kept["averages"]["u"] == 12
