"""MR damper identification (issue 4): the simulated tests of section 7.4 and the fit's machinery.

The ranking of Table 7.1 is in ``test_damper_ranking.py``, the measured prototype test in
``test_damper_measured.py``.
"""

import dataclasses
import time

import numpy as np
import pytest

from aseismic.devices import (
    BinghamParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
    preset,
    simulate_prescribed,
)
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.errors import InputError
from aseismic.identify import DamperTest, damper_norms, default_bounds, fit_damper, predict
from aseismic.identify.damper import FORCE_ONLY, _bounds, _free, _Problem, default_start, substeps
from aseismic.identify.error_norms import error_norms


@pytest.fixture(scope="module")
def simulated():
    tests = section_7_4_tests(preset("table-7.2"), noise=0.02, duration=2.0)
    return {name: DamperTest.from_record(record) for name, record in tests.items()}


def test_generalized_fit_predicts_the_held_out_test(simulated):
    """Acceptance: fitted on the three tests from another damper's parameters (Table 9.1), it
    predicts the fourth with E_t < 0.05 (the 2 % noise alone gives 0.02)."""
    train = [simulated[k] for k in ("step", "random-motion", "random-motion-command")]
    began = time.perf_counter()
    fit = fit_damper(train, GeneralizedParameters, start=preset("table-9.1"))
    print(f"generalized fit: {time.perf_counter() - began:.1f} s, {fit.evaluations} runs")
    held_out = damper_norms(fit.model, simulated["held-out"])
    assert held_out.E_t < 0.05
    assert damper_norms(preset("table-9.1"), simulated["held-out"]).E_t > 10 * held_out.E_t  # the start was far


def test_voltage_dependence_is_needed_under_a_varying_command(simulated):
    train = [simulated["random-motion-command"]]
    general = fit_damper(train, GeneralizedParameters, start=preset("table-9.1"), max_evaluations=15)
    fixed = fit_damper(train, ModifiedBoucWenParameters, max_evaluations=15)
    name = train[0].name
    assert general.norms[name].E_t < 0.5 * fixed.norms[name].E_t


def test_bounds_that_exclude_the_start_are_an_error(simulated):
    with pytest.raises(InputError) as error:
        fit_damper([simulated["step"]], GeneralizedParameters, bounds={"eta": [200.0, 400.0]})
    assert error.value.field == "bounds.eta" and "excludes the start" in str(error.value)
    with pytest.raises(InputError) as error:
        fit_damper([simulated["step"]], BinghamParameters, fixed=["A"])
    assert error.value.field == "fixed"
    with pytest.raises(InputError) as error:
        fit_damper([simulated["step"]], BinghamParameters, prior=-1.0)
    assert error.value.field == "prior"


def test_default_bounds_are_physical_where_physics_gives_one():
    bounds = default_bounds(preset("table-7.2"))
    for name in ("c0a", "c0b", "k0", "c1b", "k1", "alpha_a", "alpha_b"):  # may vanish
        assert bounds[name][0] == 0.0, name
    for name in ("c1a", "gamma", "beta", "eta"):  # divided by, or z_max must stay finite
        assert bounds[name][0] > 0.0, name
    assert bounds["x0"][0] < 0.0 < bounds["x0"][1]


def test_the_fit_integrates_as_the_prediction_does(simulated):
    """The fit's sub-steps follow the local velocity (fewer than one step for the whole record)
    and give the force of the automatic step to within 1e-4 of its spread."""
    model, test = preset("table-9.1"), simulated["random-motion-command"]
    problem = _Problem([test], model, _free(model, None), _bounds(model, {}), None)
    force = problem._runs(problem.initial[None, :], problem._counts(problem.initial))[0]
    reference = predict(model, test)
    assert error_norms(test.time, reference, force, test.displacement, test.velocity).E_t < 1e-4
    counts = substeps(model, test)
    assert counts.min() >= 1 and counts.mean() < counts.max()


def test_the_prior_holds_what_the_data_do_not_determine(simulated):
    """At a constant 2.25 V the data fix c0 = c0a + 2.25 c0b and alpha = alpha_a + 2.25 alpha_b but
    not how they split between the 0 V and the per-volt parts: without the prior the split drifts
    from the start, with it the split stays as close to the start as the data allow; both fit the
    test alike and get c0 and the yield force alpha z_max at 2.25 V right."""
    test, start, truth = simulated["random-motion"], preset("table-9.1"), preset("table-7.2")
    plain = fit_damper([test], GeneralizedParameters, start=start, prior=0.0, max_evaluations=15)
    held = fit_damper([test], GeneralizedParameters, start=start, max_evaluations=15)
    split = ("c0a", "c0b", "alpha_a", "alpha_b")

    def drift(fit):
        return sum(abs(np.log(getattr(fit.model, name) / getattr(start, name))) for name in split)

    assert drift(held) < drift(plain)
    for fit in (plain, held):
        assert fit.norms[test.name].E_t < 0.025
        alpha, c0, _ = fit.model.at_voltage(2.25)
        assert c0 == pytest.approx(truth.at_voltage(2.25)[1], rel=0.05)
        assert alpha * fit.model.z_max == pytest.approx(truth.at_voltage(2.25)[0] * truth.z_max, rel=0.05)


MODEL_STARTS = ["table-7.2", "modified-bouc-wen-1.5v", "bouc-wen-1.5v", "gamota-filisko-1.5v", "bingham-1.5v"]


def start_of(name):
    model = preset(name)
    return default_start(type(model)) if type(model).__name__ == "GamotaFiliskoParameters" else model


@pytest.mark.parametrize("name", MODEL_STARTS)
def test_force_only_parameters_are_those_the_state_equations_do_not_read(simulated, name):
    """Moving a FORCE_ONLY parameter by 10 % leaves the states of a run bit for bit; moving any
    other (A and n included) changes them. (The automatic step reads none of them either.)"""
    model, test = start_of(name), simulated["random-motion-command"]

    def states(m):
        return simulate_prescribed(m, test.time, test.displacement, test.command, velocity=test.velocity).states

    base = states(model)
    for key, value in model.to_dict().items():
        moved = states(dataclasses.replace(model, **{key: 1.1 * value if value else 1e-3}))
        assert np.array_equal(moved, base) == (key in FORCE_ONLY[type(model).__name__]), key


@pytest.mark.parametrize("name", MODEL_STARTS)
def test_the_jacobian_is_the_forward_differences_of_full_runs(simulated, name):
    """The columns of the force-only parameters come from the base run's states, not runs: the
    Jacobian equals, bit for bit, forward differences with every perturbed set integrated."""
    model = start_of(name)
    tests = [simulated["step"].part(0.0, 0.5), simulated["random-motion-command"].part(0.0, 0.5)]
    problem = _Problem(tests, model, _free(model, None), _bounds(model, {}), None, 0.01)
    theta = 1.01 * problem.initial
    residual = problem.residuals(theta)
    counts = problem._cache[2]
    delta = 1e-6 * np.maximum(np.abs(theta), 1e-3)
    delta = np.where(theta + delta > problem.limits[1], -delta, delta)
    runs_before = problem.evaluations
    jacobian = problem.jacobian(theta)
    assert problem.evaluations - runs_before == theta.size - problem.force_only.sum()
    forces = problem._runs(theta[None, :] + np.diag(delta), counts)
    data = residual[: problem.time.size]
    differences = np.column_stack([(problem._data_residual(forces[k]) - data) / delta[k] for k in range(theta.size)])
    np.testing.assert_array_equal(jacobian[: problem.time.size], differences)
