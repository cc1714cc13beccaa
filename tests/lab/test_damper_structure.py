"""The structure identification of the MR damper rig (seed 2.2.2, 9.2 step 1): damper detached for
the ground column, an actuator in its place and the force ring for the force column, 6 + 6 → 6
states, checked against the rig's own transfer functions where the measured coherence > 0.9 below
35 Hz.

What misses is a strict xfail whose reason quotes this module's run (:data:`QUOTED`, held in a band):
the ground column's ẍa3 near 35 Hz, where the torsional mode (47.8 Hz, which the accelerometers see
and no 6-state model of the frame holds) shapes ẍa3's antiresonance; with the torsion's participation
at zero every column holds.
"""

import dataclasses

import numpy as np
import pytest
from quoted_numbers import assert_holds, written

from aseismic.dissertation.chapter_9.experiment import identification_plan
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.lab.damper_structure import identify_structure, structure_errors, structure_responses
from aseismic.lab.experiment import IdentificationPlan
from aseismic.lab.records import identification_test

BAND = (0.5, 35.0)


@pytest.fixture(scope="module")
def rig():
    return notre_dame_damper()


@pytest.fixture(scope="module")
def found(rig):
    return identify_structure(rig, identification_plan())


@pytest.fixture(scope="module")
def errors(found, rig):
    return structure_errors(found, rig, BAND)


def test_six_states_from_six_plus_six_with_the_printed_modes(found):
    assert found.full.nstates == 12 and found.reduced.nstates == 6
    assert list(found.measured) == ["xg_dd", "f"]
    frequencies = [mode["frequency_hz"] for mode in found.modes()]
    assert frequencies == pytest.approx([5.88, 17.5, 28.3], rel=0.005)


def test_force_column_within_1_db_and_10_degrees_below_35_hz(errors):
    for output, error in errors["f"].items():
        assert error["lines"] > 300, output
        assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0, (output, error)


def test_ground_column_x_d_a1_and_a2_within_1_db_and_10_degrees_below_35_hz(errors):
    for output in ("x_p", "a1", "a2"):
        error = errors["xg_dd"][output]
        assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0, (output, error)


QUOTED = {("a3", "max_magnitude_db"): 6.30, ("a3", "at_hz"): 35.0}
"""What the strict xfail's reason quotes: the ground column's ẍa3 error and where it is largest."""


@pytest.mark.parametrize("key", list(QUOTED), ids=[" ".join(key) for key in QUOTED])
def test_quoted_numbers_hold_their_measured_values(errors, key):
    output, quantity = key
    assert_holds(errors["xg_dd"][output][quantity], QUOTED[key], key)


@pytest.mark.xfail(strict=True, reason=(
    f"ground column ẍa3 {written(QUOTED['a3', 'max_magnitude_db'])} dB at {written(QUOTED['a3', 'at_hz'])} Hz: "
    "the torsional mode (47.8 Hz) deepens ẍa3's antiresonance there, which a 6-state model of the three lateral "
    "modes cannot hold (with the torsion's participation at zero every column holds: the test below)"))
def test_ground_column_a3_within_1_db_and_10_degrees_below_35_hz(errors):
    error = errors["xg_dd"]["a3"]
    assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0


def test_without_the_torsional_mode_every_column_holds(rig):
    torsion = dataclasses.replace(rig.rig.torsion, participation=0.0)
    plain = dataclasses.replace(rig, rig=dataclasses.replace(rig.rig, torsion=torsion))
    for column in structure_errors(identify_structure(plain, identification_plan()), plain, BAND).values():
        for output, error in column.items():
            assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0, (output, error)


def test_force_column_is_the_bare_frame_under_a_floor_force(rig):
    frequency = np.array([0.3, 10.0])
    response = structure_responses(rig, ["x_p"], frequency)["f"][0]
    static = rig.rig.plant(attached=False, table_locked=True, floor_force=True)
    compliance = -np.linalg.solve(np.asarray(static.A), np.asarray(static.B)[:, -1])[0]
    volts = rig.rig.sensors["x_p"].gain / rig.rig.sensors["f"].gain
    assert abs(response[0]) == pytest.approx(compliance * volts, rel=0.01)  # 0.3 Hz: near static


def test_ground_test_with_the_actuator_detached_has_no_force(rig):
    record = identification_test(rig.rig, "xg_dd", rms=1.0, band=(0.0, 50.0), duration=8.0, fs=256.0, seed=2,
                                 attached=False)
    assert float(np.std(record["f"])) < 10 * rig.rig.sensors["f"].noise * rig.rig.sensors["f"].gain


def test_bad_inputs_name_their_fields(rig):
    with pytest.raises(InputError) as caught:
        IdentificationPlan(force_column=True)
    assert caught.value.field == "identification.csi"
    with pytest.raises(InputError) as caught:
        identify_structure(rig, IdentificationPlan())
    assert caught.value.field == "identification"
    with pytest.raises(InputError) as caught:
        identification_test(rig.rig, "u", rms=0.01, band=(0.0, 50.0), duration=8.0, fs=256.0, seed=0, attached=False)
    assert caught.value.field == "attached"
    with pytest.raises(InputError) as caught:
        structure_responses(rig, ["x9"], [1.0])
    assert caught.value.field == "outputs"
