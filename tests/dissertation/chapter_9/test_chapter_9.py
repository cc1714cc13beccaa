"""Seed Tables 9.3–9.7 on the virtual laboratory: the chapter 9 procedure once (broadband records of
20 s here; ``reproduce`` runs the seed's 200 s), and issue 11's acceptance checked on it.

What holds: the layout, one shared experiment, each design's peak force at 120 % El Centro (its one
calibrated number), the random spectrum's calibration, the integrated model (identified structure
and device, controller A) within 4.2 % of the rig's rms floor responses, and the passive cases' peak
ẍa3. What
misses is a strict xfail with its numbers and cause; two causes carry most of it:

- the chapter 4 table (its calibrated bandwidth, as in chapter 6) under the 227 kg frame: its
  interaction damps the first mode as seen from the command: uncontrolled El Centro x3 0.969 cm
  against 1.249 (with a table that follows its command, 300 Hz: 1.316, x1 0.718 against 0.710), so
  the reductions from uncontrolled are 10–15 points short;
- the rig's damper (Table 9.1 itself) at 2.25 V nearly locks floor 1 (x1 0.075 cm against 0.126,
  its force 910 N against 1030): passive-on gives x3 0.271 cm against 0.420, better than every
  clipped-optimal design (0.36–0.41 cm), and at 0 V it does less than the seed's (x3 0.580
  against 0.436): the seed's passive columns are not the Table 9.1 device on this frame.
"""

import json

import pytest

from aseismic.dissertation.chapter_9 import tables as chapter_9
from aseismic.dissertation.registry import reproducible
from aseismic.lab.damper_experiment import PEAK_TOLERANCE, random_drive, run_case
from aseismic.units import CM, G

OPTIONS = chapter_9.Options(random_duration=20.0)
PASSIVE, CONTROLLED = ("Passive-off", "Passive-on"), chapter_9.COLUMNS[3:]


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
    return chapter_9.SEED[number][list(chapter_9.ROWS).index(name)][chapter_9.COLUMNS.index(column)]


def test_tables_have_the_seeds_layout(result):
    assert [t.name for t in result.tables] == ["9.3", "9.4", "9.5", "9.6", "9.7"]
    for table in result.tables:
        found = table.to_json()
        assert found["columns"] == ["Uncontrolled", "Passive-off", "Passive-on", "Clipped-opt. A", "Clipped-opt. B",
                                    "Clipped-opt. C", "Clipped-opt. D"]
        assert [r["label"] for r in found["rows"]] == [
            "x1 (cm)", "x2 (cm)", "x3 (cm)", "d1 (cm)", "d2 (cm)", "d3 (cm)", "ẍa1 (cm/s²)", "ẍa2 (cm/s²)",
            "ẍa3 (cm/s²)", "x_d (cm)", "f (N)"]
    json.dumps(result.data)


def test_registered_for_reproduce_and_sharing_one_experiment(found):
    for name in ("table-9.3", "table-9.4", "table-9.5", "table-9.6", "table-9.7", "chapter-9"):
        assert reproducible(name).module == "chapter_9.tables"
    one = reproducible("table-9.4").run(OPTIONS)
    assert [t.name for t in one.tables] == ["9.4"]
    assert chapter_9.experiment(OPTIONS) is found
    alone = chapter_9.experiment(chapter_9.Options(random_duration=21.0), tables=("9.3",))
    assert set(alone.results) == {"9.3", "9.4"}  # an earthquake table runs no random test


def test_each_design_reaches_its_peak_force_at_120_percent(found):
    for design in chapter_9.DESIGNS:
        assert stat(found, "9.3", design.name, "f") == pytest.approx(design.peak_force, rel=PEAK_TOLERANCE)
    assert len(set(found.weights.values())) == 4  # one number per design


def test_uncontrolled_column_is_the_half_level_run_doubled(found):
    for number in ("9.3", "9.5"):
        halved, full = found.results[number]["Uncontrolled"], found.results[number]["Uncontrolled (100 %)"]
        assert halved.peak["x3"] == pytest.approx(full.peak["x3"], rel=1e-6)  # the frame is linear


def test_random_spectrum_calibrated_to_table_9_5_uncontrolled_x3(found):
    rig = found.rig
    drive = random_drive(rig, rms=0.20 * G, band=chapter_9.BAND, duration=200.0, exponent=found.exponent, seed=9)
    assert run_case(rig, drive, None, transient=False).rms["x3"] == pytest.approx(0.467 * CM, rel=0.03)
    assert 0.0 < found.exponent < 4.0  # rising, less steeply than a flat displacement command


def test_integrated_model_rms_within_10_percent_of_the_rig_under_controller_a(found):
    for name, check in found.validation.items():  # 0.20 g rms, 0-20 Hz, 40 s (Figs. 9.10-9.11)
        assert check["ratio"] == pytest.approx(1.0, abs=0.10), name


def test_passive_peak_floor_3_acceleration_within_25_percent(found):
    for number in ("9.3", "9.4"):
        for column in PASSIVE:
            ours, theirs = stat(found, number, column, "a3") / CM, seed(number, column, "a3")
            assert ours == pytest.approx(theirs, rel=0.25), (number, column)


@pytest.mark.xfail(strict=True, reason=(
    "uncontrolled 120 % peaks: x1 0.500/x3 0.969 cm, ẍa1 677, ẍa3 1447 cm/s² against 0.710/1.249, 879, 1500 "
    "(−30 %, −22 %, −23 %, −3.5 %): the chapter 4 table's interaction with the frame damps the first mode as seen "
    "from the command; with a table that follows its command (300 Hz) x1 0.718 and x3 1.316 cm"))
def test_uncontrolled_el_centro_peaks_within_15_percent(found):
    for name in chapter_9.ROWS:
        if name in ("x_d", "f"):
            continue
        assert stat(found, "9.3", "Uncontrolled", name) / chapter_9.UNIT[name] == pytest.approx(
            seed("9.3", "Uncontrolled", name), rel=0.15), name


@pytest.mark.xfail(strict=True, reason=(
    "passive x3 and largest drift at 120 %/80 %: off 0.580/0.277 and 0.336/0.157 cm against 0.436/0.236 and "
    "0.240/0.119; on 0.271/0.132 and 0.180/0.093 against 0.420/0.196 and 0.267/0.132: Table 9.1's damper at "
    "2.25 V nearly locks floor 1 (x1 0.075 cm against 0.126) and at 0 V does less than the seed's"))
def test_passive_peak_x3_and_drift_within_25_percent(found):
    for number in ("9.3", "9.4"):
        for column in PASSIVE:
            assert stat(found, number, column, "x3") / CM == pytest.approx(seed(number, column, "x3"), rel=0.25)
            seed_drift = max(seed(number, column, f"d{i}") for i in (1, 2, 3))
            assert drift(found, number, column) / CM == pytest.approx(seed_drift, rel=0.25)


@pytest.mark.xfail(strict=True, reason=(
    "120 % reductions of x3/largest drift from uncontrolled: A 63/63, B 58/61, C 61/63, D 61/63 % against "
    "74.5/80.4, 73.2/77.9, 77.3/78.5, 77.6/78.7: the uncontrolled peaks are low (the table's interaction) and the "
    "controlled x3 high (0.36–0.41 cm against 0.28–0.34)"))
def test_controlled_earthquake_reductions_within_10_points(found):
    assert_x3_and_drift_reductions_within_10_points(found, ("9.3", "9.4"), CONTROLLED)


@pytest.mark.xfail(strict=True, reason=(
    "0.20 g reductions (200 s) of x3: off 53, on 78, A 70, B 66, C and D 68 % against 70, 78, 81, 81, 81, 81: "
    "passive-off and the controllers leave floor 1 moving (x_d 0.07–0.11 cm rms against 0.03–0.07)"))
def test_random_reductions_within_10_points(found):
    assert_x3_and_drift_reductions_within_10_points(found, chapter_9.RANDOM, chapter_9.COLUMNS[1:])


def assert_x3_and_drift_reductions_within_10_points(found, numbers, columns):
    for number in numbers:
        for column in columns:
            for name in ("x3", "d"):
                ours = chapter_9.reduction(found, number, column, name)
                assert ours == pytest.approx(chapter_9.seed_reduction(number, column, name), abs=10.0)


@pytest.mark.xfail(strict=True, reason=(
    "at 120 % passive-on gives x3 0.271 cm, the clipped-optimal designs 0.36–0.41: the rig's damper at 2.25 V "
    "nearly locks floor 1 (the forces hold: 670–766 N against passive-on's 910)"))
def test_at_120_percent_every_controller_beats_both_passive_cases_with_less_force(found):
    for column in CONTROLLED:
        for passive in PASSIVE:
            assert stat(found, "9.3", column, "x3") < stat(found, "9.3", passive, "x3")
            assert drift(found, "9.3", column) < drift(found, "9.3", passive)
        assert stat(found, "9.3", column, "f") < stat(found, "9.3", "Passive-on", "f")


@pytest.mark.xfail(strict=True, reason=(
    "at 80 % passive-on gives x3 0.180 cm against passive-off's 0.336 (the seed: 0.267 against 0.240): the "
    "rig's damper at 0 V does less, and at 2.25 V more, than the seed's"))
def test_at_80_percent_passive_on_gives_a_larger_x3_than_passive_off(found):
    assert stat(found, "9.4", "Passive-on", "x3") > stat(found, "9.4", "Passive-off", "x3")


@pytest.mark.xfail(strict=True, reason=(
    "at 0.06 g (200 s) the largest rms floor accelerations are off 86.4, on 92.9, A–D 84.2–86.2 cm/s²: the "
    "controllers undercut passive-off by 0.2–2.5 %, where the seed's Table 9.7 has them 10–14 % above it (102–105 "
    "against 92.5)"))
def test_at_low_amplitude_passive_off_has_the_smallest_largest_floor_acceleration(found):
    off = floor_acceleration(found, "9.7", "Passive-off")
    for column in ("Passive-on", *CONTROLLED):
        assert off < floor_acceleration(found, "9.7", column), column


def test_bad_options_name_their_fields():
    from aseismic.errors import InputError

    with pytest.raises(InputError) as caught:
        chapter_9.Options(random_duration=0.0)
    assert caught.value.field == "random_duration"
