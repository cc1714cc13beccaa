"""Seed Table 4.1 on the virtual laboratory: the whole chapter 4 procedure once, and the
acceptance of issue 9 checked on it.

Where we stand (documented in the README and the closing note): the uncontrolled row (ẍa3
calibrated), the identified model (but one line of the ground column's ẍa2), the CSI zeros, the
analytical loop gain, the stability on the rig and the controlled ẍa1–ẍa3 reductions hold.
Predictions that miss are strict xfails whose reasons quote this module's own run (:data:`QUOTED`,
held in a band by ``test_quoted_numbers_hold_their_measured_values``): the zeroed-control force
and the zeroed ẍa2/ẍa3 reductions (the rig's attached first mode is damped by the printed actuator
ratios (likely cause), so the response spreads over the higher modes and the bracing carries about
half the inertial base shear instead of nearly all of it); the controlled force cannot reach 167 N
among designs that meet the −5 dB rule (it falls below the zeroed force as authority grows), and at
the rule's limit the experimental loop gain is just over −5 dB above 50 Hz.
"""

import json

import numpy as np
import pytest
from c_export_harness import build, run_c
from quoted_numbers import assert_holds, written

from aseismic.dissertation.chapter_4 import experiment as chapter_4
from aseismic.dissertation.chapter_4 import table_4_1
from aseismic.dissertation.registry import reproducible
from aseismic.linear_systems import modal_properties

POINTS = 10.0


STEPS_TOLD = []


@pytest.fixture(scope="module")
def experiment():
    from aseismic.lab.experiment import run_experiment

    return run_experiment(chapter_4.spec(), STEPS_TOLD.append)


def test_progress_is_told_every_counted_step(experiment):
    from aseismic.lab.experiment import progress_steps

    assert len(STEPS_TOLD) == progress_steps(chapter_4.spec())


@pytest.fixture(scope="module")
def result(experiment):
    return table_4_1.study_result(experiment, "table-4.1")


def row(result, label):
    return next(r for r in result.tables[0].rows if r.label == label)


def column(name):
    return table_4_1.CHANNELS.index(name)


def test_table_layout_is_the_seeds(result):
    table = result.tables[0].to_json()
    assert table["table"] == "4.1"
    assert table["columns"] == ["x_p (cm)", "ẍa1 (cm/s²)", "ẍa2 (cm/s²)", "ẍa3 (cm/s²)", "f (N)"]
    labels = [r["label"] for r in table["rows"]]
    assert labels[:2] == ["Uncontrolled", "Zeroed-Control"] and "Controlled" in labels
    assert all(len(r["values"]) == 5 and len(r["seed"]) == 5 for r in table["rows"])
    json.dumps(result.data)  # the checks are JSON-ready


def test_uncontrolled_accelerations_within_10_percent(result):
    uncontrolled = row(result, "Uncontrolled")
    for k, name in enumerate(("a1", "a2", "a3"), start=1):
        assert uncontrolled.tolerances()[k] == 10.0
        assert uncontrolled.values[k] == pytest.approx(uncontrolled.seed[k], rel=0.10), name
    assert uncontrolled.values[column("a3")] == pytest.approx(232.0, rel=1e-3)  # calibrated


def test_calibrations_are_stated_and_reached(result):
    calibrations = {c["parameter"]: c for c in result.data["calibrations"]}
    assert set(calibrations) == {"actuator.position_feedback", "table.bandwidth_hz"}
    for found in calibrations.values():
        assert found["achieved"] == pytest.approx(found["printed"], rel=1e-6)
    sources = result.data["rig_sources"]
    assert all(sources[key].startswith("calibrated") for key in calibrations)


def fit_errors(result):
    return result.data["identified"]["errors_coherence_above_0.9_below_50_hz"]


def test_identified_model_within_1_db_and_10_degrees_of_the_rigs_measured_frfs(result):
    """Where coherence > 0.9 below 50 Hz, every one of the ten transfer functions but the ground
    column's ẍa2 (below)."""
    for column, errors in fit_errors(result).items():
        for output, error in errors.items():
            if (column, output) != ("xg_dd", "a2"):
                assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0, (column, output)


def test_identified_modes_are_the_rigs(result, experiment):
    """Against the rig's own modes (bracing attached, table held: the system the tests identify):
    frequencies within 0.5 %, damping within 15 %."""
    truth_f, truth_z = modal_properties(experiment.rig.plant(attached=True, table_locked=True))
    modes = result.data["identified"]["modes"]
    for f, z in zip(truth_f, truth_z):
        nearest = min(modes, key=lambda mode: abs(mode["frequency_hz"] / f - 1))
        assert abs(nearest["frequency_hz"] / f - 1) < 0.005 and abs(nearest["damping_ratio"] / z - 1) < 0.15, f
    assert result.data["identified"]["states"] == 14


def nearest_mode(result, peak):
    return min(abs(mode["frequency_hz"] / peak - 1) for mode in result.data["identified"]["modes"])


def identified_mode(result, peak):
    return min(result.data["identified"]["modes"], key=lambda mode: abs(mode["frequency_hz"] / peak - 1))


def experimental_loop_gain_above(experiment, hz):
    """The rig's largest experimental loop gain (dB) above ``hz``."""
    test = experiment.designs[0].experimental
    return float(np.max(test.experimental.magnitude_db[test.frequency_hz > hz]))


def measured(result, experiment, label, quantity):
    """``quantity`` of Table 4.1's row ``label`` (a channel, or ``ẍaN %`` of its reduction row), or of
    the identified ``mode N`` (``Hz``, ``damping %``), or of the rig's experimental ``loop gain``."""
    if label.startswith("mode"):
        mode = identified_mode(result, {"mode 1": 8.28, "mode 2": 24.9}[label])
        return mode["frequency_hz"] if quantity == "Hz" else 100.0 * mode["damping_ratio"]
    if label == "fit xg_dd a2":
        return fit_errors(result)["xg_dd"]["a2"]["max_magnitude_db"]
    if label == "loop gain":
        if quantity == "dB above 50 Hz":
            return experimental_loop_gain_above(experiment, 50.0)
        return result.data["designs"]["Controlled"]["loop_gain"]["experimental_last_above_minus_5_db_hz"]
    if quantity.endswith(" %"):
        return row(result, f"{label} (% reduction)").values[column(f"a{quantity.split()[0][-1]}")]
    return row(result, label).values[column(quantity)]


QUOTED = {
    ("mode 2", "Hz"): 24.34, ("mode 1", "damping %"): 4.50, ("fit xg_dd a2", "dB"): 1.15,
    ("loop gain", "dB above 50 Hz"): -4.96, ("loop gain", "last above -5 dB (Hz)"): 50.25,
    ("Zeroed-Control", "f"): 159.0, ("Zeroed-Control", "ẍa2 %"): 45.0, ("Zeroed-Control", "ẍa3 %"): 45.0,
}
"""What the strict xfails' reasons quote, measured on this module's run, held by
:mod:`quoted_numbers`'s bands."""


def q(label, quantity):
    """A quoted number as a reason writes it."""
    return written(QUOTED[label, quantity])


@pytest.mark.parametrize("key", list(QUOTED), ids=[" ".join(key) for key in QUOTED])
def test_quoted_numbers_hold_their_measured_values(result, experiment, key):
    assert_holds(measured(result, experiment, *key), QUOTED[key], key)


@pytest.mark.xfail(strict=True, reason=(
    f"the ground column's ẍa2 misses by {q('fit xg_dd a2', 'dB')} dB on one line just above the torsional mode, "
    "where ẍa2's antiresonance leaves the estimate at the coherence threshold (docs/laboratory.md section 5)"))
def test_identified_ground_to_a2_within_1_db_and_10_degrees(result):
    error = fit_errors(result)["xg_dd"]["a2"]
    assert error["max_magnitude_db"] <= 1.0 and error["max_phase_deg"] <= 10.0


def test_identified_modes_within_2_percent_of_the_first_and_third_attached_peaks(result):
    assert nearest_mode(result, 8.28) <= 0.02 and nearest_mode(result, 41.5) <= 0.02


@pytest.mark.xfail(strict=True, reason=(
    f"the rig's second attached mode is at {q('mode 2', 'Hz')} Hz, a prediction of the assumed mode shapes (the "
    "chapter 8 model's); the identification finds it"))
def test_identified_second_mode_within_2_percent_of_24_9_hz(result):
    assert nearest_mode(result, 24.9) <= 0.02


def test_csi_zeros_of_u_to_f_are_the_bare_structures_poles(result):
    zeros = result.data["identified"]["force_zeros_hz"]
    for pole in (5.7, 17.3, 28.3):
        assert min(abs(z / pole - 1) for z in zeros) <= 0.005, pole


def test_loop_gains_agree_and_the_analytical_rolls_off(result):
    design = result.data["designs"]["Controlled"]
    assert design["passed_rule"]
    agreement = design["loop_gain"]
    assert agreement["max_difference_db_below_40_hz_coherent"] <= 2.0
    assert agreement["analytical_last_above_minus_5_db_hz"] <= 50.0


@pytest.mark.xfail(strict=True, reason=(
    "the authority is capped at the rule's limit (analytical -5.00 dB at 50 Hz); on the rig the loop gain reaches "
    f"{q('loop gain', 'dB above 50 Hz')} dB above 50 Hz, last above -5 dB at "
    f"{q('loop gain', 'last above -5 dB (Hz)')} Hz"))
def test_experimental_loop_gain_rolls_off(result):
    assert result.data["designs"]["Controlled"]["loop_gain"]["experimental_last_above_minus_5_db_hz"] <= 50.0


def test_controller_is_stable_on_the_rig(result, experiment):
    design = result.data["designs"]["Controlled"]
    assert design["rig_closed_loop_spectral_radius"] < 1.0
    assert design["events"] == []
    run = experiment.designs[0].run
    half = len(run.u) // 2
    assert np.std(run.u[half:]) < 1.5 * np.std(run.u[:half])  # bounded, not growing


def test_controlled_reductions_of_a1_a2_and_x_p(result):
    controlled = row(result, "Controlled (% reduction)")
    for name in ("a1", "a2"):
        k = column(name)
        assert abs(controlled.values[k] - controlled.seed[k]) <= POINTS, name
        assert controlled.points()[k] == POINTS and controlled.tolerances()[k] is None  # points, not percent
    assert controlled.values[column("x_p")] > 90.0


def test_controlled_force_below_the_zeroed_force(result):
    assert row(result, "Controlled").values[column("f")] < row(result, "Zeroed-Control").values[column("f")]


def test_zeroed_a1_reduction_within_10_points(result):
    zeroed = row(result, "Zeroed-Control (% reduction)")
    assert abs(zeroed.values[column("a1")] - zeroed.seed[column("a1")]) <= POINTS


@pytest.mark.xfail(strict=True, reason=(
    f"predicted zeroed force {q('Zeroed-Control', 'f')} N against 297 N: the attached first mode is "
    f"{q('mode 1', 'damping %')} % damped by the printed actuator ratios, so the bracing carries about half the "
    "inertial base shear"))
def test_zeroed_force_within_30_percent(result):
    zeroed = row(result, "Zeroed-Control")
    assert zeroed.values[column("f")] == pytest.approx(297.0, rel=0.30)


@pytest.mark.xfail(strict=True, reason=(
    f"zeroed ẍa2/ẍa3 reductions {q('Zeroed-Control', 'ẍa2 %')}/{q('Zeroed-Control', 'ẍa3 %')} % against 23/27 %: "
    "the same cause as the force"))
def test_zeroed_a2_a3_reductions_within_10_points(result):
    zeroed = row(result, "Zeroed-Control (% reduction)")
    for name in ("a2", "a3"):
        assert abs(zeroed.values[column(name)] - zeroed.seed[column(name)]) <= POINTS, name


@pytest.mark.xfail(strict=True, reason=(
    "no design meeting the -5 dB rule reaches 167 N: the rms force falls below the zeroed force "
    f"({q('Zeroed-Control', 'f')} N) as authority grows; the rule's limit is used"))
def test_controlled_force_calibrated_to_167_n(result):
    assert row(result, "Controlled").values[column("f")] == pytest.approx(167.0, rel=0.05)


def test_controlled_a3_reduction_within_10_points(result):
    controlled = row(result, "Controlled (% reduction)")
    assert abs(controlled.values[column("a3")] - controlled.seed[column("a3")]) <= POINTS


def test_c_export_matches_the_python_runtime_on_the_rigs_records(experiment, tmp_path):
    """The chapter 4 controller exported to C, fed 10 s of what its A/D converters read on the rig."""
    digital = experiment.designs[0].digital
    run = experiment.designs[0].run
    samples = int(10.0 * run.fs)
    volts = {name: run.measured[name][:samples] * experiment.rig.sensors[name].gain for name in digital.inputs}
    python = digital.run(volts)
    commands, tail, _ = run_c(build(digital, "bracing", tmp_path, "double"), digital, volts)
    reference = python.commands["u"]
    assert np.max(np.abs(commands[:, 0] - reference)) <= 1e-9 * np.max(np.abs(reference))
    assert tail[0] == -1


def test_reproduce_lists_table_4_1():
    assert reproducible("table-4.1").module == "chapter_4.table_4_1"
