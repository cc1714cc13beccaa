"""Seed Tables 6.2 and 6.3 on the virtual laboratory: the chapter 6 procedure once (shared with
``reproduce``'s cache), and the acceptance of issue 10's chapter 6 part checked on it.

What holds: the uncontrolled rows (ẍa3 calibrated; ẍa1, ẍa2, ẍam predicted), the 24 → 14 state
model and its modes, B's authority, both loop-gain rules for B, stability on the rig. What misses is
a strict xfail with its cause:

- controller A cannot reach its rms command (0.057 V) within the −5 dB rule above 35 Hz: the
  identified model's torsional mode (47.8 Hz: the accelerometers see it, the command cannot move it)
  makes A's observer resonate there, a narrow loop-gain peak at −5 dB while the rest above 35 Hz is
  below −14 dB; A runs at the rule's limit (0.036 V), so B's effort is not half of A's;
- the rms reductions (Table 6.2) and the earthquake peak reductions of ẍa3 (Table 6.3) fall short:
  the chapter 4 table's interaction damps the uncontrolled first mode to about 1.2 % as seen from the
  table's command, where the seed's 80 % reductions need the frame's own 0.3 % (with a table that
  follows its command, 300 Hz, B gives 83/80/81 % against 73/77/80 %: docs/laboratory.md).
"""

import json

import numpy as np
import pytest

from aseismic.dissertation.chapter_6 import experiment as chapter_6_experiment
from aseismic.dissertation.chapter_6 import tables as chapter_6
from aseismic.dissertation.registry import reproducible
from aseismic.linear_systems import modal_properties

RMS_POINTS, PEAK_POINTS = 10.0, 12.0


@pytest.fixture(scope="module")
def experiment():
    return chapter_6_experiment.result()


@pytest.fixture(scope="module")
def result(experiment):
    return chapter_6.study_result(experiment, "chapter-6")


def table(result, number):
    return next(t for t in result.tables if t.name == number)


def row(result, number, label):
    return next(r for r in table(result, number).rows if r.label == label)


def column(name):
    return chapter_6.CHANNELS.index(name)


def test_tables_have_the_seeds_layout(result):
    for number in ("6.2", "6.3"):
        found = table(result, number).to_json()
        assert found["columns"] == ["ẍa1 (in/s²)", "ẍa2 (in/s²)", "ẍa3 (in/s²)", "x_a (in)", "ẍam (in/s²)", "u (V)"]
        assert [r["label"] for r in found["rows"]] == ["Uncontrolled", "Controller A", "Controller A (% reduction)",
                                                      "Controller B", "Controller B (% reduction)"]
    json.dumps(result.data)


def test_registered_for_reproduce_and_sharing_one_experiment(experiment):
    for name in ("table-6.2", "table-6.3", "chapter-6"):
        assert reproducible(name).module == "chapter_6.tables"
    one = reproducible("table-6.3").run(reproducible("table-6.3").options())
    assert [t.name for t in one.tables] == ["6.3"]
    assert chapter_6_experiment.result() is experiment  # computed once within a process


def test_uncontrolled_broadband_row_predicted_within_10_percent(result):
    uncontrolled = row(result, "6.2", "Uncontrolled")
    assert uncontrolled.values[column("a3")] == pytest.approx(76.0, rel=1e-3)  # calibrated: the level
    for name in ("a1", "a2", "a_m"):
        assert uncontrolled.values[column(name)] == pytest.approx(uncontrolled.seed[column(name)], rel=0.10), name


def test_uncontrolled_earthquake_peaks_within_20_percent_of_the_printed_row(result):
    uncontrolled = row(result, "6.3", "Uncontrolled")
    assert uncontrolled.values[column("a3")] == pytest.approx(274.0, rel=0.01)  # calibrated to the implied peak
    for name in ("a1", "a2"):
        assert uncontrolled.values[column(name)] == pytest.approx(uncontrolled.seed[column(name)], rel=0.20), name


def test_identified_model_24_states_reduced_to_14_with_the_rigs_modes(result, experiment):
    identified = result.data["identified"]
    assert identified["full_states"] == 24 and identified["states"] == 14
    truth_f, truth_z = modal_properties(experiment.rig.plant(attached=True, table_locked=True))
    for f, z in zip(truth_f, truth_z):
        if z > 0.05:  # the actuator's heavily damped poles are not modes to compare
            continue
        nearest = min(identified["modes"], key=lambda mode: abs(mode["frequency_hz"] / f - 1))
        assert abs(nearest["frequency_hz"] / f - 1) < 0.005, f
        assert abs(nearest["damping_ratio"] / z - 1) < 0.35, (f, nearest["damping_ratio"], z)


def test_controller_b_calibrated_to_its_rms_command_and_rolled_off(result):
    b = row(result, "6.2", "Controller B")
    assert b.values[column("u")] == pytest.approx(0.055, rel=0.05)
    design = result.data["designs"]["Controller B"]
    assert design["passed_rule"]
    assert design["loop_gain"]["analytical_last_above_minus_5_db_hz"] <= 35.0
    assert design["loop_gain"]["experimental_last_above_minus_5_db_hz"] <= 35.0
    assert design["loop_gain"]["max_difference_db_below_35_hz_coherent"] <= 2.0


def test_both_controllers_are_stable_on_the_rig_and_meet_the_analytical_rule(result):
    for name in chapter_6.DESIGNS:
        design = result.data["designs"][name]
        assert design["passed_rule"] and design["rig_closed_loop_spectral_radius"] < 1.0, name
        assert design["events"] == [], name


def test_both_controllers_reduce_every_floor(result):
    for number in ("6.2", "6.3"):
        for name in chapter_6.DESIGNS:
            reductions = row(result, number, f"{name} (% reduction)").values[:3]
            assert all(value > 10.0 for value in reductions), (number, name, reductions)


@pytest.mark.xfail(strict=True, reason="A runs at the rule's limit (0.036 V): its observer resonates at the "
                                       "identified torsional mode, 47.8 Hz, a narrow loop-gain peak at -5 dB (with "
                                       "the assumed participation 0.3 kg^½; at 0.17 A reaches 0.056 V: "
                                       "docs/laboratory.md section 9)")
def test_controller_a_calibrated_to_its_rms_command(result):
    assert row(result, "6.2", "Controller A").values[column("u")] == pytest.approx(0.057, rel=0.05)


@pytest.mark.xfail(strict=True, reason="with A capped by the rule, B's rms ẍam is 86 % of A's (seed 50 %) at 1.5× A's "
                                       "stroke")
def test_b_needs_half_the_actuator_acceleration_at_about_the_same_stroke(result):
    ratios = result.data["b_over_a"]
    assert 0.35 <= ratios["rms_a_m"] <= 0.65 and abs(ratios["rms_x_a"] - 1.0) <= 0.20


@pytest.mark.xfail(strict=True, reason="the chapter 4 table's interaction damps the uncontrolled first mode (about "
                                       "1.2 % seen from the table's command against the frame's 0.3 %): reductions "
                                       "52/47/47 % (A) and 59/57/56 % (B) against 77/80/83 and 73/77/80")
def test_rms_reductions_within_10_points(result):
    for name in chapter_6.DESIGNS:
        reductions = row(result, "6.2", f"{name} (% reduction)")
        for k in range(3):
            assert abs(reductions.values[k] - reductions.seed[k]) <= RMS_POINTS, (name, k)


@pytest.mark.xfail(strict=True, reason="the same cause as the rms reductions, and A's authority: peak ẍa3 reduced "
                                       "14 % (A) and 29 % (B) against 65.0 and 55.2")
def test_earthquake_peak_a3_reductions_within_12_points(result):
    for name in chapter_6.DESIGNS:
        reductions = row(result, "6.3", f"{name} (% reduction)")
        assert abs(reductions.values[2] - reductions.seed[2]) <= PEAK_POINTS, name


def test_earthquake_runs_start_from_rest(experiment):
    for run in experiment.earthquake.values():
        assert np.max(np.abs(run.truth["x3"][:10])) < 1e-3 * run.peak["x3"]
