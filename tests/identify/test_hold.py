"""An input's hold in the identification (issue 26): what a zero-order hold does to an H1
estimate, how ``hold="auto"`` decides it, and the inputs it refuses."""

import dataclasses

import control as ct
import numpy as np
import pytest
import scipy.signal

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.identify import CsiOption, identify_linear
from aseismic.identify.linear import HOLD_EVIDENCE, _choose_holds
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer
from aseismic.measure.transfer import FrequencyResponse, hold_factor, without_hold

FS = 1000.0


@pytest.fixture(scope="module")
def plant():
    return csi_bracing_plant(three_story_mr_benchmark())


def test_hold_factor_is_the_zero_order_hold_equivalent(plant):
    """Below 60 Hz at 1 kHz the ZOH equivalent's response is the continuous one times the factor,
    to the images' share: |G(f + k fs)| / |G(f)| for this column falls as 1/k^2 from 1e-3."""
    column = plant[["a3"], "u"]
    a_d, b_d, c_d, d_d, _ = scipy.signal.cont2discrete((column.A, column.B, column.C, column.D), 1 / FS, "zoh")
    f = np.linspace(0.5, 60.0, 120)
    z = np.exp(2j * np.pi * f / FS)
    discrete = np.array([(c_d @ np.linalg.solve(zk * np.eye(a_d.shape[0]) - a_d, b_d) + d_d)[0, 0] for zk in z])
    continuous = ct.frequency_response(column, 2 * np.pi * f).complex.reshape(-1)
    ratio = discrete / (continuous * hold_factor(f, FS))
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) < 0.02
    assert np.max(np.abs(np.angle(ratio, deg=True))) < 0.1
    # and the factor itself: half a sample of delay, the sinc's droop
    assert np.angle(hold_factor([60.0], FS), deg=True)[0] == pytest.approx(-10.8)
    assert abs(hold_factor([60.0], FS)[0]) == pytest.approx(np.sinc(0.06))


def test_a_held_test_reads_the_plant_times_the_hold(plant):
    test = shake_table_test(plant, "u", ["x1", "a1", "f"], 300.0, FS, 1e-3, (0.5, 100.0), seed=3, hold="zoh")
    measured = estimate_transfer(test, ["x1", "a1", "f"], averages=20)
    assert measured.fs == FS
    f = measured.frequency
    lines = (f > 1.0) & (f < 60.0) & np.all(measured.coherence > 0.999, axis=0)
    true = ct.frequency_response(plant[["x1", "a1", "f"], "u"], 2 * np.pi * f[lines]).complex[:, 0, :]
    phase = np.angle(measured.response[:, lines] / true, deg=True)
    hold = np.angle(hold_factor(f[lines], FS), deg=True)
    assert lines.sum() > 100
    assert np.max(np.abs(phase - hold)) < 1.0  # 1 % noise, coherence above 0.999: 20 averages of < 0.3°
    assert np.max(np.abs(hold)) > 4.0  # the hold alone at the top of these lines: four times that tolerance
    clean = without_hold(measured, "zoh")
    assert np.max(np.abs(np.angle(clean.response[:, lines] / true, deg=True))) < 1.0


@pytest.fixture(scope="module")
def tests_of_both_kinds(plant):
    outputs = ["x1", "a1", "a2", "a3", "f"]
    made = {}
    for hold in ("zoh", "none"):
        tests = [shake_table_test(plant, excited, outputs, 300.0, FS, rms, (0.5, 100.0), seed=seed, hold=hold,
                                  oversample=1)
                 for excited, rms, seed in (("xg_dd", 1.0, 5), ("u", 1e-3, 6))]
        made[hold] = [estimate_transfer(dataclasses.replace(test, calibration={}), outputs, averages=20)
                      for test in tests]  # records that do not say their hold: the data decide
        made[f"{hold}-stated"] = [estimate_transfer(test, outputs, averages=20) for test in tests]
    return made


@pytest.mark.parametrize("hold", ["zoh", "none"])
def test_auto_finds_the_hold_the_tests_were_made_with(plant, tests_of_both_kinds, hold):
    n = plant.nstates
    found = identify_linear(tests_of_both_kinds[hold], {"xg_dd": n, "u": n}, n, band=(1.0, 60.0),
                            csi=CsiOption("f", ("u",)))
    assert found.holds == {"xg_dd": hold, "u": hold}
    for response in found.measured.values():  # the estimates the model was fitted to: the hold out
        original = next(r for r in tests_of_both_kinds[hold] if r.input == response.input)
        expected = without_hold(original, hold).response
        np.testing.assert_array_equal(response.response, expected)


@pytest.mark.parametrize("hold", ["zoh", "none"])
def test_a_record_that_states_its_hold_is_taken_at_its_word(plant, tests_of_both_kinds, hold):
    """The test bed's records say how their input was recorded (the lab's say "none": sampled like
    the outputs); ``"auto"`` takes that instead of the data's decision, and a stated hold counts."""
    stated = tests_of_both_kinds[f"{hold}-stated"]
    assert all(response.hold == hold for response in stated)
    assert all(response.hold is None for response in tests_of_both_kinds[hold])
    n = plant.nstates
    found = identify_linear(stated, {"xg_dd": n, "u": n}, n, band=(1.0, 60.0), csi=CsiOption("f", ("u",)))
    assert found.holds == {"xg_dd": hold, "u": hold}
    given = identify_linear(stated, {"xg_dd": n, "u": n}, n, band=(1.0, 60.0), csi=CsiOption("f", ("u",)),
                            hold="none")  # what the caller says wins over the record
    assert given.holds == {"xg_dd": "none", "u": "none"}


def test_a_record_with_an_unknown_hold_is_refused(plant):
    test = shake_table_test(plant, "u", ["f"], 10.0, FS, 1e-3, (0.5, 100.0), seed=1, hold="zoh")
    with pytest.raises(InputError) as caught:
        estimate_transfer(dataclasses.replace(test, calibration={"u": {"hold": "foh"}}), ["f"], averages=4)
    assert caught.value.field == "tests.u-test.u.hold"


def _candidates(errors: dict) -> dict:
    """Column fits reduced to their errors, as _choose_holds reads them."""
    return {name: {hold: (None, None, value) for hold, value in by_hold.items()} for name, by_hold in errors.items()}


def test_a_column_the_data_cannot_decide_takes_the_deciding_columns_hold():
    decisive, vague = 1.0 / (1.5 * HOLD_EVIDENCE), 0.97
    auto = {"xg_dd": "auto", "u": "auto"}
    assert _choose_holds(auto, _candidates({"xg_dd": {"none": 1.0, "zoh": vague},
                                            "u": {"none": 1.0, "zoh": decisive}})) == {"xg_dd": "zoh", "u": "zoh"}
    assert _choose_holds(auto, _candidates({"xg_dd": {"none": 1.0, "zoh": vague},
                                            "u": {"none": decisive, "zoh": 1.0}})) == {"xg_dd": "none", "u": "none"}
    # nothing decides: none; a hold given for one input counts as known for the undecided
    both_vague = _candidates({"xg_dd": {"none": 1.0, "zoh": vague}, "u": {"none": 1.0, "zoh": 1.0 / vague}})
    assert _choose_holds(auto, both_vague) == {"xg_dd": "none", "u": "none"}
    given = _candidates({"xg_dd": {"none": 1.0, "zoh": vague}, "u": {"zoh": 1.0}})
    assert _choose_holds({"xg_dd": "auto", "u": "zoh"}, given) == {"xg_dd": "zoh", "u": "zoh"}
    # a response without a sample rate has one candidate and stays as it is
    assert _choose_holds(auto, _candidates({"xg_dd": {"none": 1.0}, "u": {"none": 1.0, "zoh": decisive}})) == {
        "xg_dd": "none", "u": "zoh"}


@pytest.mark.parametrize("hold, field", [("sample-and-hold", "hold"), ({"u": "foh"}, "hold.u"),
                                         ({"w": "zoh"}, "hold"), ({"u": "zoh"}, "hold.u")])
def test_bad_holds_name_their_field(tests_of_both_kinds, plant, hold, field):
    measured = tests_of_both_kinds["zoh"]
    if field == "hold.u" and hold == {"u": "zoh"}:  # an exact response has no sample rate to hold at
        measured = [dataclasses.replace(r, fs=None) for r in measured]
    n = plant.nstates
    with pytest.raises(InputError) as caught:
        identify_linear(measured, {"xg_dd": n, "u": n}, n, band=(1.0, 60.0), hold=hold)
    assert caught.value.field == field


def test_without_hold_and_the_test_bed_refuse_unknown_holds(plant):
    response = FrequencyResponse("u", ("f",), np.array([1.0]), np.ones((1, 1)), np.ones((1, 1)))
    with pytest.raises(InputError) as caught:
        without_hold(response, "zoh")
    assert caught.value.field == "hold"
    with pytest.raises(InputError) as caught:
        shake_table_test(plant, "u", ["f"], 10.0, FS, 1e-3, (0.5, 100.0), seed=1, hold="foh")
    assert caught.value.field == "hold"
