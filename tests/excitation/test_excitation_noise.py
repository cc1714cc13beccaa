"""band_limited_white_noise: exact rms, nothing outside the band, determinism, validation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aseismic.errors import InputError
from aseismic.excitation import GroundMotion, band_limited_white_noise


def spectrum_outside_to_inside(record, band):
    amplitude = np.abs(np.fft.rfft(record.acceleration))
    frequencies = np.fft.rfftfreq(len(record), record.dt)
    inside = (frequencies >= band[0]) & (frequencies <= band[1]) & (frequencies > 0)
    return amplitude[~inside].max() / amplitude[inside].max()


def test_rms_band_and_provenance():
    record = band_limited_white_noise(20.0, 0.005, 0.8, (1.0, 25.0), seed=7)
    assert isinstance(record, GroundMotion)
    assert record.name == "white-noise"
    assert len(record) == 4001
    assert record.duration == pytest.approx(20.0)
    assert np.sqrt(np.mean(record.acceleration**2)) == pytest.approx(0.8, rel=1e-12)
    assert abs(record.acceleration.mean()) < 1e-12
    assert spectrum_outside_to_inside(record, (1.0, 25.0)) < 1e-12
    assert record.provenance["seed"] == 7
    assert record.provenance["band_hz"] == (1.0, 25.0)


def test_energy_spread_over_the_band():
    record = band_limited_white_noise(100.0, 0.01, 1.0, (0.0, 50.0), seed=3)
    power = np.abs(np.fft.rfft(record.acceleration))[1:] ** 2
    halves = np.array_split(power, 2)
    assert halves[0].sum() / halves[1].sum() == pytest.approx(1.0, abs=0.1)  # white: flat


@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.0, 0.9),
    st.floats(0.05, 1.0),
    st.floats(1e-3, 1e3),
    st.integers(0, 2**32),
)
def test_any_band(lo_fraction, width_fraction, rms, seed):
    dt = 0.01
    nyquist = 0.5 / dt
    f_lo = lo_fraction * nyquist
    f_hi = min(nyquist, f_lo + width_fraction * (nyquist - f_lo) + 0.5)
    record = band_limited_white_noise(8.0, dt, rms, (f_lo, f_hi), seed)
    assert np.sqrt(np.mean(record.acceleration**2)) == pytest.approx(rms, rel=1e-10)
    if f_lo > 0 or f_hi < nyquist:
        assert spectrum_outside_to_inside(record, (f_lo, f_hi)) < 1e-10


def test_deterministic_for_a_seed():
    make = lambda seed: band_limited_white_noise(5.0, 0.01, 1.0, (0.5, 20.0), seed)  # noqa: E731
    assert make(11) == make(11)
    assert not np.array_equal(make(11).acceleration, make(12).acceleration)


def test_name_keyword():
    record = band_limited_white_noise(1.0, 0.01, 1.0, (1.0, 10.0), 0, name="ambient")
    assert record.name == "ambient"


@pytest.mark.parametrize(
    "arguments, field",
    [
        ((0.0, 0.01, 1.0, (1, 10), 0), "duration"),
        ((-5.0, 0.01, 1.0, (1, 10), 0), "duration"),
        ((0.001, 0.01, 1.0, (1, 10), 0), "duration"),
        ((5.0, 0.0, 1.0, (1, 10), 0), "dt"),
        ((5.0, np.nan, 1.0, (1, 10), 0), "dt"),
        ((5.0, 0.01, 0.0, (1, 10), 0), "rms"),
        ((5.0, 0.01, -1.0, (1, 10), 0), "rms"),
        ((5.0, 0.01, 1.0, (10, 1), 0), "band"),
        ((5.0, 0.01, 1.0, (5, 5), 0), "band"),
        ((5.0, 0.01, 1.0, (-1, 10), 0), "band"),
        ((5.0, 0.01, 1.0, (1, 51), 0), "band"),
        ((5.0, 0.01, 1.0, (1, np.inf), 0), "band"),
        ((5.0, 0.01, 1.0, 10.0, 0), "band"),
        ((5.0, 0.01, 1.0, (1, 2, 3), 0), "band"),
        ((5.0, 0.01, 1.0, ("a", 3), 0), "band"),
        ((5.0, 0.01, 1.0, (1.01, 1.1), 0), "band"),  # no grid frequency in (1.01, 1.1) Hz at 0.2 Hz
        ((5.0, 0.01, 1.0, (1, 10), 1.5), "seed"),
        ((5.0, 0.01, 1.0, (1, 10), None), "seed"),
        ((5.0, 0.01, 1.0, (1, 10), -1), "seed"),
        ((5.0, 0.01, 1.0, (1, 10), True), "seed"),
    ],
)
def test_refusals(arguments, field):
    with pytest.raises(InputError) as error:
        band_limited_white_noise(*arguments)
    assert error.value.field == field
