"""Seed Tables 9.3–9.7 on the virtual laboratory: the chapter 9 procedure once (broadband records of
20 s here; ``reproduce`` runs the seed's 200 s), and issue 11's acceptance checked on it.

What holds: the layout, one shared experiment, controllers A and B's peak force at 120 % El Centro
about the rest value (their one calibrated number each), the random spectrum's calibration, the
integrated model (identified structure and device, controller A) within 10 % of the rig's rms floor
responses, the passive cases' peak ẍa3, the controllers' earthquake reductions within 10 points, A
below passive-on at 120 % with less force, and passive-off with Table 7.2's damper within 25 %. What
misses is a strict xfail whose reason quotes this module's own run: each number it quotes is in
:data:`QUOTED`, which ``test_quoted_numbers_hold_their_measured_values`` keeps in a band. Two causes
carry most of it:

- the chapter 4 table (its calibrated bandwidth, as in chapter 6) under the 227 kg frame: its
  interaction damps the first mode as seen from the command, so the uncontrolled El Centro peaks are
  low;
- the rig's damper (Table 9.1 itself) at 2.25 V nearly locks floor 1 and at 0 V does less than the
  seed's: the seed's passive columns are not the Table 9.1 device on this frame (Table 7.2's damper
  at 0 V, the printed alternative, is).
"""

import dataclasses
import json

import numpy as np
import pytest
from quoted_numbers import assert_holds, written

from aseismic.devices import preset
from aseismic.dissertation.acceptance import reduction_band, unjudged_cells
from aseismic.dissertation.chapter_9 import tables as chapter_9
from aseismic.dissertation.registry import reproducible
from aseismic.excitation import el_centro
from aseismic.lab.damper_experiment import PAD, PEAK_TOLERANCE, earthquake_drive, random_drive, run_case
from aseismic.lab.damper_rig import STEP
from aseismic.lab.testbed import periodic_response
from aseismic.units import CM, G

OPTIONS = chapter_9.Options(random_duration=20.0)
PASSIVE = ("Passive-off", "Passive-on")
CONTROLLED = tuple(design.name for design in chapter_9.DESIGNS)
A, B, C, D = CONTROLLED
OFF_7_2, ON_7_2 = chapter_9.PRINTED_ALTERNATIVE
FLOORS = ("x1", "x2", "x3", "d1", "d2", "d3", "a1", "a2", "a3")


@pytest.fixture(scope="module")
def found():
    return chapter_9.experiment(OPTIONS)


@pytest.fixture(scope="module")
def result(found):
    return chapter_9.study_result(found, "chapter-9")


def stat(found, number, column, name):
    run = found.results[number][column]
    return (run.peak if number in chapter_9.EARTHQUAKES else run.rms)[name]


def drift(found, number, column):
    return max(stat(found, number, column, f"d{i}") for i in (1, 2, 3))


def floor_acceleration(found, number, column):
    return max(stat(found, number, column, f"a{i}") for i in (1, 2, 3))


def seed(number, column, name):
    return chapter_9.SEED[number][list(chapter_9.ROWS).index(name)][chapter_9.SEED_COLUMNS.index(column)]


def measured(found, number, column, quantity):
    """``quantity`` in the seed's units: a row of :data:`chapter_9.ROWS`, ``d`` the largest drift,
    ``a`` the largest floor acceleration, ``x3 %`` or ``d %`` a reduction from uncontrolled (percent)."""
    if quantity.endswith(" %"):
        return chapter_9.reduction(found, number, column, quantity.removesuffix(" %"))
    if quantity == "d":
        return drift(found, number, column) / CM
    if quantity == "a":
        return floor_acceleration(found, number, column) / CM
    return stat(found, number, column, quantity) / chapter_9.UNIT[quantity]


QUOTED = {
    ("9.3", "Uncontrolled", "x1"): 0.502, ("9.3", "Uncontrolled", "x3"): 0.975,
    ("9.3", "Uncontrolled", "a1"): 677.0, ("9.3", "Uncontrolled", "a3"): 1447.0,
    ("9.3", "Passive-off", "x3"): 0.580, ("9.3", "Passive-off", "d"): 0.277,
    ("9.3", "Passive-on", "x3"): 0.271, ("9.3", "Passive-on", "d"): 0.132, ("9.3", "Passive-on", "x1"): 0.0749,
    ("9.4", "Passive-off", "x3"): 0.336, ("9.4", "Passive-off", "d"): 0.157,
    ("9.4", "Passive-on", "x3"): 0.180, ("9.4", "Passive-on", "d"): 0.0928,
    ("9.3", ON_7_2, "x3"): 0.267,
    ("9.3", "Passive-on", "f"): 752.0, ("9.3", C, "f"): 658.0, ("9.3", D, "f"): 658.0,
    ("9.3", B, "x3"): 0.301, ("9.3", C, "x3"): 0.302, ("9.3", D, "x3"): 0.302, ("9.3", B, "d"): 0.134,
    ("9.3", "Passive-off", "x3 %"): 40.2, ("9.4", "Passive-off", "x3 %"): 48.0,
    ("9.5", "Passive-off", "x3 %"): 51.3, ("9.6", "Passive-off", "x3 %"): 57.4,
    ("9.5", B, "d %"): 74.3, ("9.5", C, "d %"): 74.0, ("9.5", D, "d %"): 74.0,
    ("9.7", "Passive-off", "a"): 85.1, ("9.7", "Passive-on", "a"): 92.6, ("9.7", A, "a"): 87.6,
    ("9.7", B, "a"): 80.7, ("9.7", C, "a"): 81.2, ("9.7", D, "a"): 81.2,
}
"""What the strict xfails' reasons quote, measured on this module's run (El Centro, and the random
tests' 20 s records), held by :mod:`quoted_numbers`'s bands."""


def q(number, column, quantity):
    """A quoted number as a reason writes it."""
    return written(QUOTED[number, column, quantity])


@pytest.mark.parametrize("key", list(QUOTED), ids=[" ".join(key) for key in QUOTED])
def test_quoted_numbers_hold_their_measured_values(found, key):
    assert_holds(measured(found, *key), QUOTED[key], key)


def test_every_seed_number_carries_a_stated_tolerance(result):
    """Issue 21: the tables judge what they print (the scheme of aseismic.dissertation.acceptance)."""
    for table in result.tables:
        assert unjudged_cells(table) == []
        x3 = next(row for row in table.rows if row.label == "x3 (cm)")
        controlled = table.columns.index(A)
        band = reduction_band(10.0, x3.seed[0], x3.seed[controlled])
        assert x3.tolerances()[controlled] == band  # A's x3 judged by its reduction, on the seed's uncontrolled


def test_tables_have_the_seeds_layout_with_the_printed_alternative_beside(result):
    assert [t.name for t in result.tables] == ["9.3", "9.4", "9.5", "9.6", "9.7"]
    for table in result.tables:
        found = table.to_json()
        assert found["columns"] == ["Uncontrolled", "Passive-off", "Passive-on", "Clipped-opt. A", "Clipped-opt. B",
                                    "Clipped-opt. C", "Clipped-opt. D", "Passive-off, Table 7.2",
                                    "Passive-on, Table 7.2"]
        assert [r["label"] for r in found["rows"]] == [
            "x1 (cm)", "x2 (cm)", "x3 (cm)", "d1 (cm)", "d2 (cm)", "d3 (cm)", "ẍa1 (cm/s²)", "ẍa2 (cm/s²)",
            "ẍa3 (cm/s²)", "x_d (cm)", "f (N)"]
        for row in found["rows"]:  # each alternative beside the seed's passive column it stands for
            assert row["seed"][7:] == row["seed"][1:3]
    json.dumps(result.data)


def test_registered_for_reproduce_and_sharing_one_experiment(found):
    for name in ("table-9.3", "table-9.4", "table-9.5", "table-9.6", "table-9.7", "chapter-9"):
        assert reproducible(name).module == "chapter_9.tables"
    one = reproducible("table-9.4").run(OPTIONS)
    assert [t.name for t in one.tables] == ["9.4"]
    assert chapter_9.experiment(OPTIONS) is found
    fresh = dataclasses.replace(found, results={}, seconds={})
    chapter_9.results(fresh, "9.3")
    assert set(fresh.results) == {"9.3", "9.4"}  # an earthquake table runs no random test


def test_the_alternative_columns_run_table_7_2s_damper(found):
    assert found.alternative.damper == preset("table-7.2") and found.rig.damper == preset("table-9.1")
    assert found.alternative.rig is found.rig.rig


def test_controllers_a_and_b_reach_their_peak_force_about_the_rest_value_at_120_percent(found):
    for design in chapter_9.DESIGNS[:2]:
        assert stat(found, "9.3", design.name, "f") == pytest.approx(design.peak_force, rel=PEAK_TOLERANCE)
    assert found.weights[A] != found.weights[B] and not set(found.shortfalls) & {A, B}


@pytest.mark.xfail(strict=True, reason=(
    f"C and D (769, 754 N printed) reach {q('9.3', C, 'f')} and {q('9.3', D, 'f')} N about the rest value at "
    "their most (r = 1e-9: the law bang-bang, C and D then one design): the rig's damper at 2.25 V gives "
    f"{q('9.3', 'Passive-on', 'f')} N (seed 1030)"))
def test_controllers_c_and_d_reach_their_peak_force_about_the_rest_value_at_120_percent(found):
    for design in chapter_9.DESIGNS[2:]:
        assert stat(found, "9.3", design.name, "f") == pytest.approx(design.peak_force, rel=PEAK_TOLERANCE)


def test_uncontrolled_column_is_the_half_level_run_doubled(found):
    """The seed ran the uncontrolled frame at 50 % and scaled it ×2 (L2657): on the linear frame that
    is the full-level response, here computed at the integration rate (the column's run is
    decimated ×10) from rest, every floor channel's peak within 0.5 %."""
    rig = found.rig
    drive = earthquake_drive(rig, el_centro(), speed=5.0, amplitude=chapter_9.EARTHQUAKES["9.3"])
    padded = np.concatenate([drive, np.zeros(int(round(PAD / STEP)))])
    response = periodic_response(rig.plant()[list(FLOORS), "drive"], padded, 1.0 / STEP)[:, :drive.size]
    for name, history in zip(FLOORS, response):
        peak = np.max(np.abs(history - history[0]))
        assert stat(found, "9.3", "Uncontrolled", name) == pytest.approx(peak, rel=0.005), name


def test_random_spectrum_calibrated_to_table_9_5_uncontrolled_x3(found):
    """Table 9.5's x3 pins the exponent; the spectrum it gives is between flat acceleration (p = 0)
    and flat velocity (p = 2), and leaves the uncontrolled ẍa2 the lowest floor acceleration at every
    level, as the seed's (576 against 1020 and 999 cm/s² at 0.20 g), where a flat one does not."""
    rig = found.rig
    drive = random_drive(rig, rms=0.20 * G, band=chapter_9.BAND, duration=200.0, exponent=found.exponent, seed=9)
    assert run_case(rig, drive, None, transient=False).rms["x3"] == pytest.approx(0.467 * CM, rel=0.03)
    assert 0.0 < found.exponent < 2.0
    for number in chapter_9.RANDOM:
        assert stat(found, number, "Uncontrolled", "a2") < min(stat(found, number, "Uncontrolled", f"a{i}")
                                                               for i in (1, 3)), number
    flat = random_drive(rig, rms=0.20 * G, band=chapter_9.BAND, duration=20.0, exponent=0.0, seed=9)
    rms = run_case(rig, flat, None, transient=False).rms
    assert rms["a1"] < rms["a2"] < rms["a3"]


def test_integrated_model_rms_within_10_percent_of_the_rig_under_controller_a(found):
    for name, check in found.validation.items():  # 0.20 g rms, 0-20 Hz, 40 s (Figs. 9.10-9.11)
        assert check["ratio"] == pytest.approx(1.0, abs=0.10), name


def test_passive_peak_floor_3_acceleration_within_25_percent(found):
    for number in ("9.3", "9.4"):
        for column in PASSIVE:
            ours, theirs = stat(found, number, column, "a3") / CM, seed(number, column, "a3")
            assert ours == pytest.approx(theirs, rel=0.25), (number, column)


@pytest.mark.xfail(strict=True, reason=(
    f"uncontrolled 120 % peaks: x1 {q('9.3', 'Uncontrolled', 'x1')}/x3 {q('9.3', 'Uncontrolled', 'x3')} cm, "
    f"ẍa1 {q('9.3', 'Uncontrolled', 'a1')}, ẍa3 {q('9.3', 'Uncontrolled', 'a3')} cm/s² against 0.710/1.249, "
    "879, 1500: the chapter 4 table's interaction with the frame damps the first mode as seen from the command"))
def test_uncontrolled_el_centro_peaks_within_15_percent(found):
    for name in FLOORS:
        assert stat(found, "9.3", "Uncontrolled", name) / chapter_9.UNIT[name] == pytest.approx(
            seed("9.3", "Uncontrolled", name), rel=0.15), name


def assert_passive_x3_and_drift_within_25_percent(found, columns):
    for number in ("9.3", "9.4"):
        for column in columns:
            printed = chapter_9.PRINTED_ALTERNATIVE.get(column, column)
            assert stat(found, number, column, "x3") / CM == pytest.approx(seed(number, printed, "x3"), rel=0.25)
            seed_drift = max(seed(number, printed, f"d{i}") for i in (1, 2, 3))
            assert drift(found, number, column) / CM == pytest.approx(seed_drift, rel=0.25)


@pytest.mark.xfail(strict=True, reason=(
    f"passive x3 and largest drift at 120 %/80 %: off {q('9.3', 'Passive-off', 'x3')}/{q('9.3', 'Passive-off', 'd')} "
    f"and {q('9.4', 'Passive-off', 'x3')}/{q('9.4', 'Passive-off', 'd')} cm against 0.436/0.236 and 0.240/0.119; "
    f"on {q('9.3', 'Passive-on', 'x3')}/{q('9.3', 'Passive-on', 'd')} and {q('9.4', 'Passive-on', 'x3')}/"
    f"{q('9.4', 'Passive-on', 'd')} against 0.420/0.196 and 0.267/0.132: Table 9.1's damper at 2.25 V nearly "
    f"locks floor 1 (x1 {q('9.3', 'Passive-on', 'x1')} cm against 0.126) and at 0 V does less than the seed's"))
def test_passive_peak_x3_and_drift_within_25_percent(found):
    assert_passive_x3_and_drift_within_25_percent(found, PASSIVE)


def test_passive_off_with_table_7_2s_damper_within_25_percent(found):
    """Finding 3 of issue 21: the printed alternative at 0 V is the seed's passive-off."""
    assert_passive_x3_and_drift_within_25_percent(found, [OFF_7_2])


@pytest.mark.xfail(strict=True, reason=(
    f"passive-on with Table 7.2's damper: x3 {q('9.3', ON_7_2, 'x3')} cm at 120 % against 0.420: it locks "
    "floor 1 at 2.25 V as Table 9.1's does"))
def test_passive_on_with_table_7_2s_damper_within_25_percent(found):
    assert_passive_x3_and_drift_within_25_percent(found, [ON_7_2])


def test_controlled_earthquake_reductions_within_10_points(found):
    assert_x3_and_drift_reductions_within_10_points(found, ("9.3", "9.4"), CONTROLLED)


@pytest.mark.xfail(strict=True, reason=(
    f"reductions of x3 from uncontrolled, passive-off: {q('9.3', 'Passive-off', 'x3 %')} and "
    f"{q('9.4', 'Passive-off', 'x3 %')} % (El Centro 120/80 %), {q('9.5', 'Passive-off', 'x3 %')} and "
    f"{q('9.6', 'Passive-off', 'x3 %')} % (0.20/0.13 g) against 65.1, 71.2, 70.2, 74.7 (Table 9.1's damper at 0 V "
    f"does less than the seed's); largest drift at 0.20 g, B–D: {q('9.5', B, 'd %')}, {q('9.5', C, 'd %')}, "
    f"{q('9.5', D, 'd %')} % against 85.6, 85.2, 84.8"))
def test_passive_and_random_reductions_within_10_points(found):
    assert_x3_and_drift_reductions_within_10_points(found, chapter_9.EARTHQUAKES, PASSIVE)
    assert_x3_and_drift_reductions_within_10_points(found, chapter_9.RANDOM, chapter_9.SEED_COLUMNS[1:])


def assert_x3_and_drift_reductions_within_10_points(found, numbers, columns):
    for number in numbers:
        for column in columns:
            for name in ("x3", "d"):
                ours = chapter_9.reduction(found, number, column, name)
                assert ours == pytest.approx(chapter_9.seed_reduction(number, column, name), abs=10.0)


def assert_below_both_passive_cases_with_less_force(found, column):
    for passive in PASSIVE:
        assert stat(found, "9.3", column, "x3") < stat(found, "9.3", passive, "x3"), passive
        assert drift(found, "9.3", column) < drift(found, "9.3", passive), passive
    assert stat(found, "9.3", column, "f") < stat(found, "9.3", "Passive-on", "f")


def test_at_120_percent_controller_a_beats_both_passive_cases_with_less_force(found):
    assert_below_both_passive_cases_with_less_force(found, A)


@pytest.mark.xfail(strict=True, reason=(
    f"at 120 % passive-on gives x3 {q('9.3', 'Passive-on', 'x3')} cm, B, C and D {q('9.3', B, 'x3')}, "
    f"{q('9.3', C, 'x3')}, {q('9.3', D, 'x3')} (B's largest drift {q('9.3', B, 'd')} against "
    f"{q('9.3', 'Passive-on', 'd')}): the rig's damper at 2.25 V nearly locks floor 1"))
def test_at_120_percent_controllers_b_to_d_beat_both_passive_cases_with_less_force(found):
    for column in CONTROLLED[1:]:
        assert_below_both_passive_cases_with_less_force(found, column)


@pytest.mark.xfail(strict=True, reason=(
    f"at 80 % passive-on gives x3 {q('9.4', 'Passive-on', 'x3')} cm against passive-off's "
    f"{q('9.4', 'Passive-off', 'x3')} (the seed: 0.267 against 0.240): the rig's damper at 0 V does less, and at "
    "2.25 V more, than the seed's"))
def test_at_80_percent_passive_on_gives_a_larger_x3_than_passive_off(found):
    assert stat(found, "9.4", "Passive-on", "x3") > stat(found, "9.4", "Passive-off", "x3")


@pytest.mark.xfail(strict=True, reason=(
    f"at 0.06 g the largest rms floor accelerations are off {q('9.7', 'Passive-off', 'a')}, on "
    f"{q('9.7', 'Passive-on', 'a')}, A–D {q('9.7', A, 'a')}, {q('9.7', B, 'a')}, {q('9.7', C, 'a')}, "
    f"{q('9.7', D, 'a')} cm/s²: B–D undercut passive-off, where the seed's Table 9.7 has every controller 10–14 % "
    "above it (102–105 against 92.5)"))
def test_at_low_amplitude_passive_off_has_the_smallest_largest_floor_acceleration(found):
    off = floor_acceleration(found, "9.7", "Passive-off")
    for column in ("Passive-on", *CONTROLLED):
        assert off < floor_acceleration(found, "9.7", column), column


def test_bad_options_name_their_fields():
    from aseismic.errors import InputError

    with pytest.raises(InputError) as caught:
        chapter_9.Options(random_duration=0.0)
    assert caught.value.field == "random_duration"
