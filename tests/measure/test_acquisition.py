"""Acquisition effects: quantization, phase-matched anti-aliasing, multiplexing bias, the
periodic response against an ODE solution."""

import control as ct
import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.lab import periodic_response
from aseismic.measure import (
    AntiAliasFilter,
    acquire,
    dynamic_range_db,
    estimate_transfer,
    multiplex_phase_bias,
    quantize,
)
from aseismic.measured import TestRecord


def test_quantization_error_is_within_half_a_step():
    x = np.linspace(-0.999, 0.999, 10001)
    for bits in (8, 12, 16):
        q = quantize(x, 1.0, bits=bits)
        step = 2.0 / 2**bits
        assert np.max(np.abs(q - x)) <= step / 2 + 1e-15
    assert len(np.unique(quantize(x, 1.0, bits=8))) == 256
    assert [round(dynamic_range_db(b)) for b in (8, 12, 16)] == [48, 72, 96]


def test_quantization_clips_and_needs_one_resolution():
    assert quantize([5.0, -5.0], 1.0, levels=4).tolist() == [0.75, -0.75]
    with pytest.raises(InputError) as error:
        quantize([0.0], 1.0)
    assert error.value.field == "bits"


def test_elliptic_filter_meets_the_xfm82_figures():
    filt = AntiAliasFilter(100.0)
    pass_band = np.abs(filt.response(np.linspace(1, 90, 200), 4096.0))
    assert np.max(np.abs(20 * np.log10(pass_band))) < 0.0011
    assert 20 * np.log10(np.max(np.abs(filt.response(np.linspace(200, 2000, 400), 4096.0)))) < -89.9


def signals(seed=3, n=2**17, fs=1024.0):
    u = band_limited_white_noise((n - 1) / fs, 1 / fs, 1.0, (0.0, 50.0), seed=seed).acceleration
    system = ct.tf([100.0], [1.0, 6.0, 100.0])  # 1.59 Hz, 30 % damping: decays well within a segment
    y = periodic_response(ct.ss(system), u, fs)[0]
    return u, y, system, fs


def test_matched_filters_leave_the_transfer_function_unbiased_and_multiplexing_shifts_its_phase():
    u, y, system, fs = signals()
    filt = AntiAliasFilter(60.0)
    results = {}
    for skew in (0.0, 1e-3):
        sampled = acquire({"u": u, "y": y}, fs, 256.0, filt, bits=None, skew=skew)
        record = TestRecord("t", 256.0, "u", sampled)
        results[skew] = estimate_transfer(record, ["y"], averages=16, overlap=0.5)
    h = results[0.0]
    f = h.frequency
    band = (f > 0.5) & (f < 20)
    truth = ct.frequency_response(system, 2 * np.pi * f[band]).complex.ravel()
    error = h["y"][band] / truth - 1.0  # leakage of 15 s segments with a 0.33 s decay: random, ~1 %
    assert np.sqrt(np.mean(np.abs(error) ** 2)) < 0.01 and np.max(np.abs(error)) < 0.05
    bias = np.angle(results[1e-3]["y"][band] / h["y"][band], deg=True)
    np.testing.assert_allclose(bias, multiplex_phase_bias(f[band], 1e-3), atol=0.5)
    assert np.max(bias) > 5.0  # 7.2 degrees at 20 Hz for a 1 ms skew


def test_periodic_response_is_the_ode_solution_after_the_transient():
    u, y, system, fs = signals(n=4096)
    two_periods = np.concatenate([u, u])
    time = np.arange(two_periods.size) / fs
    _, reference = ct.forced_response(ct.ss(system), time, two_periods)
    np.testing.assert_allclose(reference[u.size:], y, atol=1e-3 * np.max(np.abs(y)))


def test_acquire_needs_an_integer_rate_ratio():
    with pytest.raises(InputError) as error:
        acquire({"u": np.ones(100)}, 1000.0, 300.0)
    assert error.value.field == "analog_fs"


def test_acquire_quantizes_to_the_range():
    sampled = acquire({"u": np.sin(np.linspace(0, 20, 800))}, 400.0, 100.0, bits=4)["u"]
    assert len(np.unique(sampled)) <= 16
