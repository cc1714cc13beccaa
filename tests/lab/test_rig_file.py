"""Rigs as TOML files (issue 25 §3): every preset written out and read back equal, an experiment's
config naming a rig file, and bad files refused naming the key."""

import ast
import re

import numpy as np
import pytest
from test_rig import shear_building_rig

from aseismic.cli import main
from aseismic.errors import InputError
from aseismic.lab.presets import preset, with_parameters
from aseismic.lab.rig_file import read_rig, write_rig
from aseismic.workflows import experiment


def five_floor_rig():
    return shear_building_rig([5e5, 4e5, 3e5, 2e5, 1e5], 80.0)[0]

EXAMPLE = """[rig]
{rig}
[[design]]
name = "A"
weights = {{ a3 = 1.0 }}
control_weight = 1e6
"""
RIG_PRESETS = ("nceer-tendon", "notre-dame-amd", "notre-dame-bracing")  # the registered rigs that are not damper rigs


@pytest.mark.parametrize("name", RIG_PRESETS)
def test_every_preset_is_written_and_read_back_equal(tmp_path, name):
    rig = preset(name)
    back = read_rig(write_rig(tmp_path / "rig.toml", rig))
    assert back == rig
    np.testing.assert_array_equal(back.plant().A, rig.plant().A)


def test_a_five_floor_rig_is_written_and_read_back_equal(tmp_path):
    rig = five_floor_rig()
    text = write_rig(tmp_path / "rig.toml", rig).read_text()
    assert "[sensors.a5]" in text and "masses = [80.0, 80.0, 80.0, 80.0, 80.0]" in text
    back = read_rig(tmp_path / "rig.toml")
    assert back == rig and back.floors == 5
    np.testing.assert_array_equal(back.plant().A, rig.plant().A)


def test_a_changed_rig_is_written_as_changed(tmp_path):
    rig = with_parameters(preset("notre-dame-bracing"), {"table.mass": 300.0, "sensors.a1.span": 10.0})
    back = read_rig(write_rig(tmp_path / "rig.toml", rig))
    assert back.table.mass == 300.0 and back.sensors["a1"].gain == 1.0


@pytest.mark.parametrize("old, new, field", [
    ("mass = 150.0", "mas = 150.0", "rig.table.mas"),
    ("mass = 150.0", 'mass = "heavy"', "rig.table.mass"),
    ("mass = 150.0", "mass = -150.0", "rig.table.mass"),
    ("[sensors.a1]\nspan = 20.0", "[sensors.a1]\nspan = 0.0", "rig.sensors.a1.span"),
    ("masses = [", "masses = [1.0, ", "rig.frame.frequencies_hz"),
    ("[torsion]", "[torsionn]", "rig.torsionn"),
    ("[actuator]", "[[actuator]]", "rig.actuator"),  # one actuator per rig
    ("sensor_shape = [0.03, 0.06, 0.1]", "sensor_shape = [0.03, 0.06]", "rig.torsion.sensor_shape"),
])
def test_a_bad_rig_file_names_the_key(tmp_path, old, new, field):
    text = write_rig(tmp_path / "rig.toml", preset("notre-dame-bracing")).read_text()
    assert old in text
    (tmp_path / "rig.toml").write_text(text.replace(old, new, 1))
    with pytest.raises(InputError) as error:
        read_rig(tmp_path / "rig.toml")
    assert error.value.field == field and "rig.toml" in error.value.message


def test_an_experiment_runs_on_a_rig_file_and_writes_its_rig(tmp_path, capsys):
    preset = tmp_path / "preset.toml"
    preset.write_text(EXAMPLE.format(rig='preset = "notre-dame-bracing"\nparameters = { "table.mass" = 200.0 }'))
    main(["experiment", str(preset), "--write-rig", str(tmp_path / "rig.toml")])  # exits nonzero on error
    assert "rig.toml" in capsys.readouterr().err
    from_file = tmp_path / "file.toml"
    from_file.write_text(EXAMPLE.format(rig='file = "rig.toml"'))
    assert experiment.load(from_file).spec.rig == experiment.load(preset).spec.rig
    both = tmp_path / "both.toml"
    both.write_text(EXAMPLE.format(rig='file = "rig.toml"\npreset = "notre-dame-bracing"'))
    with pytest.raises(InputError) as error:
        experiment.load(both)
    assert error.value.field == "rig"


@pytest.mark.parametrize("preset_name", RIG_PRESETS)
def test_every_parameter_an_error_offers_can_be_set(preset_name):
    """The list of known parameters in with_parameters' error holds only what it can set: the
    fields of the rig's parts."""
    rig = preset(preset_name)
    with pytest.raises(InputError) as error:
        with_parameters(rig, {"actuator.no_such_field": 1.0})
    known = re.search(r"known: (\[.*\])", str(error.value)).group(1)
    for name in ast.literal_eval(known):
        part, _, key = name.partition(".")
        current = getattr(getattr(rig, part), key)
        assert with_parameters(rig, {name: list(current) if isinstance(current, tuple) else current}) == rig
