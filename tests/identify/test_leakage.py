"""The leakage of a Hann-windowed H1 estimate, modelled exactly (aseismic.identify.leakage)."""

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from aseismic.identify.leakage import hann_pole_basis


@pytest.fixture(scope="module")
def autocorrelation():
    """The Hann window's normalized autocorrelation on u = τ/T, numerically (lags of 1/800)."""
    t = np.arange(80001) / 80000
    w = np.sin(np.pi * t) ** 2
    energy = scipy.integrate.trapezoid(w * w, t)
    u = np.arange(801) / 800
    return u, np.array([scipy.integrate.trapezoid(w[:w.size - 100 * k] * w[100 * k:], t[:w.size - 100 * k]) / energy
                        for k in range(u.size)])


@pytest.mark.parametrize("beta", [-0.3 + 0.2j, -0.05 + 3.0j, -2.0 - 7.0j, -40.0 + 1.0j, -1e-4 + 1e-4j])
def test_the_closed_form_is_the_tapered_transform(autocorrelation, beta):
    """T ∫₀¹ ρ(u) e^{βu} du by quadrature, β = (p - s) T, on both sides of the series' switch."""
    length, s = 25.0, 2j * np.pi * 3.0
    pole = s + beta / length
    u, rho = autocorrelation
    expected = length * scipy.integrate.simpson(rho * np.exp(beta * u), x=u)
    found, _ = hann_pole_basis(np.array([s]), np.array([pole]), length)
    assert found[0, 0] == pytest.approx(expected, rel=1e-6, abs=1e-9 * length)


def test_the_derivative_is_the_derivative_in_the_pole():
    s = 2j * np.pi * np.linspace(2.9, 3.1, 5)
    pole = np.array([-0.04 + 2j * np.pi * 3.0])
    step = 1e-6
    basis, derivative = hann_pole_basis(s, pole, 20.0)
    ahead, _ = hann_pole_basis(s, pole + step, 20.0)
    behind, _ = hann_pole_basis(s, pole - step, 20.0)
    np.testing.assert_allclose(derivative, (ahead - behind) / (2 * step), rtol=1e-6)


def test_a_long_window_reads_the_pole_itself():
    """Far from the pole (many lines of it) the window's leakage is negligible."""
    s = 2j * np.pi * np.array([1.0, 5.0])
    pole = np.array([-0.5 + 2j * np.pi * 3.0])
    basis, derivative = hann_pole_basis(s, pole, 200.0)
    np.testing.assert_allclose(basis[:, 0], 1.0 / (s - pole[0]), rtol=1e-3)
    np.testing.assert_allclose(derivative[:, 0], 1.0 / (s - pole[0]) ** 2, rtol=1e-2)


def test_an_h1_estimate_of_a_lightly_damped_mode_reads_the_tapered_model():
    """A 0.2 % mode at 3 Hz (half-power band 0.012 Hz) measured with 0.05 Hz lines: the estimate
    follows the tapered model across the resonance; the model itself is 4× higher at the peak."""
    f0, zeta, fs, length = 3.0, 0.002, 64.0, 20.0
    omega = 2 * np.pi * f0
    pole = -zeta * omega + 1j * omega * np.sqrt(1 - zeta**2)
    residue = 1.0 / (pole - pole.conjugate())  # of 1 / (s² + 2ζωs + ω²)
    system = scipy.signal.cont2discrete(([1.0], [1.0, 2 * zeta * omega, omega**2]), 1 / fs, method="zoh")
    noise = np.random.default_rng(3).standard_normal(int(fs * 4000))
    response = scipy.signal.lfilter(system[0].ravel(), system[1], noise)
    segment = int(fs * length)
    options = dict(fs=fs, window="hann", nperseg=segment, noverlap=segment // 2)
    frequency, cross = scipy.signal.csd(noise, response, **options)
    _, auto = scipy.signal.welch(noise, **options)
    lines = (frequency > 2.8) & (frequency < 3.2)
    s = 2j * np.pi * frequency[lines]
    estimate = (cross / auto)[lines]
    exact = residue / (s - pole) + residue.conjugate() / (s - pole.conjugate())
    g, _ = hann_pole_basis(s, np.array([pole, pole.conjugate()]), length)
    tapered = residue * g[:, 0] + residue.conjugate() * g[:, 1]
    np.testing.assert_allclose(np.abs(estimate), np.abs(tapered), rtol=0.08)
    peak = np.argmax(np.abs(exact))
    assert np.abs(exact[peak]) > 4 * np.abs(estimate[peak])
