"""Rational fits, realization, stacking, reduction and the refit on exact data of known systems."""

import numpy as np
import pytest

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.identify import (
    balanced_reduction,
    controller_canonical,
    fit_column,
    frequency_response,
    modal_properties,
    stack,
)
from aseismic.identify.refit import refit, refit_residues, reseat_unresolved_modes, weighted_error
from aseismic.lab import csi_bracing_plant
from aseismic.measure import FrequencyResponse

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
    assert error.value.field == "n_poles" and "frequency points" in str(error.value)
    column = controller_canonical(fit_column(exact(plant, "u", np.linspace(0.2, 40, 300)), 7, zeros=6))
    with pytest.raises(InputError) as error:
        balanced_reduction(stack([column]), 8)
    assert error.value.field == "order"


def test_zeros_must_not_exceed_poles(plant):
    with pytest.raises(InputError) as error:
        fit_column(exact(plant, "u", np.linspace(0.2, 40, 300)), 4, zeros={"a1": 5})
    assert error.value.field == "zeros.a1"


def perturbed(system, rng, amount=0.05):
    """``system`` with its B and C scaled entrywise by 1 +- ``amount``."""
    import control as ct

    b = np.asarray(system.B) * (1 + amount * rng.standard_normal(np.shape(system.B)))
    c = np.asarray(system.C) * (1 + amount * rng.standard_normal(np.shape(system.C)))
    return ct.ss(system.A, b, c, system.D, inputs=list(system.input_labels), outputs=list(system.output_labels))


def test_refit_with_the_poles_held_lowers_the_error(plant):
    f = np.linspace(0.2, 40.0, 400)
    measured = [exact(plant, name, f) for name in ("xg_dd", "u")]
    start = perturbed(plant[OUTPUTS, :], np.random.default_rng(3))
    refitted = refit_residues(start, measured, iterations=5, tolerance=0.0)
    np.testing.assert_array_equal(refitted.A, start.A)
    assert weighted_error(refitted, measured) < 1e-4 * weighted_error(start, measured)


def test_refit_moves_the_poles_back_and_gives_a_real_modal_form(plant):
    import control as ct

    f = np.linspace(0.2, 40.0, 400)
    measured = [exact(plant, name, f) for name in ("xg_dd", "u")]
    modal, _ = ct.canonical_form(plant[OUTPUTS, :], "modal")
    a = np.asarray(modal.A)
    factor, i = np.ones(7), 0
    shifts = iter([1.01, 0.99, 1.006, 0.994])
    while i < 7:  # each real pole or 2x2 block of a pair moved by its own factor
        size = 2 if i + 1 < 7 and abs(a[i, i + 1]) > 1e-9 * np.abs(a).max() else 1
        factor[i:i + size] = next(shifts)
        i += size
    moved = ct.ss(factor[:, None] * a, modal.B, modal.C, modal.D, inputs=["xg_dd", "u"], outputs=OUTPUTS)
    assert np.max(np.abs(modal_properties(moved)[0] / modal_properties(plant)[0] - 1)) > 0.005
    found = refit(moved, measured)
    np.testing.assert_allclose(modal_properties(found)[0], modal_properties(plant)[0], rtol=1e-7)
    np.testing.assert_allclose(modal_properties(found)[1], modal_properties(plant)[1], rtol=1e-6)
    for name in ("xg_dd", "u"):
        np.testing.assert_allclose(frequency_response(found, name, f), exact(plant, name, f).response, rtol=1e-5)
    blocks = np.asarray(found.A)
    assert np.all(blocks[np.abs(np.subtract.outer(np.arange(7), np.arange(7))) > 1] == 0)  # 2x2 blocks, 1x1 reals
    assert list(found.input_labels) == ["xg_dd", "u"] and list(found.output_labels) == OUTPUTS


def test_refit_fits_a_free_feedthrough_and_keeps_the_held_ones(plant):
    import control as ct

    f = np.linspace(0.2, 40.0, 400)
    truth = plant[OUTPUTS, :]
    d = np.zeros((5, 2))
    d[4, 1] = 2.0e4  # a feedthrough u -> f that the model must find
    target = ct.ss(truth.A, truth.B, truth.C, d, inputs=["xg_dd", "u"], outputs=OUTPUTS)
    measured = [exact(target, name, f) for name in ("xg_dd", "u")]
    start = ct.ss(truth.A, truth.B, truth.C, 0.5 * d, inputs=["xg_dd", "u"], outputs=OUTPUTS)
    found = refit(perturbed(start, np.random.default_rng(5)), measured)
    np.testing.assert_allclose(np.asarray(found.D), d, atol=1e-6 * d.max())
    held = refit_residues(start, measured, feedthrough=np.zeros((5, 2), bool), iterations=2)
    np.testing.assert_array_equal(np.asarray(held.D), 0.5 * d)


def test_refit_errors_name_the_argument(plant):
    f = np.linspace(0.2, 40.0, 100)
    truth = plant[OUTPUTS, :]
    with pytest.raises(InputError) as error:
        refit_residues(truth[["a1", "f"], :], [exact(plant, "u", f)])
    assert error.value.field == "measured" and "x1" in str(error.value)
    with pytest.raises(InputError) as error:
        refit_residues(truth, [exact(plant, "u", f)], feedthrough=np.zeros((2, 2), bool))
    assert error.value.field == "feedthrough"
    with pytest.raises(InputError) as error:
        refit_residues(truth, [exact(plant, "u", f)], weights={"w": 1.0})
    assert error.value.field == "weights"
    with pytest.raises(InputError) as error:
        refit_residues(truth, [exact(plant, "u", f)], band=(50.0, 60.0))
    assert error.value.field == "band"


def with_third_mode_a_copy_of_the_first(plant):
    """``plant``'s modal form with its highest complex pair replaced by the first pair, moved by
    0.02 Hz (closer than the lines' 0.1 Hz spacing): the stack duplicate a truncation can keep."""
    import control as ct

    modal, _ = ct.canonical_form(plant[OUTPUTS, :], "modal")
    a = np.asarray(modal.A).copy()
    pairs = [i for i in range(a.shape[0] - 1) if abs(a[i, i + 1]) > 1e-9 * np.abs(a).max()]
    by_frequency = sorted(pairs, key=lambda i: abs(a[i + 1, i]))
    first, last = by_frequency[0], by_frequency[-1]
    block = a[first:first + 2, first:first + 2].copy()
    omega = np.sqrt(-block[0, 1] * block[1, 0])
    block[[0, 1], [1, 0]] *= 1 + 2 * np.pi * 0.02 / omega  # Im p = sqrt(-a01 a10) up by 0.02 Hz
    a[last:last + 2, last:last + 2] = block
    return ct.ss(a, modal.B, modal.C, modal.D, inputs=list(modal.input_labels), outputs=OUTPUTS)


def test_reseat_merges_an_unresolved_duplicate_and_seats_the_missing_mode(plant):
    f = np.linspace(0.2, 40.0, 399)  # Hz, 0.1 Hz apart
    measured = [exact(plant, name, f) for name in ("xg_dd", "u")]
    doubled = with_third_mode_a_copy_of_the_first(plant)
    truth = modal_properties(plant)[0]
    assert np.sum(np.abs(modal_properties(doubled)[0] / truth[0] - 1) < 0.01) == 2
    reseated = reseat_unresolved_modes(doubled, measured, plant)
    assert reseated.nstates == doubled.nstates
    np.testing.assert_allclose(np.sort(modal_properties(reseated)[0]), np.sort(truth), rtol=0.01)
    held_error = weighted_error(refit_residues(doubled, measured), measured)
    assert weighted_error(refit_residues(reseated, measured), measured) < 1e-4 * held_error
    found = refit(doubled, measured, candidates=plant)
    np.testing.assert_allclose(modal_properties(found)[0], truth, rtol=1e-6)


def test_reseat_keeps_a_model_whose_modes_are_resolved(plant):
    f = np.linspace(0.2, 40.0, 399)
    measured = [exact(plant, name, f) for name in ("xg_dd", "u")]
    truth = plant[OUTPUTS, :]
    assert reseat_unresolved_modes(truth, measured, plant) is truth


def test_reseat_candidates_must_be_a_state_space(plant):
    f = np.linspace(0.2, 40.0, 100)
    with pytest.raises(InputError) as error:
        reseat_unresolved_modes(plant[OUTPUTS, :], [exact(plant, "u", f)], np.eye(2))
    assert error.value.field == "candidates"

