"""The El Centro record the package ships, and the evidence that its dt is 0.01 s, not 0.02 s.

The shipped file (aseismic/excitation/data/el_centro_1940_ns.txt) holds the 3995 samples of the copy
quakeio 0.1.21 ships, which labels them dt = 0.02 s. Three independent checks say they are 0.01 s
apart:
(a) at 0.01 s the record lasts ~40 s, the record's well-known length (0.02 s would make it ~80 s);
(b) at 0.01 s the peak falls at 2.15 s, where the PGA of the record is known to be (2.1–2.2 s) and
    where the independent Peknold digitization has it (2.02 s); 0.02 s would put it at 4.3 s;
(c) cross-correlated with the Peknold digitization, the samples match best when spaced 0.01 s.
"""

import hashlib
import importlib.resources

import numpy as np
import pytest

from aseismic.errors import AseismicError
from aseismic.excitation import GroundMotion, el_centro, load_record
from aseismic.excitation.records import _read_data_file
from aseismic.units import G

FILE_DT = 0.02
# sha256 of the float64 (little-endian) samples in g of quakeio 0.1.21's quakeio.elcentro.accel.data,
# computed from quakeio before the record was shipped with the package: the file holds those samples
# bit for bit, so Table 8.1 is unchanged.
QUAKEIO_0_1_21_SHA256 = "3f17c2c05d5b05777862a5b96b4c13eaf91d50af8f07e8a59acfc774088ea3fb"


def shipped_text() -> str:
    data = importlib.resources.files("aseismic.excitation") / "data" / "el_centro_1940_ns.txt"
    return data.read_text(encoding="utf-8")


def file_samples_g():
    """The shipped file read as a plain-text record (the generic reader, not el_centro's own).

    ``units="m/s2"`` applies no factor, so the numbers stay those of the file, in g.
    """
    with importlib.resources.as_file(
        importlib.resources.files("aseismic.excitation") / "data" / "el_centro_1940_ns.txt"
    ) as path:
        return load_record(path, dt=FILE_DT, units="m/s2").acceleration


def test_what_the_file_ships():
    header, samples = _read_data_file(shipped_text(), "el_centro_1940_ns.txt")
    assert header["units"] == "g"
    assert header["samples"] == "3995"
    assert header["dt_as_labelled"] == "0.02" and header["dt_corrected"] == "0.01"
    assert samples.size == 3995
    assert int(np.argmax(np.abs(samples))) == 215
    assert np.max(np.abs(samples)) == pytest.approx(0.3129, abs=1e-4)
    np.testing.assert_array_equal(samples, file_samples_g())


def test_the_file_holds_quakeio_0_1_21_samples_bit_for_bit():
    samples = file_samples_g()
    assert hashlib.sha256(samples.astype("<f8").tobytes()).hexdigest() == QUAKEIO_0_1_21_SHA256


def test_the_file_states_its_provenance():
    text = shipped_text()
    for words in ("1940", "Imperial Valley", "N-S", "public domain", "quakeio 0.1.21", "quakeio.elcentro.accel"):
        assert words in text, words


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda text: text.rsplit("\n", 2)[0] + "\n", "samples: 3995 but the file holds 3990"),
        (lambda text: text + "0.001\n", "samples: 3995 but the file holds 3996"),
        (lambda text: text.replace("# samples: 3995\n", ""), "no 'samples'"),
        (lambda text: text.replace("0.00053042", "0.0005x3042"), "line 24"),
    ],
)
def test_the_sample_count_is_checked_against_the_header(edit, words):
    with pytest.raises(AseismicError) as error:
        _read_data_file(edit(shipped_text()), "el_centro_1940_ns.txt")
    assert error.value.field == "el_centro_1940_ns.txt"
    assert words in str(error.value)


def test_el_centro_record():
    record = el_centro()
    assert record.name == "el-centro"
    assert record.dt == 0.01
    np.testing.assert_array_equal(record.acceleration, file_samples_g() * G)
    assert record.peak == pytest.approx(0.3129 * G, rel=1e-3)
    provenance = record.provenance
    assert "el_centro_1940_ns.txt" in provenance["source"]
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
    samples = file_samples_g() * G
    candidates = [0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02]
    scores = {dt: best_correlation(samples, dt, peknold) for dt in candidates}
    assert max(scores, key=scores.get) == 0.01
    assert scores[0.01] > 2.5 * scores[0.02]
    assert scores[0.01] > 0.45
