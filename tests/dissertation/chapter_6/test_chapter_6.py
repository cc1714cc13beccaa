"""Seed Tables 6.2 and 6.3 on the virtual laboratory: the chapter 6 procedure once (shared with
``reproduce``'s cache), and the acceptance of issue 10's chapter 6 part checked on it.

What holds: the uncontrolled rows (ẍa3 calibrated; ẍa1, ẍa2, ẍam predicted), the 24 → 14 state
model and its modes, both authorities (A's at the torsional participation calibrated to it: chapter
4's rig), both loop-gain rules, stability on the rig, and A better than B in every floor's rms
reduction. What misses is a strict xfail whose reason quotes this module's own run (:data:`QUOTED`,
held in a band by ``test_quoted_numbers_hold_their_measured_values``):

- B's rms ẍam is not half of A's: both run at about the same stroke and command;
- the rms reductions (Table 6.2) and the earthquake peak reductions of ẍa3 (Table 6.3) fall short:
  the chapter 4 table's interaction damps the uncontrolled first mode as seen from the table's
  command, where the seed's 80 % reductions need the frame's own 0.3 % (with a table that follows
  its command, 300 Hz, B gives 83/80/81 % against 73/77/80 %: docs/laboratory.md).
"""

import json

import numpy as np
import pytest
from quoted_numbers import assert_holds, written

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


def measured(result, number, label, quantity):
    """``quantity`` of ``label``'s row of Table ``number``: a channel (``u``), or ``ẍaN %``, the
    row's reduction of floor N's acceleration; Table ``"B/A"`` holds B's rms over A's (``a_m``, ``x_a``)."""
    if number == "B/A":
        return result.data["b_over_a"][f"rms_{quantity}"]
    if quantity.endswith(" %"):
        return row(result, number, f"{label} (% reduction)").values[int(quantity.split()[0][-1]) - 1]
    return row(result, number, label).values[column(quantity)]


A, B = "Controller A", "Controller B"
QUOTED = {
    ("B/A", "", "a_m"): 0.863, ("B/A", "", "x_a"): 0.975,
    ("6.2", A, "ẍa1 %"): 60.6, ("6.2", A, "ẍa2 %"): 58.6, ("6.2", A, "ẍa3 %"): 57.7,
    ("6.2", B, "ẍa1 %"): 59.1, ("6.2", B, "ẍa2 %"): 57.7, ("6.2", B, "ẍa3 %"): 56.8,
    ("6.3", A, "ẍa3 %"): 30.0, ("6.3", B, "ẍa3 %"): 28.9,
}
"""What the strict xfails' reasons quote, measured on this module's run, held by
:mod:`quoted_numbers`'s bands."""


def q(number, label, quantity):
    """A quoted number as a reason writes it."""
    return written(QUOTED[number, label, quantity])


def reductions(number, label):
    return "/".join(q(number, label, f"ẍa{k} %") for k in (1, 2, 3))


@pytest.mark.parametrize("key", list(QUOTED), ids=[" ".join(key) for key in QUOTED])
def test_quoted_numbers_hold_their_measured_values(result, key):
    assert_holds(measured(result, *key), QUOTED[key], key)


def test_controller_a_calibrated_to_its_rms_command(result):
    assert row(result, "6.2", A).values[column("u")] == pytest.approx(0.057, rel=0.05)
    assert result.data["designs"][A]["passed_rule"]


def test_a_reduces_every_floors_rms_acceleration_more_than_b(result):
    """The seed's "A is moderately better than B" (L1886, Table 6.2)."""
    a, b = (row(result, "6.2", f"{name} (% reduction)").values[:3] for name in (A, B))
    assert all(x > y for x, y in zip(a, b)), (a, b)


@pytest.mark.xfail(strict=True, reason=(
    f"B's rms ẍam is {q('B/A', '', 'a_m')} of A's (seed 0.5) at {q('B/A', '', 'x_a')}× A's stroke"))
def test_b_needs_half_the_actuator_acceleration_at_about_the_same_stroke(result):
    ratios = result.data["b_over_a"]
    assert 0.35 <= ratios["rms_a_m"] <= 0.65 and abs(ratios["rms_x_a"] - 1.0) <= 0.20


@pytest.mark.xfail(strict=True, reason=(
    "the chapter 4 table's interaction damps the uncontrolled first mode as seen from the table's command: "
    f"reductions {reductions('6.2', A)} % (A) and {reductions('6.2', B)} % (B) against 77/80/83 and 73/77/80"))
def test_rms_reductions_within_10_points(result):
    for name in chapter_6.DESIGNS:
        found = row(result, "6.2", f"{name} (% reduction)")
        for k in range(3):
            assert abs(found.values[k] - found.seed[k]) <= RMS_POINTS, (name, k)


@pytest.mark.xfail(strict=True, reason=(
    f"the same cause as the rms reductions: peak ẍa3 reduced {q('6.3', A, 'ẍa3 %')} % (A) and "
    f"{q('6.3', B, 'ẍa3 %')} % (B) against 65.0 and 55.2"))
def test_earthquake_peak_a3_reductions_within_12_points(result):
    for name in chapter_6.DESIGNS:
        found = row(result, "6.3", f"{name} (% reduction)")
        assert abs(found.values[2] - found.seed[2]) <= PEAK_POINTS, name


def test_earthquake_runs_start_from_rest(experiment):
    for run in experiment.earthquake.values():
        assert np.max(np.abs(run.truth["x3"][:10])) < 1e-3 * run.peak["x3"]
