"""The one modal analysis and resolvent frequency response (``aseismic.linear_systems``)."""

import numpy as np
import pytest

from aseismic import linear_systems
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.linear_systems import modal_properties, resolvent, resolvent_response


def test_modes_of_a_system_and_of_its_poles_agree():
    building = three_story_mr_benchmark()
    system = building.state_space({"f": 1})
    modes = modal_properties(system)
    frequencies, damping = modal_properties(np.linalg.eigvals(np.asarray(system.A)))  # unpacks as a tuple
    np.testing.assert_array_equal(modes.frequency_hz, frequencies)
    np.testing.assert_array_equal(modes.damping_ratio, damping)
    np.testing.assert_array_equal(building.damping_ratios(), damping)
    np.testing.assert_allclose(frequencies, [5.46, 15.81, 23.64], atol=0.01)  # lightly damped: near undamped
    assert np.all(np.diff(frequencies) > 0)


def test_real_poles_are_not_modes():
    poles = np.array([-3.0, -1.0 + 10.0j, -1.0 - 10.0j, -5.0 + 1e-12j])
    modes = modal_properties(poles)
    np.testing.assert_allclose(modes.frequency_hz, [np.hypot(1.0, 10.0) / (2 * np.pi)])
    np.testing.assert_allclose(modes.damping_ratio, [1.0 / np.hypot(1.0, 10.0)])
    with pytest.raises(InputError):
        modal_properties(np.zeros((2, 2)))


def test_resolvent_response_equals_control_frequency_response(monkeypatch):
    """Against python-control, over more frequencies than one batched solve takes."""
    system = three_story_mr_benchmark().state_space({"f": 1})
    monkeypatch.setattr(linear_systems, "CHUNK", 7)
    omega = np.linspace(1.0, 300.0, 40)
    a, b, c, d = (np.asarray(m, float) for m in (system.A, system.B, system.C, system.D))
    expected = np.asarray(system.frequency_response(omega, squeeze=False).complex)
    for j in range(system.ninputs):
        np.testing.assert_allclose(resolvent_response(a, b[:, j], c, d[:, j], 1j * omega), expected[:, j, :],
                                   rtol=1e-10, atol=1e-12 * np.abs(expected[:, j, :]).max())
    states = resolvent(a, b, 1j * omega)
    assert states.shape == (omega.size, a.shape[0], b.shape[1])
    np.testing.assert_allclose(states[:, :, 1], resolvent(a, b[:, 1], 1j * omega), rtol=1e-14)
    residual = (1j * omega[5] * np.eye(a.shape[0]) - a) @ states[5]
    np.testing.assert_allclose(residual, b, atol=1e-12 * np.abs(b).max())


def extended_precision_resolvent(a, b, s):
    """``(s_k I − A)⁻¹ b`` by LU, refined three times on residuals in extended precision."""
    def solve(rhs):
        return np.linalg.solve(s[:, None, None] * np.eye(a.shape[0]) - a, rhs[..., None])[..., 0]

    x = solve(np.broadcast_to(b, (s.size, b.size))).astype(np.clongdouble)
    for _ in range(3):
        residual = b.astype(np.longdouble) - (s.astype(np.clongdouble)[:, None] * x - x @ a.astype(np.longdouble).T)
        x = x + solve(residual.astype(complex)).astype(np.clongdouble)
    return x


@pytest.mark.parametrize("example", ["active-bracing", "active-tendon", "active-mass-driver"])
def test_resolvent_outputs_as_accurate_as_a_general_solve(example):
    """Chapter 3's plants, whose outputs cancel large feedthroughs, each transfer function within
    1e-8 of |H| on every line against an extended-precision reference (a general complex solve:
    9.2e-10 at worst, on the mass driver; the Schur solve without its refinement step 2.8e-7)."""
    from aseismic.dissertation.chapter_3 import examples

    a, b, c, d = linear_systems.matrices(examples.EXAMPLES[example]().mechanism.state_space())
    s = 2j * np.pi * np.linspace(0.1, 100.0, 1500)
    for j in range(b.shape[1]):
        exact = c.astype(np.longdouble) @ extended_precision_resolvent(a, b[:, j], s).T + d[:, j, None]
        found = c @ resolvent(a, b[:, j], s).T + d[:, j, None]
        assert np.max(np.abs(found - exact) / np.abs(exact)) < 1e-8, j


def test_resolvent_at_an_eigenvalue_is_singular():
    with pytest.raises(np.linalg.LinAlgError):
        resolvent(np.diag([-1.0, -2.0]), np.array([1.0, 1.0]), np.array([-2.0 + 0j]))
