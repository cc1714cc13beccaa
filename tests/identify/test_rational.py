"""Rational fits, realization, stacking and reduction on exact data of known systems."""

import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.identify import (
    balanced_reduction,
    controller_canonical,
    fit_column,
    frequency_response,
    modal_properties,
    stack,
)
from aseismic.measure import FrequencyResponse, csi_bracing_plant
from aseismic.structures import three_story_mr_benchmark

OUTPUTS = ["x1", "a1", "a2", "a3", "f"]


def exact(system, input, frequency, outputs=OUTPUTS):
    h = frequency_response(system[outputs, :], input, frequency)
    return FrequencyResponse(input, tuple(outputs), frequency, h, np.ones(h.shape))


@pytest.fixture(scope="module")
def plant():
    return csi_bracing_plant(three_story_mr_benchmark())


def test_common_poles_recover_the_plant(plant):
    f = np.linspace(0.2, 40.0, 800)
    fit = fit_column(exact(plant, "u", f), 7, zeros=6)
    np.testing.assert_allclose(np.sort_complex(fit.poles), np.sort_complex(np.linalg.eigvals(plant.A)), rtol=1e-6)
    np.testing.assert_allclose(fit.response(f), exact(plant, "u", f).response, rtol=1e-6)


def test_fixed_zeros_are_kept(plant):
    f = np.linspace(0.2, 40.0, 800)
    structure = np.linalg.eigvals(three_story_mr_benchmark().state_space().A)
    fit = fit_column(exact(plant, "u", f), 7, zeros=6, fixed_zeros={"f": structure})
    np.testing.assert_allclose(np.sort_complex(fit.zeros("f")), np.sort_complex(structure), rtol=1e-9)
    np.testing.assert_allclose(fit.response(f), exact(plant, "u", f).response, rtol=1e-6)


def test_controller_canonical_form_realizes_the_fit(plant):
    f = np.linspace(0.2, 40.0, 400)
    fit = fit_column(exact(plant, "xg_dd", f), 7, zeros=6)
    column = controller_canonical(fit)
    a = np.asarray(column.A) / fit.scale
    np.testing.assert_allclose(a[:-1, 1:], np.eye(6))  # companion structure
    assert np.all(np.asarray(column.B)[:-1] == 0)
    np.testing.assert_allclose(frequency_response(column, "xg_dd", f), fit.response(f), rtol=1e-8)


def test_stacking_doubles_the_modes_and_reduction_removes_the_copies(plant):
    f = np.linspace(0.2, 40.0, 800)
    columns = [controller_canonical(fit_column(exact(plant, name, f), 7, zeros=6)) for name in ("xg_dd", "u")]
    full = stack(columns)
    assert full.nstates == 14 and list(full.input_labels) == ["xg_dd", "u"]
    reduced = balanced_reduction(full, 7, weights={"u": 10.0})
    assert reduced.nstates == 7
    for name in ("xg_dd", "u"):
        np.testing.assert_allclose(frequency_response(reduced, name, f), exact(plant, name, f).response, rtol=1e-4)
    truth, found = modal_properties(plant), modal_properties(reduced)
    np.testing.assert_allclose(found[0], truth[0], rtol=1e-6)


def test_order_above_the_stack_and_too_many_poles_are_errors(plant):
    f = np.linspace(0.2, 40.0, 6)
    with pytest.raises(InputError) as error:
        fit_column(exact(plant, "u", f), 12)
    assert error.value.field == "poles" and "frequency points" in str(error.value)
    column = controller_canonical(fit_column(exact(plant, "u", np.linspace(0.2, 40, 300)), 7, zeros=6))
    with pytest.raises(InputError) as error:
        balanced_reduction(stack([column]), 8)
    assert error.value.field == "order"


def test_zeros_must_not_exceed_poles(plant):
    with pytest.raises(InputError) as error:
        fit_column(exact(plant, "u", np.linspace(0.2, 40, 300)), 4, zeros={"a1": 5})
    assert error.value.field == "zeros.a1"
