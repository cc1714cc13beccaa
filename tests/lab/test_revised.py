"""The seed's revised model (A_rev = V Λ_new V⁻¹) and the model test of the simulation halves."""

import control as ct
import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.lab.revised import model_test, revised_model


def two_modes():
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1.0
    for k, (f, z) in enumerate(((2.0, 0.01), (7.0, 0.02))):
        w = 2 * np.pi * f
        a[2 + k, k], a[2 + k, 2 + k] = -w**2, -2 * z * w
    b = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.5], [1.0, -0.5]])
    c = a[2:4]
    return ct.ss(a, b, c, np.zeros((2, 2)), inputs=["xg_dd", "u"], outputs=["a1", "a2"])


def test_revised_model_moves_only_the_named_modes_keeping_their_damping():
    model = two_modes()
    revised = revised_model(model, [2.0], [1.98])
    values = np.linalg.eigvals(np.asarray(revised.A))
    frequencies = np.sort(np.abs(values[values.imag > 0])) / (2 * np.pi)
    np.testing.assert_allclose(frequencies, [1.98, 7.0], rtol=1e-9)
    first = values[np.argmin(np.abs(np.abs(values) / (2 * np.pi) - 1.98))]
    assert -first.real / abs(first) == pytest.approx(0.01, rel=1e-9)
    assert np.isrealobj(np.asarray(revised.A))


def test_model_test_without_a_controller_is_the_sampled_response():
    model = two_modes()
    fs = 200.0
    ground = np.sin(2 * np.pi * 1.5 * np.arange(400) / fs)
    found = model_test(model, ground, fs, {"a1": 2.0})
    discrete = ct.c2d(ct.ss(model.A, model.B[:, :1], model.C, model.D[:, :1]), 1 / fs, method="zoh")
    expected = ct.forced_response(discrete, np.arange(400) / fs, ground).outputs
    np.testing.assert_allclose(found["a1"], 2.0 * expected[0], atol=1e-12)
    assert np.all(found["u"] == 0.0)


def test_bad_revisions_name_the_field():
    with pytest.raises(InputError) as error:
        revised_model(two_modes(), [2.0, 7.0], [1.98])
    assert error.value.field == "new_hz"
