"""The benchmark evaluation criteria in ``aseismic ensemble``: each run stores what the criteria
read (``RecordMeasures``), and the statistics form the criteria against the uncontrolled run of the
same record, maximized over the records, exactly as ``evaluation_criteria`` does on the histories."""

import numpy as np
import pytest

from aseismic.design import CRITERIA, ResponseHistory, evaluation_criteria
from aseismic.errors import InputError
from aseismic.simulation.strategies import StrategyRunner
from aseismic.units import G
from aseismic.workflows import ensemble as workflow
from tests.workflows.test_ensemble import STUDY

HEIGHTS = [0.5, 0.6, 0.7]  # m, unequal so that a story mix-up shows
CONFIG = f"""
study = "{STUDY.as_posix()}"
strategies = ["none", "passive-on", "clipped-optimal"]
seed = 5
[records]
synthetic = {{ count = 2, band = [0.5, 20.0], duration = 2.0, pga = 0.3 }}
[criteria]
story_heights = {HEIGHTS}
[output]
directory = "OUT"
"""


def _config(tmp_path, text=CONFIG):
    path = tmp_path / "criteria.toml"
    path.write_text(text.replace("OUT", (tmp_path / "out").as_posix()))
    return path


def _history(setup, response, with_device: bool) -> ResponseHistory:
    """The run as the criteria read it, the base shear from the story forces (the ground's
    reaction ``1ᵀ(K x + C ẋ) − 1ᵀ G f``), not from the floor accelerations the workflow uses."""
    building, n = setup.building, setup.building.n

    def floors(prefix):
        return np.array([response[f"{prefix}{i}"] for i in range(1, n + 1)])

    x, v = floors("x"), floors("v")
    force = response["f"] if with_device else np.zeros_like(response.time)
    ground = np.ones(n) @ building.stiffness @ x + np.ones(n) @ building.damping @ v \
        - np.ones(n) @ building.device_location(setup.floor) * force
    device = [response["f"]] if with_device else []
    stroke = [response[f"d{setup.floor}"]] if with_device else []
    rate = [response[f"d{setup.floor}_dot"]] if with_device else []
    return ResponseHistory(float(response.time[1]), drifts=floors("d"), accelerations=floors("a"), displacements=x,
                           velocities=v, base_shear=ground[None, :], forces=device, strokes=stroke,
                           stroke_rates=rate)


def test_ensemble_criteria_are_those_of_the_single_runs(tmp_path):
    ensemble = workflow.load(_config(tmp_path))
    result, runs = workflow.run(ensemble, workers=1, processes=False)
    criteria = result.data["criteria"]
    assert set(criteria) == {"passive-on", "clipped-optimal"}
    context = workflow.RunContext.of(ensemble)
    specs = workflow.plan(ensemble)
    histories: dict[str, list] = {}
    for spec in specs:
        setup = context.setup_for(spec)
        runner = StrategyRunner(setup)
        if spec.strategy == "none":
            response = runner.simulate()
        elif spec.strategy == "passive-on":
            response = runner.passive(setup.v_max).response
        else:
            response = runner.clipped_optimal().response
        histories.setdefault(spec.strategy, []).append(_history(setup, response, spec.strategy != "none"))
    weight = G * float(ensemble.setup.building.mass.sum())  # the default: g times the building's mass
    # the clipped-optimal controller reads a1-a3, d1 and the damper force; it has the plant's 6 states
    for strategy, counts in (("passive-on", dict(devices=1)),
                             ("clipped-optimal", dict(devices=1, sensors=5, controller_states=6))):
        expected = evaluation_criteria(histories[strategy], histories["none"], story_heights=HEIGHTS,
                                       seismic_weight=weight, **counts)
        found = criteria[strategy]["0"]
        assert found["records"]["median"] == 2 and found["peak_drift"]["count"] == 1
        for key in expected:
            assert found[key]["median"] == pytest.approx(expected[key], rel=1e-6), key
    on = criteria["passive-on"]["0"]
    assert 0 < on["peak_drift"]["median"] < 1 and on["peak_force"]["median"] > 0  # a damper that works
    assert [key for key in CRITERIA if key in on] == [key for key in CRITERIA if key not in ("ductility",
                                                                                            "hysteretic_energy")]
    table = next(t for t in result.tables if t.name == "ensemble-criteria")
    assert table.columns == ["passive-on ×1", "clipped-optimal ×1"]
    assert all(run["measures"]["drift_peaks"][0] == run["peaks"]["d1"] for run in runs)


def test_without_a_criteria_table_there_are_no_criteria(tmp_path):
    text = CONFIG.replace(f"[criteria]\nstory_heights = {HEIGHTS}\n", "")
    result, _ = workflow.run(workflow.load(_config(tmp_path, text)), workers=1, processes=False)
    assert "criteria" not in result.data and all(t.name != "ensemble-criteria" for t in result.tables)


@pytest.mark.parametrize("criteria, field", [
    ("story_heights = [0.5, 0.5]", "criteria.story_heights"),
    ("story_heights = [0.5, 0.0, 0.5]", "criteria.story_heights[1]"),
    ("story_heights = [0.5, 0.5, 0.5]\nseismic_weight = -1.0", "criteria.seismic_weight"),
    ("story_heights = [0.5, 0.5, 0.5]\nweight = 1.0", "criteria.weight"),
])
def test_bad_criteria_tables_name_their_key(tmp_path, criteria, field):
    text = CONFIG.replace(f"story_heights = {HEIGHTS}", criteria)
    with pytest.raises(InputError) as caught:
        workflow.load(_config(tmp_path, text))
    assert caught.value.field == field
