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
