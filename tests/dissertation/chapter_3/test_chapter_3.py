"""Seed chapter 3 reproduced (Tables 3.2–3.7): acceptance tolerances, the seed's findings, and the
deviations, each named by what it shows.

Where we stand: uncontrolled rows within 1.3% (3.2/3.3 by construction: the bracing stand-in is fitted
to that row); the tendon's zeroed row to four digits; the tendon's controllers 1A, 1B, 2B and 3A within
15% of the seed. The bracing stand-in's zeroed row is 40–70% below the seed's (Chung et al.'s matrices
are not printed; the fit leaves masses and damping structure open) and so are its controlled rows. The
mass-driver's Model 1 designs reduce the response more than the seed's with three times the stroke.
"""

import json

import numpy as np
import pytest

from aseismic.cli import main
from aseismic.dissertation.chapter_3 import tables as chapter_3
from aseismic.dissertation.chapter_3.examples import EXAMPLES, STAND_IN_FLOOR_MASS, TABLE_EXAMPLES, chung_stand_in
from aseismic.dissertation.chapter_3.seed import SECTIONS, TABLES
from aseismic.dissertation.registry import REPRODUCIBLE


@pytest.fixture(scope="module")
def result():
    steps = []
    study = chapter_3.run(progress=steps.append)
    study.data["progress"] = steps
    return study


@pytest.fixture(scope="module")
def tables(result):
    return {table.name: table for table in result.tables}


@pytest.fixture(scope="module")
def controllers(result):
    """(example, controller, case) → the controller's summary."""
    return {(name, c["controller"], c["case"]): c for name, example in result.data["examples"].items()
            for c in example["controllers"]}


def row(table, label, section=None):
    return next(r for r in table.rows if r.label == label and (section is None or r.section == section))


def compare(row_, tolerance, stated=True):
    """Each value within ``tolerance`` (relative) of the seed's; with ``stated``, the table states the
    same tolerance for it (the force of a controller: the acceptance's 1% of every force)."""
    last = len(row_.values) - 1
    for column, (value, seed, percent) in enumerate(zip(row_.values, row_.seed, row_.tolerances())):
        if seed is None:
            assert value is None, row_.label
        else:
            assert value == pytest.approx(seed, rel=tolerance), (row_.label, value, seed)
            if stated:
                force = row_.label.startswith("Controller") and column == last
                assert percent == pytest.approx(1.0 if force else 100 * tolerance), (row_.label, column, percent)


@pytest.mark.parametrize("name", ["3.4", "3.5", "3.6", "3.7"])
def test_uncontrolled_rows_within_3_percent(tables, name):
    compare(row(tables[name], "Uncontrolled"), 0.03)


@pytest.mark.parametrize("name", ["3.2", "3.3"])
def test_bracing_uncontrolled_row_is_fitted_exactly(tables, name):
    """The stand-in for Chung et al.'s model is fitted to this row: it matches by construction."""
    compare(row(tables[name], "Uncontrolled"), 1e-6)


@pytest.mark.parametrize("name", ["3.4", "3.5"])
def test_tendon_zeroed_row_within_10_percent(tables, name):
    compare(row(tables[name], "Zeroed control"), 0.10)
    compare(row(tables[name], "Zeroed control"), 2e-3, stated=False)  # in fact to four digits


def test_every_controller_delivers_its_cases_force(tables):
    """Within 0.1% (the acceptance asks 1%; the search stops at 0.01%)."""
    for name, table in tables.items():
        for r in table.rows:
            if r.label.startswith("Controller") and r.values[-1] is not None:
                case = SECTIONS.index(r.section)
                target = EXAMPLES[TABLE_EXAMPLES[name][0]]().forces[case - 1]
                assert r.values[-1] == pytest.approx(target, rel=1e-3), (name, r.label)
                assert r.tolerances()[-1] == 1.0  # the table states the acceptance, 1%


def _weighted_response(rms, example, kind):
    channels = [c for c in example.weights[kind]]
    return float(np.sum([rms[c] ** 2 for c in channels]))


@pytest.mark.parametrize("example", list(EXAMPLES))
@pytest.mark.parametrize("kind", ["A", "B"])
@pytest.mark.parametrize("case", [1, 2])
def test_model_1_designs_reduce_their_weighted_response_more_than_model_3(controllers, example, kind, case):
    """At equal rms force, accounting for actuator dynamics and CSI pays (seed section 3.4)."""
    spec = EXAMPLES[example]()
    model_1, model_3 = controllers[(example, f"1{kind}", case)], controllers[(example, f"3{kind}", case)]
    assert model_1["reached"]
    if model_3["reached"]:
        assert _weighted_response(model_1["rms"], spec, kind) < _weighted_response(model_3["rms"], spec, kind)


@pytest.mark.parametrize("example", list(EXAMPLES))
@pytest.mark.parametrize("case", [1, 2])
def test_acceleration_weighting_reduces_accelerations_more(controllers, example, case):
    spec = EXAMPLES[example]()
    a_type, b_type = controllers[(example, "1A", case)]["rms"], controllers[(example, "1B", case)]["rms"]
    for channel in spec.weights["B"]:
        assert b_type[channel] < a_type[channel], channel


@pytest.mark.parametrize("example", ["active-bracing", "active-tendon"])
def test_displacement_weighting_reduces_displacements_more_for_bracing_and_tendon(controllers, example):
    spec = EXAMPLES[example]()
    for case in (1, 2):
        a_type, b_type = controllers[(example, "1A", case)]["rms"], controllers[(example, "1B", case)]["rms"]
        assert sum(a_type[c] ** 2 for c in spec.weights["A"]) < sum(b_type[c] ** 2 for c in spec.weights["A"])


def test_mass_driver_acceleration_weighting_reduces_displacement_about_as_much(controllers):
    """The seed's AMD finding: 1B's displacement is "nearly the same" as 1A's (slightly smaller in both
    cases in the seed; here smaller in Case 1 and 3% larger in Case 2)."""
    x = {case: {name: controllers[("active-mass-driver", name, case)]["rms"]["x1"] for name in ("1A", "1B")}
         for case in (1, 2)}
    assert x[1]["1B"] < x[1]["1A"]
    for case in (1, 2):
        assert x[case]["1B"] == pytest.approx(x[case]["1A"], rel=0.10)


def test_seed_dash_mass_driver_2A_case_2_is_unstable(tables):
    assert row(tables["3.6"], "Controller 2A", SECTIONS[2]).values == [None] * 4


def test_seed_dashes_bracing_3A_and_tendon_2A_case_2_are_met_here_at_the_edge_of_stability(result, controllers):
    """Deviation: the seed's dashes (3A in Table 3.2, 2A in Table 3.4, Case 2) are reached here, but only
    just: 10% more authority (r/1.1) makes either closed loop unstable."""
    for example, name in (("active-bracing", "3A"), ("active-tendon", "2A")):
        found = controllers[(example, name, 2)]
        assert found["reached"]
        designer = chapter_3.Designer(EXAMPLES[example](), chapter_3.Options())
        assert designer.force(int(name[0]), name[1], found["weight"] / 1.1) is None


def test_deviation_mass_driver_model_2_designs_go_unstable_at_the_low_force(controllers):
    """Deviation: the seed prints 2A (Case 1) and 2B (both cases) for the AMD. Here 2A goes unstable
    at 25.1 N, and 2B meets 27.15 N only within 1e-5 (in weight) of its instability, where a closed-loop
    mode has ζ ≈ 2e-8 (Model 2 takes the actuator for a stiff damper, 1875 lb·s/in on a 4.9 kg mass)."""
    model_2a = controllers[("active-mass-driver", "2A", 1)]
    assert not model_2a["reached"] and model_2a["largest_stable_force"] < 0.95 * 27.15
    model_2b = controllers[("active-mass-driver", "2B", 1)]
    assert not model_2b["reached"] and model_2b["margin_to_instability"] < 1e-5
    assert model_2b["least_damping_ratio"] < 1e-6


def test_tendon_controllers_1A_1B_2B_3A_within_15_percent_of_the_seed(tables):
    for name, labels in (("3.4", ["Controller 1A", "Controller 3A"]), ("3.5", ["Controller 1B"])):
        for label in labels:
            for section in SECTIONS[1:]:
                compare(row(tables[name], label, section), 0.15)
    compare(row(tables["3.5"], "Controller 2B", SECTIONS[1]), 0.02)


def test_seed_defect_table_3_4_controller_2A_displacement_is_ten_times_too_large(tables):
    """Seed Table 3.4 prints σx = 3.692e-2 for 2A (Case 1) with σa and σẍa that go with ~3.7e-3:
    an exponent misprint. Ours is within 10% of 3.692e-3, and σa, σẍa within 15% of the seed."""
    computed = row(tables["3.4"], "Controller 2A", SECTIONS[1])
    assert computed.tolerances() == [None, 15.0, 15.0, 1.0] and "misprint" in computed.note
    assert computed.values[0] == pytest.approx(computed.seed[0] / 10, rel=0.10)
    for value, seed in zip(computed.values[1:3], computed.seed[1:3]):
        assert value == pytest.approx(seed, rel=0.15)


def test_controller_3B_of_the_tendon_does_what_the_seed_says_not_what_it_prints(tables):
    """Seed text: 3B "has little effect" on the acceleration at low authority and "actually increases"
    it at high authority; its Table 3.5 prints 14.84 and 16.47 cm/s² against 34.73 uncontrolled."""
    uncontrolled = row(tables["3.5"], "Uncontrolled").values[2]
    low = row(tables["3.5"], "Controller 3B", SECTIONS[1]).values[2]
    high = row(tables["3.5"], "Controller 3B", SECTIONS[2]).values[2]
    assert 0.8 * uncontrolled < low < uncontrolled < high


def test_bracing_stand_in():
    """Equal floors of 2924/3 kg; the fit lands on 2.1, 5.9 and 8.0 Hz."""
    building = chung_stand_in()
    np.testing.assert_allclose(np.diag(building.mass), STAND_IN_FLOOR_MASS)
    np.testing.assert_allclose(building.natural_frequencies_hz(), [2.101, 5.927, 8.011], atol=2e-3)


def test_table_json_layout(tables):
    table = tables["3.4"].to_json()
    assert table["table"] == "3.4" and table["columns"] == ["σx (cm)", "σa (cm)", "σẍa (cm/s²)", "σf (N)"]
    assert [r["section"] for r in table["rows"]] == [SECTIONS[0]] * 2 + [SECTIONS[1]] * 3 + [SECTIONS[2]] * 3
    assert [r["label"] for r in table["rows"][:3]] == ["Uncontrolled", "Zeroed control", "Controller 1A"]
    assert table["rows"][0]["values"][1] is None and table["rows"][0]["seed"][1] is None
    assert table["rows"][6]["seed"] == [None] * 4  # the seed's dash for 2A, Case 2
    assert all(len(r["values"]) == len(r["seed"]) == 4 for r in table["rows"])
    assert [t.name for t in tables.values()] == list(TABLES)


def test_figures_and_progress(result):
    assert set(result.figures) == {"figure-3.11", "figure-3.12"}
    panel = result.figures["figure-3.11"].panels[0]
    assert panel.xscale == "log" and panel.yscale == "log"
    assert len(result.data["progress"]) == 18 and result.data["progress"][0] == "active-bracing: controller 1A"


def test_registry_and_cli(tmp_path, capsys):
    assert {f"table-3.{i}" for i in range(2, 8)} | {"chapter-3"} <= set(REPRODUCIBLE)
    path = tmp_path / "table.json"
    main(["reproduce", "table-3.6", "--json", str(path), "--out", str(tmp_path)])
    table = json.loads(path.read_text())
    assert table["table"] == "3.6" and table["rows"][0]["label"] == "Uncontrolled"
    assert (tmp_path / "table-3.6" / "table-3.6.md").is_file()
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "table-3.6", "--record", str(path), "--dt", "0.02", "--units", "g"])
    assert exit_.value.code == 2
