"""Tustin emulation (seed 2.4.2) against scipy's bilinear discretization and against the physics: the
static gain is kept, the response matches at low frequency, and pre-warping makes it exact there."""

import control as ct
import numpy as np
import pytest
import scipy.signal

from aseismic.digital import tustin
from aseismic.errors import InputError

FS = 1000.0


def lead_lag():
    """(s + 2π·3)(s + 2π·40) / ((s + 2π·10)(s² + 2·0.05·(2π·25) s + (2π·25)²)) with a feedthrough path."""
    system = ct.ss(ct.tf(np.polymul([1, 2 * np.pi * 3], [1, 2 * np.pi * 40]) * 1e3,
                         np.polymul([1, 2 * np.pi * 10], [1, 2 * 0.05 * 2 * np.pi * 25, (2 * np.pi * 25) ** 2])))
    return ct.ss(system.A, system.B, system.C, [[0.3]], inputs=["a1"], outputs=["u"])


def discrete_response(system, frequency_hz):
    z = np.exp(2j * np.pi * np.asarray(frequency_hz) / FS)
    return np.asarray(system(z, squeeze=False))


def continuous_response(system, frequency_hz):
    return np.asarray(system(2j * np.pi * np.asarray(frequency_hz), squeeze=False))


@pytest.mark.parametrize("make", ["chapter_8", "lead_lag"])
def test_tustin_is_scipy_bilinear(make, request):
    system = request.getfixturevalue("chapter_8") if make == "chapter_8" else lead_lag()
    ours = tustin(system, FS)
    a, b, c, d, dt = scipy.signal.cont2discrete((system.A, system.B, system.C, system.D), 1 / FS, method="bilinear")
    for mine, theirs in zip((ours.A, ours.B, ours.C, ours.D), (a, b, c, d)):
        np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=1e-12 * np.max(np.abs(theirs)))
    assert ours.dt == pytest.approx(dt)
    assert ours.input_labels == system.input_labels and ours.output_labels == system.output_labels


@pytest.mark.parametrize("make", ["chapter_8", "lead_lag"])
def test_static_gain_is_kept(make, request):
    """z = 1 maps to s = 0: the discrete DC gain is the continuous one."""
    system = request.getfixturevalue("chapter_8") if make == "chapter_8" else lead_lag()
    for prewarp in (None, 25.0):
        discrete = tustin(system, FS, prewarp)
        np.testing.assert_allclose(discrete_response(discrete, [0.0]), continuous_response(system, [0.0]),
                                   rtol=1e-9, atol=1e-12 * np.abs(continuous_response(system, [0.0])).max())


def test_low_frequency_response_matches_within_the_warping():
    """Tustin evaluates the continuous response at ω_c = (2/T) tan(ωT/2): the error at f ≪ fs is
    that of the frequency shift, (ωT)²/12 relative, so it is exact to that order."""
    system = lead_lag()
    discrete = tustin(system, FS)
    frequency = np.array([0.5, 1.0, 2.0, 5.0, 10.0])
    warped = FS / np.pi * np.tan(np.pi * frequency / FS)
    np.testing.assert_allclose(discrete_response(discrete, frequency), continuous_response(system, warped),
                               rtol=1e-10)
    error = np.abs(discrete_response(discrete, frequency) / continuous_response(system, frequency) - 1)
    assert np.all(error[0, 0] < 0.05) and error[0, 0, 0] < error[0, 0, -1]


def test_prewarping_is_exact_at_its_frequency(chapter_8):
    for system in (lead_lag(), chapter_8):
        for prewarp in (25.0, 120.0):
            discrete = tustin(system, FS, prewarp)
            np.testing.assert_allclose(discrete_response(discrete, [prewarp]), continuous_response(system, [prewarp]),
                                       rtol=1e-9)
            plain = tustin(system, FS)
            before = np.abs(discrete_response(plain, [prewarp]) / continuous_response(system, [prewarp]) - 1).max()
            assert before > 1e-4  # without pre-warping it is not exact there


def test_prewarping_agrees_with_python_control():
    system = lead_lag()
    ours = tustin(system, FS, 60.0)
    theirs = ct.sample_system(system, 1 / FS, method="bilinear", prewarp_frequency=2 * np.pi * 60.0)
    frequency = np.linspace(1.0, 400.0, 50)
    np.testing.assert_allclose(discrete_response(ours, frequency), discrete_response(theirs, frequency), rtol=1e-9)


def test_tustin_refuses_what_it_cannot_map():
    system = lead_lag()
    with pytest.raises(InputError) as error:
        tustin(tustin(system, FS), FS)
    assert error.value.field == "system"
    with pytest.raises(InputError) as error:
        tustin(system, FS, prewarp_hz=600.0)
    assert error.value.field == "prewarp_hz"
    with pytest.raises(InputError) as error:
        tustin(system, -1.0)
    assert error.value.field == "fs"
    with pytest.raises(InputError) as error:
        tustin("not a system", FS)
    assert error.value.field == "system"
