"""The chapter 5 procedure on short records, in every run (the full experiment and issue 10's
acceptance on it, about two minutes, run with ``-m slow`` in test_chapter_5.py and in
``aseismic reproduce chapter-5``): the tendon rig identified, designs A–E at given weights (about
the calibrated ones: the authority searches are what takes the time), the tests on the drifted
rig, the tables' layout."""

import dataclasses

import pytest

from aseismic.lab.experiment import run_experiment
from aseismic.lab.presets import chapter_5_experiment
from aseismic.studies import chapter_5


@pytest.fixture(scope="module")
def short():
    spec = chapter_5_experiment()
    weights = {"A": 220.0, "B": 110.0, "C": 2.8, "D": 0.67, "E": 0.61}
    designs = tuple(dataclasses.replace(design, target=None, control_weight=weights[design.name])
                    for design in spec.designs)
    identification = dataclasses.replace(spec.identification, duration=400.0)
    test = dataclasses.replace(spec.test, period=10.0, settle=4.0)
    return run_experiment(dataclasses.replace(spec, identification=identification, designs=designs, test=test))


def test_the_short_procedure_identifies_designs_and_tests_on_the_drifted_rig(short):
    assert short.identification.full.nstates == 17 and short.identification.reduced.nstates == 10
    drifted = [f / g for f, g in zip(short.test_rig.frame.frequencies_hz, short.rig.frame.frequencies_hz)]
    assert drifted == pytest.approx([0.99] * 3)  # the tests ran on the rig softened by 1 %
    for outcome in short.designs:
        assert outcome.passed and outcome.run.spectral_radius < 1.0 and not outcome.run.events, outcome.spec.name
        assert outcome.run.rms["a3"] < short.uncontrolled.rms["a3"], outcome.spec.name
    assert "xg_dd" in short.designs[-1].digital.inputs  # E measures the ground acceleration


def test_the_tables_have_the_seeds_layout(short):
    result = chapter_5.study_result(short, "chapter-5")
    assert [t.name for t in result.tables] == ["5.2", "5.3", "5.4", "5.5"]
    rows = result.tables[0].to_json()["rows"]
    labels = ("uncontrolled", "A", "B", "C", "D", "E")
    assert [(r["section"], r["label"]) for r in rows] == [
        (section, label) for section in ("Experimental", "Simulation") for label in labels]
    assert result.tables[0].to_json()["columns"] == chapter_5.COLUMNS
