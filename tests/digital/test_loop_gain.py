"""The experimental loop gain (seed 2.4.5) of the chapter-8 LQG run as the DSP runs it (seed board
converters, anti-aliasing filters, 700 μs of latency and hold) against the analytical loop gain (2.47)."""

import numpy as np
import pytest

from aseismic.design import lqg_controller
from aseismic.digital import DigitalController, experimental_loop_gain
from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError, SimulationError
from aseismic.linear_systems import modal_properties
from aseismic.measure import AntiAliasFilter

FS = 1000.0
MEASUREMENTS = ["a1", "a2", "a3", "d1"]
FORCE_RMS = 50.0  # N of command noise
# Spans of the seed board's channels (a1, a2 on 16 bits; a3, d1, f on 12), about twice the peaks
# of this test; fc is the desired force of a very high-authority design (r = 1e-17).
SPANS = {"a1": 12.0, "a2": 8.0, "a3": 8.0, "d1": 1.5e-3, "f": 450.0}


@pytest.fixture(scope="module")
def plant():
    return three_story_mr_benchmark().state_space({"f": 1})


def design(plant, control_weight):
    return lqg_controller(plant, measurements=MEASUREMENTS, control="f", disturbance="xg_dd", weights={"a3": 1.0},
                          control_weight=control_weight, noise_ratio=50.0).controller


@pytest.fixture(scope="module")
def measured(plant):
    adc, dac = SEED_BOARD.converters(SPANS, {"fc": 2.5e9})
    controller = DigitalController(design(plant, 1e-17), fs=FS, adc=adc, dac=dac, latency=SEED_BOARD.latency(FS),
                                   antialias=AntiAliasFilter(400.0))
    return experimental_loop_gain(plant, controller, command="f", rms=FORCE_RMS, duration=128.0,
                                  band_hz=(0.0, 200.0), averages=4, overlap=0.5, seed=5)


def test_experimental_matches_analytical_below_40_hz(measured, plant):
    f, difference = measured.frequency_hz, np.abs(measured.difference_db)
    band = (f > 1.0) & (f <= 40.0)
    coherent = band & (measured.coherence > 0.99)
    print(f"1-40 Hz: median |Δ| {np.median(difference[band]):.3f} dB, 90th percentile "
          f"{np.percentile(difference[band], 90):.3f} dB, max {difference[band].max():.3f} dB; where coherence "
          f"> 0.99 ({coherent.sum() / band.sum():.1%} of the bins) max {difference[coherent].max():.3f} dB")
    assert np.median(difference[band]) < 0.1
    assert coherent.sum() > 0.95 * band.sum()
    assert difference[coherent].max() < 1.0
    # the bins that disagree by more sit on the lightly damped structural modes (H1 leakage)
    modes = modal_properties(plant).frequency_hz
    worst = f[band][np.argmax(difference[band])]
    assert np.min(np.abs(modes - worst)) < 0.2


def test_tustin_warping_explains_the_systematic_part(measured):
    """Tustin puts the continuous response of f_c = (fs/π) tan(π f/fs) at f: where the loop gain falls
    steeply (30–40 Hz) the discrete loop is lower by the slope times the shift."""
    f = measured.frequency_hz
    band = (f > 30.0) & (f <= 40.0)
    slope = np.gradient(measured.analytical.magnitude_db, f)
    shift = FS / np.pi * np.tan(np.pi * f / FS) - f
    predicted = slope * shift
    assert np.median(measured.difference_db[band]) == pytest.approx(np.median(predicted[band]), abs=0.05)


def test_the_five_db_criterion_reads_the_same(measured, plant):
    """The chapter-8 design never rolls off below −5 dB in the band, measured or analytical; a lower
    authority design (r = 1e-7) crosses −5 dB near 120 Hz, and the measured crossing agrees to the
    Tustin warping (pre-warping at the crossing removes most of the gap)."""
    assert measured.analytical.last_frequency_above(-5.0) == measured.experimental.last_frequency_above(-5.0) == 200.0
    crossings = {}
    for prewarp in (None, 120.0):
        controller = DigitalController(design(plant, 1e-7), fs=FS, latency=SEED_BOARD.latency(FS), prewarp_hz=prewarp)
        test = experimental_loop_gain(plant, controller, command="f", rms=FORCE_RMS, duration=32.0,
                                      band_hz=(0.0, 400.0), averages=4, overlap=0.5, seed=6)
        crossings[prewarp] = (test.analytical.last_frequency_above(-5.0), test.experimental.last_frequency_above(-5.0))
    print(f"-5 dB crossing (analytical, experimental) Hz: plain {crossings[None]}, prewarped {crossings[120.0]}")
    (analytical, plain), (_, prewarped) = crossings[None], crossings[120.0]
    assert 100.0 < analytical < 150.0
    assert abs(prewarped - analytical) < abs(plain - analytical) < 0.15 * analytical


def test_a_shut_off_during_the_test_is_an_error(plant):
    adc, dac = SEED_BOARD.converters(SPANS, {"fc": 1e6})  # far too small a D/A span
    controller = DigitalController(design(plant, 1e-17), fs=FS, adc=adc, dac=dac)
    with pytest.raises(SimulationError) as error:
        experimental_loop_gain(plant, controller, command="f", rms=FORCE_RMS, duration=4.0, averages=2)
    assert "saturation on fc" in str(error.value)


def test_inputs_are_validated(plant):
    controller = DigitalController(design(plant, 1e-17), fs=FS, latency=0.25e-3)
    with pytest.raises(InputError) as error:
        experimental_loop_gain(plant, controller, command="f", rms=1.0, duration=4.0, oversample=3)
    assert error.value.field == "oversample"
    with pytest.raises(InputError) as error:
        experimental_loop_gain(plant, controller, command="u", rms=1.0, duration=4.0)
    assert error.value.field == "command"
    with pytest.raises(InputError) as error:
        experimental_loop_gain(plant, "controller", rms=1.0, duration=4.0)
    assert error.value.field == "controller"


def test_a_nearly_defective_plant_is_simulated_as_the_plain_recursion_would():
    """Where Φ's eigenvectors are too ill-conditioned for the modal recursions, the fine-grid
    simulation convolves with the impulse response; it must give dlsim's state recursion."""
    import scipy.signal

    from aseismic.digital.loop_gain import _MODAL_CONDITION, _simulate_fine

    rotation = 0.999 * np.array([[np.cos(0.01), -np.sin(0.01)], [np.sin(0.01), np.cos(0.01)]])
    phi = np.block([[rotation, 1e-3 * np.eye(2)], [np.zeros((2, 2)), rotation + 1e-11 * np.eye(2)]])
    assert np.linalg.cond(np.linalg.eig(phi)[1]) > _MODAL_CONDITION
    gamma, c, d = np.array([0.0, 0.0, 0.0, 1.0]), np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0]]), np.zeros(2)
    w = np.random.default_rng(4).standard_normal(5000)
    _, expected, _ = scipy.signal.dlsim((phi, gamma[:, None], c, d[:, None], 1.0), w)
    found = _simulate_fine(phi, gamma, c, d, w)
    np.testing.assert_allclose(found, expected.T, atol=1e-11 * np.max(np.abs(expected)))
