"""Seed Table 9.1 on the chapter 9 rig: the in-place identification predicts a held-out in-place test
(E_t ≤ 0.10), recovers what the records determine, and lays out the table with the seed beside it.
Short records (2 s per test) keep it quick; ``reproduce table-9.1`` runs 4 s."""

import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_9 import table_9_1
from aseismic.dissertation.registry import reproducible


@pytest.fixture(scope="module")
def result():
    return table_9_1.run(table_9_1.Options(duration=2.0))


def test_identified_parameters_predict_the_held_out_test(result):
    assert result.data["held_out_norms"]["E_t"] <= table_9_1.E_T_LIMIT
    assert result.tables[0].rows[-1].values == [result.data["held_out_norms"]["E_t"]]


def test_what_the_records_determine_is_the_rigs_truth(result):
    """Damping at 0 V, the roll-off dashpot, the hysteresis strength and the preload: within 5 % of
    the rig's damper (Table 9.1), from a start (Table 7.2) up to 2.6 times away."""
    identified, truth = result.data["identified"], result.data["rig_truth"]
    assert table_9_1.DETERMINED == ("c0a", "c1a", "alpha_a", "alpha_b") and table_9_1.DETERMINED_TOLERANCE == 5.0
    for name in table_9_1.DETERMINED:
        assert identified[name] == pytest.approx(truth[name], rel=0.05), name
    preload = identified["k1"] * identified["x0"]
    assert preload == pytest.approx(truth["k1"] * truth["x0"], rel=0.05)


def test_every_seed_number_has_a_tolerance_or_a_note_saying_why_not(result):
    rows = [row for row in result.tables[0].rows if row.seed != [None]]
    assert len(rows) == 15
    stated = {row.label.split(" ")[0] for row in rows if row.tolerances() == [5.0]}
    assert stated == {*table_9_1.DETERMINED, "k1·x0"}
    assert all(row.note for row in rows if row.label.split(" ")[0] not in stated)


def test_table_rows_are_the_parameters_with_the_seed_beside(result):
    table = result.tables[0]
    labels = [row.label.split(" ")[0] for row in table.rows]
    assert labels[:7] == ["c0a", "c0b", "k0", "c1a", "c1b", "k1", "x0"] and labels[-1] == "E_t,"
    assert table.columns == ["Identified"] and all(len(row.values) == len(row.seed) == 1 for row in table.rows)
    seed = {row.label.split(" ")[0]: row.seed[0] for row in table.rows}
    assert seed["c0a"] == 8.0 and seed["alpha_b"] == 450 and seed["x0"] == pytest.approx(14.3)
    assert result.data["rig_truth"] == preset("table-9.1").to_dict()
    assert table.to_json()["table"] == "9.1"


def test_registered_for_reproduce():
    assert reproducible("table-9.1").study() is table_9_1
