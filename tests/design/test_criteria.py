"""The benchmark evaluation criteria, against hand computations."""

import numpy as np
import pytest

from aseismic.design import CRITERIA, ResponseHistory, evaluation_criteria
from aseismic.errors import InputError

T = np.linspace(0.0, 2.0, 201)  # s, dt = 0.01
WAVE = np.sin(2 * np.pi * T)


def _history(drift_scale, force=None, stroke_rate=None, energy=None):
    drifts = np.vstack([0.03 * drift_scale * WAVE, 0.02 * drift_scale * WAVE])  # m, two stories
    floors = np.vstack([drifts[0], drifts[0] + drifts[1]])
    extra = {}
    if force is not None:
        extra = dict(forces=[force * WAVE], strokes=[drifts[0]], stroke_rates=[stroke_rate * np.cos(2 * np.pi * T)])
    return ResponseHistory(0.01, drifts=drifts, accelerations=-(2 * np.pi) ** 2 * floors, displacements=floors,
                           velocities=2 * np.pi * floors, base_shear=[1e4 * drift_scale * WAVE],
                           hysteretic_energy=energy, **extra)


def test_each_criterion_by_hand():
    heights = [4.0, 3.0]
    controlled = _history(0.5, force=1e3, stroke_rate=0.1, energy=[2.0, 1.0])
    uncontrolled = _history(1.0, energy=[4.0, 4.0])
    j = evaluation_criteria([controlled], [uncontrolled], story_heights=heights, seismic_weight=2e5, devices=2,
                            sensors=3, controller_states=8, yield_drifts=[0.01, 0.01])
    assert list(j) == list(CRITERIA)
    assert j["peak_drift"] == pytest.approx(0.5)  # both stories scale by one half
    assert j["peak_acceleration"] == pytest.approx(0.5)
    assert j["normed_drift"] == pytest.approx(0.5)
    assert j["normed_base_shear"] == pytest.approx(0.5)
    assert j["ductility"] == pytest.approx(0.5)
    assert j["hysteretic_energy"] == pytest.approx(3.0 / 8.0)
    assert j["peak_force"] == pytest.approx(1e3 * np.max(np.abs(WAVE)) / 2e5)
    roof_peak = np.max(np.abs(uncontrolled.displacements))
    assert j["peak_stroke"] == pytest.approx(np.max(np.abs(controlled.strokes)) / roof_peak)
    power = np.abs(1e3 * WAVE * 0.1 * np.cos(2 * np.pi * T))
    velocity_peak = 2 * np.pi * roof_peak
    assert j["peak_power"] == pytest.approx(power.max() / (velocity_peak * 2e5))
    assert j["total_power"] == pytest.approx(power.mean() / (velocity_peak * 2e5))
    assert (j["devices"], j["sensors"], j["controller_states"]) == (2.0, 3.0, 8.0)


def test_the_worst_record_counts():
    j = evaluation_criteria([_history(0.2), _history(0.7)], [_history(1.0), _history(1.0)], story_heights=[4.0, 3.0],
                            seismic_weight=1.0)
    assert j["peak_drift"] == pytest.approx(0.7)
    assert j["peak_force"] == 0.0
    assert "ductility" not in j


def test_the_drift_ratio_divides_by_each_story_s_height():
    """Story 2 drifts less but is much shorter: its ratio decides."""
    run = _history(1.0)
    reference = ResponseHistory(0.01, drifts=np.vstack([run.drifts[0], 0.5 * run.drifts[1]]),
                                accelerations=run.accelerations, displacements=run.displacements,
                                velocities=run.velocities, base_shear=run.base_shear)
    j = evaluation_criteria([run], [reference], story_heights=[4.0, 0.5], seismic_weight=1.0)
    assert j["peak_drift"] == pytest.approx(2.0)


@pytest.mark.parametrize(("kwargs", "field"), [
    (dict(story_heights=[4.0]), "drifts"),
    (dict(story_heights=[4.0, -3.0]), "story_heights"),
    (dict(story_heights=[4.0, 3.0], seismic_weight=0.0), "seismic_weight"),
])
def test_bad_inputs_name_their_field(kwargs, field):
    kwargs.setdefault("seismic_weight", 1.0)
    with pytest.raises(InputError) as error:
        evaluation_criteria([_history(0.5)], [_history(1.0)], **kwargs)
    assert error.value.field == field


def test_runs_must_pair():
    with pytest.raises(InputError, match="pair"):
        evaluation_criteria([_history(0.5)], [], story_heights=[4.0, 3.0], seismic_weight=1.0)


def test_histories_of_unequal_length_are_refused():
    with pytest.raises(InputError) as error:
        ResponseHistory(0.01, drifts=[[0.0, 1.0]], accelerations=[[0.0]], displacements=[[0.0, 1.0]],
                        velocities=[[0.0, 1.0]], base_shear=[[0.0, 1.0]])
    assert error.value.field == "accelerations"
