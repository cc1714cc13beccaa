"""Seed Tables 5.2–5.5 on the virtual laboratory: the chapter 5 procedure once (shared with
``reproduce``'s cache, about a minute on two cores), and the acceptance of issue 10's chapter 5 part
checked on it (the procedure on short records, through a config: tests/workflows/test_experiment.py).

What holds: the table layout and registration, the 17 → 10 state model, every authority within 5 % of
its printed rms command, every design stable on the drifted rig without a shut-off, the simulation
halves (the revised model) within 10 % of the experimental ones (the seed's "excellent" agreement,
L1530), the disconnected-sensor test (E with any one of its five channels reading zero still reduces every rms
response, less than with all), E best of all designs in every rms response, the El Centro
uncontrolled peaks within 20 % (the record as recorded: within 14 %). With the building's shapes set
to Table 5.2's uncontrolled profile (dissertation.chapter_5.rig) the rest of that row is predicted within 5 % (x3−x2
−9 %). What misses is a strict xfail with its measured numbers; the common cause is the second
mode, which no design damps much (0.8–3.1 % against the seed's 3.5–6.8 %): the displacement-weighted
A and B hardly reduce the floor accelerations.
"""

import json

import pytest
from quoted_numbers import assert_holds, written

from aseismic.dissertation.acceptance import reduction_band, unjudged_cells
from aseismic.dissertation.chapter_5 import experiment as chapter_5_experiment
from aseismic.dissertation.chapter_5 import tables as chapter_5
from aseismic.dissertation.registry import reproducible
from aseismic.excitation import el_centro


@pytest.fixture(scope="module")
def experiment():
    return chapter_5_experiment.result()


@pytest.fixture(scope="module")
def result(experiment):
    return chapter_5.study_result(experiment, "chapter-5")


def table(result, number):
    return next(t for t in result.tables if t.name == number)


def row(result, number, label, section="Experimental"):
    return next(r for r in table(result, number).rows if r.label == label and r.section == section)


def column(name):
    return chapter_5.CHANNELS.index(name)


def test_tables_have_the_seeds_layout(result):
    for number in ("5.2", "5.3", "5.4"):
        found = table(result, number).to_json()
        assert found["columns"] == chapter_5.COLUMNS
        assert [(r["section"], r["label"]) for r in found["rows"]] == [
            (section, label) for section in ("Experimental", "Simulation") for label in chapter_5_rows()]
    assert table(result, "5.5").to_json()["columns"] == ["Mode 1 (%)", "Mode 2 (%)", "Mode 3 (%)"]
    json.dumps(result.data)


def test_every_seed_number_carries_a_stated_tolerance_but_the_suspect_cells(result):
    """Issue 21: the tables judge what they print (the scheme of aseismic.dissertation.acceptance);
    the two cells the seed's own trends put in doubt say so in their note instead."""
    unjudged = {number: unjudged_cells(table(result, number)) for number in chapter_5.TABLES}
    assert unjudged == {"5.2": [], "5.3": [("E", "f (lbf)"), ("E", "u_c (V)")], "5.4": [], "5.5": []}
    assert "suspect" in row(result, "5.3", "E").note
    a3 = column("a3")
    design = row(result, "5.3", "A")
    assert design.tolerances()[a3] == reduction_band(12.0, row(result, "5.3", "uncontrolled").seed[a3],
                                                     design.seed[a3])


def chapter_5_rows():
    return ["uncontrolled", "A", "B", "C", "D", "E"]


def shortfall(result, number, label, channel):
    """How many points ``label``'s reduction of ``channel`` in Table ``number`` falls short of the seed's."""
    k = chapter_5.CHANNELS.index(channel)
    return (result.data["seed_reductions_percent"][number][label][k]
            - result.data["reductions_percent"][number][label][k])


def largest_miss(result, number, label):
    """``label``'s largest miss in points of the seed's reductions in Table ``number`` (Table 5.3's
    suspect force cell of E left out)."""
    channels = [c for c in chapter_5.REDUCED if not (number == "5.3" and label == "E" and c == "f")]
    return max(abs(shortfall(result, number, label, channel)) for channel in channels)


def measured(result, number, label, quantity):
    """In Table ``number``'s row ``label``: ``mode N %`` its damping ratio (Table 5.5), ``ẍa1 %`` its
    reduction of a channel, ``short ẍa1 %`` how far that falls short of the seed's, ``miss %`` its
    largest miss in points; ``"mode 2 band"``: the rms of ``a1`` (in/s²) or ``u`` (V) of ``label``'s
    broadband run in the second mode's band (the checks' ``rms_by_mode_band``)."""
    if number == "5.5":
        return result.data["damping_percent"][label][int(quantity[5]) - 1]
    if number == "mode 2 band":  # the second mode's band of the broadband test: ẍa1 (in/s²) or u (V)
        return result.data["rms_by_mode_band"]["runs"][label][quantity][1]
    if quantity == "miss %":
        return largest_miss(result, number, label)
    channel = {"ẍa1": "a1", "ẍa2": "a2", "ẍa3": "a3"}[quantity.split()[-2]]
    if quantity.startswith("short"):
        return shortfall(result, number, label, channel)
    return result.data["reductions_percent"][number][label][chapter_5.CHANNELS.index(channel)]


QUOTED = {
    ("5.5", "A", "mode 1 %"): 5.30, ("5.5", "B", "mode 1 %"): 3.81, ("5.5", "C", "mode 1 %"): 5.16,
    ("5.5", "D", "mode 1 %"): 6.98, ("5.5", "E", "mode 1 %"): 7.85, ("5.5", "C", "mode 2 %"): 2.97,
    **{("5.2", label, "ẍa1 %"): value for label, value in zip("ABCDE", (7.26, 14.7, 50.9, 49.9, 53.1))},
    ("5.2", "E", "miss %"): 9.49,
    ("5.3", "A", "short ẍa1 %"): 15.9, ("5.3", "A", "short ẍa2 %"): 31.5, ("5.3", "D", "short ẍa2 %"): 12.6,
    ("5.3", "B", "miss %"): 28.6, ("5.3", "C", "miss %"): 9.77, ("5.3", "E", "miss %"): 11.0,
    ("mode 2 band", "uncontrolled", "a1"): 33.3, ("mode 2 band", "A", "a1"): 32.7, ("mode 2 band", "B", "a1"): 29.7,
    ("mode 2 band", "A", "u"): 0.00468,
}
"""What the strict xfails' reasons quote, measured on this module's run, held by
:mod:`quoted_numbers`'s bands."""


def q(number, label, quantity):
    """A quoted number as a reason writes it."""
    return written(QUOTED[number, label, quantity])


@pytest.mark.parametrize("key", list(QUOTED), ids=[" ".join(key) for key in QUOTED])
def test_quoted_numbers_hold_their_measured_values(result, key):
    assert_holds(measured(result, *key), QUOTED[key], key)


def test_registered_for_reproduce_and_sharing_one_experiment(experiment):
    for name in ("table-5.2", "table-5.3", "table-5.4", "table-5.5", "chapter-5"):
        assert reproducible(name).module == "chapter_5.tables"
    one = reproducible("table-5.4").run(reproducible("table-5.4").options())
    assert [t.name for t in one.tables] == ["5.4"]
    assert all(value is None for value in row(one, "5.4", "E").values)
    assert "not run" in row(one, "5.4", "E").note
    assert chapter_5_experiment.result() is experiment


def test_a_supplied_taft_record_fills_table_5_4(experiment):
    """With a record (here El Centro standing in for Taft N21E) Table 5.4 is run at 1/2 and 2x."""
    stand_in = el_centro()
    one = reproducible("table-5.4").run(reproducible("table-5.4").options(taft=stand_in))
    uncontrolled, controlled = row(one, "5.4", "uncontrolled"), row(one, "5.4", "E")
    assert all(value is not None for value in uncontrolled.values[:-1]) and uncontrolled.note != chapter_5.TAFT_NOT_RUN
    assert controlled.values[chapter_5.CHANNELS.index("a3")] < uncontrolled.values[chapter_5.CHANNELS.index("a3")]


def test_identified_model_17_states_reduced_to_10(result):
    assert result.data["identified_states"] == {"full": 17, "reduced": 10}


def test_each_authority_calibrated_to_its_rms_command_within_5_percent(result):
    for label in chapter_5.DESIGNS:
        found = row(result, "5.2", label)
        assert found.values[column("u")] == pytest.approx(found.seed[column("u")], rel=0.05), label


def test_every_design_is_stable_on_the_drifted_rig(result):
    for label, design in result.data["designs"].items():
        assert design["passed_rule"] and design["rig_closed_loop_spectral_radius"] < 1.0, label
        assert design["events"] == [], label


@pytest.mark.xfail(strict=True, reason=(
    f"mode 1 damping: C {q('5.5', 'C', 'mode 1 %')} % is below A's {q('5.5', 'A', 'mode 1 %')} % (D "
    f"{q('5.5', 'D', 'mode 1 %')} %, E {q('5.5', 'E', 'mode 1 %')} % are above A and B's "
    f"{q('5.5', 'B', 'mode 1 %')} %); "
    f"at the printed commands C spends its effort on mode 2 ({q('5.5', 'C', 'mode 2 %')} %)"))
def test_acceleration_weighted_designs_damp_mode_1_more_than_displacement_weighted(result):
    damping = result.data["damping_percent"]
    assert min(damping[k][0] for k in "CDE") > max(damping[k][0] for k in "AB")


@pytest.mark.xfail(strict=True, reason=(
    f"E's first-mode damping is {q('5.5', 'E', 'mode 1 %')} % against 11.1 % (±3 points): at its printed 0.22 V rms "
    "the rig's tendons add less damping than the seed's"))
def test_e_first_mode_damping_within_3_points_of_11_1(result):
    assert abs(result.data["damping_percent"]["E"][0] - 11.1) <= 3.0


def test_revised_model_moved_to_the_softened_rigs_frequencies(result):
    frequencies = result.data["simulation"]["frequencies_hz"]
    ratios = [new / old for new, old in zip(frequencies["measured_on_softened_rig"], frequencies["identified"])]
    assert all(0.985 < ratio < 0.995 for ratio in ratios), ratios


def test_simulation_agrees_with_the_experiment_within_10_percent(result):
    for number in ("5.2", "5.3"):
        for label in chapter_5_rows():
            experiment, simulation = row(result, number, label), row(result, number, label, "Simulation")
            for k, (ours, model) in enumerate(zip(experiment.values, simulation.values)):
                if ours is not None and chapter_5.CHANNELS[k] != "x_a":
                    assert model == pytest.approx(ours, rel=0.10), (number, label, chapter_5.COLUMNS[k])


def test_with_any_one_sensor_disconnected_responses_are_reduced_less_than_with_all(result):
    full = result.data["reductions_percent"]["5.2"]["E"]
    for channel, found in result.data["disconnected_sensor_E"].items():
        assert all(value > 0 for value in found["reductions_percent"]), channel
        assert sum(found["reductions_percent"]) < sum(full), channel


def test_e_is_best_in_every_rms_response(result):
    found = result.data["reductions_percent"]["5.2"]
    for k in range(9):
        assert found["E"][k] >= max(found[label][k] for label in "ABCD") - 1e-9, chapter_5.COLUMNS[k]


@pytest.mark.xfail(strict=True, reason=(
    f"ẍa1 reduced {'/'.join(q('5.2', label, 'ẍa1 %') for label in 'ABCDE')} % (A-E) against 43/51/61/62/63; A's "
    f"and B's other floors short by more than 10 points too; E's largest miss {q('5.2', 'E', 'miss %')} points. "
    "A and B leave the second mode as it was: its band of ẍa1 keeps "
    f"{q('mode 2 band', 'A', 'a1')} and {q('mode 2 band', 'B', 'a1')} in/s² rms against "
    f"{q('mode 2 band', 'uncontrolled', 'a1')} uncontrolled (A's command there {q('mode 2 band', 'A', 'u')} V)"))
def test_rms_reductions_within_10_points(result):
    found, seed = result.data["reductions_percent"]["5.2"], result.data["seed_reductions_percent"]["5.2"]
    misses = {label: [round(f - s, 1) for f, s in zip(found[label], seed[label])] for label in chapter_5.DESIGNS}
    assert all(abs(value) <= 10.0 for values in misses.values() for value in values), misses


def test_el_centro_uncontrolled_peaks_within_20_percent(result):
    found = row(result, "5.3", "uncontrolled")
    for k in range(len(chapter_5.CHANNELS) - 1):
        if found.seed[k] is not None and chapter_5.CHANNELS[k] != "x_a":
            assert found.values[k] == pytest.approx(found.seed[k], rel=0.20), chapter_5.COLUMNS[k]


@pytest.mark.xfail(strict=True, reason=(
    f"A's ẍa1 and ẍa2 {q('5.3', 'A', 'short ẍa1 %')} and {q('5.3', 'A', 'short ẍa2 %')} points short, B's largest "
    f"miss {q('5.3', 'B', 'miss %')}, D's ẍa2 {q('5.3', 'D', 'short ẍa2 %')} short; C's and E's largest misses "
    f"{q('5.3', 'C', 'miss %')} and {q('5.3', 'E', 'miss %')} points (E's suspect force cell, 19.8 %, left out)"))
def test_el_centro_peak_reductions_within_12_points(result):
    found, seed = result.data["reductions_percent"]["5.3"], result.data["seed_reductions_percent"]["5.3"]
    misses = {}
    for label in chapter_5.DESIGNS:
        for k in range(9):
            if label == "E" and chapter_5.CHANNELS[k] == "f":
                continue  # the suspect cell
            misses[(label, chapter_5.COLUMNS[k])] = round(found[label][k] - seed[label][k], 1)
    assert all(abs(value) <= 12.0 for value in misses.values()), misses
