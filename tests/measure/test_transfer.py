"""H1 estimates: against a known system, the averaging arithmetic, and bad input."""

import control as ct
import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.lab import periodic_response
from aseismic.measure import estimate_transfer, segment_length
from aseismic.measured import TestRecord


def test_segment_length_covers_the_record():
    assert segment_length(1000, 10) == 100
    assert segment_length(1100, 10, overlap=0.5) == 200  # 10 segments stepping by 100


def sdof_record(n=2**16, fs=256.0, noise=0.0):
    u = band_limited_white_noise((n - 1) / fs, 1 / fs, 1.0, (0.0, 50.0), seed=5).acceleration
    system = ct.ss(ct.tf([4.0, 400.0], [1.0, 4.0, 400.0]))
    y = periodic_response(system, u, fs)[0]
    y2 = 2.0 * y + noise * np.random.default_rng(2).standard_normal(n)
    return TestRecord("t", fs, "u", {"u": u, "y": y, "y2": y2}), system


def test_h1_matches_the_system_for_every_output():
    record, system = sdof_record(noise=0.5)
    h = estimate_transfer(record, averages=16, overlap=0.5)
    assert h.outputs == ("y", "y2") and h.averages == 16
    band = (h.frequency > 0.5) & (h.frequency < 10)
    truth = ct.frequency_response(system, 2 * np.pi * h.frequency[band]).complex.ravel()
    error = h["y"][band] / truth - 1.0  # leakage of 15 s segments with a 0.5 s decay: random, ~1 %
    assert np.sqrt(np.mean(np.abs(error) ** 2)) < 0.015 and np.max(np.abs(error)) < 0.06
    assert np.median(h.coherence[0, band]) > 0.9999 and np.min(h.coherence[0, band]) > 0.99  # leakage only
    assert np.median(h.coherence[1, band]) < np.median(h.coherence[0, band])  # noise lowers coherence
    np.testing.assert_allclose(np.median(np.abs(h["y2"][band] / truth)), 2.0, rtol=0.02)


def test_too_short_a_record_for_the_segments_is_an_error():
    record, _ = sdof_record(n=64)
    with pytest.raises(InputError) as error:
        estimate_transfer(record, averages=20)
    assert error.value.field == "averages" and "fewer samples than one averaging segment" in str(error.value)
    with pytest.raises(InputError) as error:
        estimate_transfer(record, segment=128)
    assert error.value.field == "segment"


def test_unknown_output_and_bad_overlap():
    record, _ = sdof_record(n=512)
    with pytest.raises(InputError):
        estimate_transfer(record, ["a9"], averages=2)
    with pytest.raises(InputError) as error:
        estimate_transfer(record, averages=2, overlap=1.0)
    assert error.value.field == "overlap"
