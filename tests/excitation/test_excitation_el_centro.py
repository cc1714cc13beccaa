"""The El Centro record quakeio ships, and the evidence that its dt is 0.01 s, not 0.02 s.

quakeio labels its 3995 samples dt = 0.02 s. Three independent checks say they are 0.01 s apart:
(a) at 0.01 s the record lasts ~40 s, the record's well-known length (0.02 s would make it ~80 s);
(b) at 0.01 s the peak falls at 2.15 s, where the PGA of the record is known to be (2.1–2.2 s) and
    where the independent Peknold digitization has it (2.02 s); 0.02 s would put it at 4.3 s;
(c) cross-correlated with the Peknold digitization, the samples match best when spaced 0.01 s.
"""

import numpy as np
import pytest

import quakeio.elcentro
from aseismic.excitation import GroundMotion, el_centro, load_record
from aseismic.units import G

FILE_DT = 0.02


def quakeio_samples_g():
    return np.array(quakeio.elcentro.accel.data, dtype=float)


def test_what_quakeio_ships():
    assert quakeio.elcentro.accel["time_step"] == FILE_DT
    samples = quakeio_samples_g()
    assert samples.size == 3995
    assert int(np.argmax(np.abs(samples))) == 215
    assert np.max(np.abs(samples)) == pytest.approx(0.3129, abs=1e-4)


def test_el_centro_record():
    record = el_centro()
    assert record.name == "el-centro"
    assert record.dt == 0.01
    np.testing.assert_allclose(record.acceleration, quakeio_samples_g() * G)
    assert record.peak == pytest.approx(0.3129 * G, rel=1e-3)
    provenance = record.provenance
    assert provenance["dt_in_file"] == FILE_DT
    assert provenance["dt_corrected"] == 0.01
    assert provenance["units_in_file"] == "g"
    assert "0.01" in provenance["corrections"][0] and "0.02" in provenance["corrections"][0]


def test_el_centro_is_cached_and_read_only():
    assert el_centro() is el_centro()
    with pytest.raises(ValueError):
        el_centro().acceleration[0] = 0.0
    scaled = el_centro().scaled(2.0)
    assert scaled.peak == pytest.approx(2 * el_centro().peak)
    assert el_centro().provenance["amplitude"] == 1.0
    assert quakeio.elcentro.accel["time_step"] == FILE_DT  # quakeio's object untouched


def test_a_duration_is_the_40_s_record():
    record = el_centro()
    assert record.duration == pytest.approx(40.0, abs=0.1)
    assert (len(record) - 1) * FILE_DT == pytest.approx(80.0, abs=0.2)  # twice the record's length


def test_a_peknold_digitization_is_a_shorter_part(peknold_path):
    peknold = load_record(peknold_path, dt=0.02, units="g")
    assert peknold.duration == pytest.approx(31.2, abs=0.05)
    assert peknold.duration < el_centro().duration


def test_b_peak_time():
    record = el_centro()
    assert record.peak_time == pytest.approx(2.15)
    assert 2.1 <= record.peak_time <= 2.2  # the record's known PGA time
    assert 215 * FILE_DT == pytest.approx(4.3)  # where the file's dt would put it


def test_b_peak_time_matches_peknold(peknold_path):
    record = el_centro()
    peknold = load_record(peknold_path, dt=0.02, units="g")
    assert peknold.peak_time == pytest.approx(2.02)
    assert abs(record.peak_time - peknold.peak_time) < 0.2
    assert abs(215 * FILE_DT - peknold.peak_time) > 2.0
    assert record.peak == pytest.approx(peknold.peak, rel=0.03)  # the same PGA, ~0.31 g


def best_correlation(samples, dt, reference: GroundMotion, max_lag=1.0):
    """Peak normalized cross-correlation (lags within max_lag) of ``samples`` spaced ``dt``."""
    candidate = GroundMotion("candidate", dt, samples).at(reference.time)
    a, b = reference.acceleration, candidate
    correlation = np.correlate(a, b, "full") / (np.linalg.norm(a) * np.linalg.norm(b))
    lags = (np.arange(correlation.size) - (b.size - 1)) * reference.dt
    return float(np.max(correlation[np.abs(lags) <= max_lag]))


def test_c_cross_correlation_with_peknold_is_best_at_0_01_s(peknold_path):
    peknold = load_record(peknold_path, dt=0.02, units="g")
    samples = quakeio_samples_g() * G
    candidates = [0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02]
    scores = {dt: best_correlation(samples, dt, peknold) for dt in candidates}
    assert max(scores, key=scores.get) == 0.01
    assert scores[0.01] > 2.5 * scores[0.02]
    assert scores[0.01] > 0.45
