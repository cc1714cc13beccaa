"""H2/LQG design of eqs. 8.8-8.13 against independent Riccati solutions, and its errors."""

import control as ct
import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

from aseismic.design import lqg_controller
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import DesignError, InputError

MEASURED = ["a1", "a2", "a3", "d1"]


@pytest.fixture(scope="module")
def plant():
    return three_story_mr_benchmark().state_space({"f": 1})


@pytest.fixture(scope="module")
def design(plant):
    return lqg_controller(plant, measurements=MEASURED, control="f", disturbance="xg_dd",
                          weights={"a3": 1.0}, control_weight=1e-17, noise_ratio=50.0)


def _rows(plant, names):
    return [plant.output_labels.index(n) for n in names]


def _relative_residual(terms):
    return np.abs(sum(terms)).max() / max(np.abs(term).max() for term in terms)


# r = 1e-17 (the seed's value) makes the Riccati equation badly conditioned: scipy's and slycot's
# solutions both leave a relative residual of a few 1e-7. A milder r shows the formula to 1e-10.
@pytest.mark.parametrize("r, residual", [(1e-17, 1e-6), (1e-6, 1e-10)])
def test_regulator_solves_eq_8_10_and_8_11(plant, r, residual):
    design = lqg_controller(plant, measurements=MEASURED, control="f", disturbance="xg_dd",
                            weights={"a3": 1.0}, control_weight=r, noise_ratio=50.0)
    a, b = plant.A, plant.B[:, [1]]
    c3 = plant.C[_rows(plant, ["a3"])]
    p = design.regulator_riccati
    np.testing.assert_allclose(p, p.T, rtol=1e-9, atol=1e-12 * np.abs(p).max())
    assert _relative_residual([p @ a, a.T @ p, -p @ b @ b.T @ p / r, c3.T @ c3]) < residual
    np.testing.assert_allclose(design.state_gain, b.T @ p / r, rtol=1e-9)


def test_estimator_solves_eq_8_12_and_8_13(plant, design):
    a, e, c = plant.A, plant.B[:, [0]], plant.C[_rows(plant, MEASURED)]
    s = design.estimator_riccati
    assert _relative_residual([s @ a.T, a @ s, -s @ c.T @ c @ s, 50.0 * e @ e.T]) < 1e-8
    np.testing.assert_allclose(design.estimator_gain, (c @ s).T, rtol=1e-9)
    reference = solve_continuous_are(a.T, c.T, 50.0 * e @ e.T, np.eye(len(MEASURED)))
    np.testing.assert_allclose(s, reference, rtol=1e-6, atol=1e-9 * np.abs(reference).max())


def test_design_is_stable_and_named(design):
    assert np.all(design.regulator_poles.real < 0) and np.all(design.estimator_poles.real < 0)
    assert design.controller.input_labels == MEASURED + ["f"]
    assert design.controller.output_labels == ["fc"]


def test_estimator_uses_the_measured_force(plant, design):
    """B̂ = [L, B − LD] (eq. 8.9): the force column removes the force's feedthrough to the accelerations."""
    gain = design.estimator_gain
    d = plant.D[_rows(plant, MEASURED)][:, [1]]
    np.testing.assert_allclose(design.controller.B[:, [-1]], plant.B[:, [1]] - gain @ d)


@pytest.mark.parametrize("change, field", [
    (dict(weights={"a9": 1.0}), "weights"),
    (dict(weights={}), "weights"),
    (dict(weights={"a3": -1.0}), "weights.a3"),
    (dict(control_weight=0.0), "control_weight"),
    (dict(noise_ratio=-1.0), "noise_ratio"),
    (dict(measurements=["a1", "accel"]), "measurements"),
    (dict(control="u"), "control"),
])
def test_bad_design_input_is_named(plant, change, field):
    arguments = dict(measurements=MEASURED, control="f", disturbance="xg_dd", weights={"a3": 1.0},
                     control_weight=1e-17, noise_ratio=50.0) | change
    with pytest.raises(InputError) as error:
        lqg_controller(plant, **arguments)
    assert error.value.field == field


def test_undetectable_plant_is_a_design_error():
    plant = ct.ss(np.diag([1.0, -1.0]), [[1.0, 1.0], [1.0, 1.0]], [[0.0, 1.0]], [[0.0, 0.0]],
                  inputs=["w", "u"], outputs=["y"])
    with pytest.raises(DesignError) as error:
        lqg_controller(plant, measurements=["y"], control="u", disturbance="w", weights={"y": 1.0},
                       control_weight=1.0, noise_ratio=1.0)
    assert error.value.field == "estimator"
