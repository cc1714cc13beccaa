"""Closed-loop analysis: interconnection by name (against control.interconnect), Lyapunov rms against
closed forms and quadrature, loop gain (eq. 2.47) and its −5 dB criterion, modal damping."""

import control as ct
import numpy as np
import pytest
from scipy.integrate import quad

from aseismic.actuators import model_1, model_2
from aseismic.design import H2Problem, close_loop, h2_design, is_stable, loop_gain, modal_properties, rms_response
from aseismic.dissertation.chapter_3.actuators import seed_actuator, seed_mass_driver, seed_mass_driver_building
from aseismic.errors import DesignError, InputError

OMEGA, ZETA, S0 = 2 * np.pi * 4.0, 0.02, 3e-4


def sdof():
    a = [[0.0, 1.0], [-OMEGA**2, -2 * ZETA * OMEGA]]
    return ct.ss(a, [[0.0], [-1.0]], [[1.0, 0.0], [0.0, 1.0], a[1]], [[0.0], [0.0], [0.0]], inputs=["xg_dd"],
                 outputs=["x", "v", "a"])


@pytest.fixture(scope="module")
def driver():
    plant = model_2(seed_mass_driver().mechanism(seed_mass_driver_building()), seed_actuator())
    problem = H2Problem(plant, "u", "xg_dd", ["x1", "xp", "a1", "a2", "f"], {"a1": 1.0}, control_weight=1.0,
                        relative_weight=5.0, noise={"f": 3e4})
    return plant, h2_design(problem).controller


def test_sdof_rms_is_the_closed_form():
    """Two-sided S0: σx² = πS0/(2ζω³), σv² = πS0/(2ζω)."""
    rms = rms_response(sdof(), disturbance="xg_dd", spectral_density=S0)
    assert rms["x"] == pytest.approx(np.sqrt(np.pi * S0 / (2 * ZETA * OMEGA**3)), rel=1e-10)
    assert rms["v"] == pytest.approx(np.sqrt(np.pi * S0 / (2 * ZETA * OMEGA)), rel=1e-10)


def test_closed_loop_rms_is_the_integral_of_the_spectrum():
    plant = model_1(seed_mass_driver().mechanism(seed_mass_driver_building()), seed_actuator())
    problem = H2Problem(plant, "u", "xg_dd", ["x1", "xp", "a1", "a2", "f"], {"a1": 1.0}, control_weight=1.0,
                        relative_weight=5.0, noise={"f": 3e4})
    system = close_loop(plant, h2_design(problem).controller)
    rms = rms_response(system, disturbance="xg_dd", spectral_density=S0, outputs=["x1", "f"])
    row = [system.output_labels.index(name) for name in ("x1", "f")]
    column = system.input_labels.index("xg_dd")

    def density(omega, i):
        return S0 * abs(system.frequency_response([omega], squeeze=False).complex[row[i], column, 0]) ** 2

    for i, name in enumerate(("x1", "f")):
        integral = 2 * sum(quad(density, lo, hi, args=(i,), limit=400)[0]
                           for lo, hi in [(0, 30), (30, 60), (60, 300), (300, 3e3), (3e3, 3e4)])
        assert rms[name] == pytest.approx(np.sqrt(integral), rel=1e-4)


def test_close_loop_is_control_interconnect(driver):
    """Model 2 has command feedthrough to the measurements; the controller is strictly proper."""
    plant, controller = driver
    ours = close_loop(plant, controller)
    reference = ct.interconnect([plant, controller], inplist=["xg_dd"], outlist=plant.output_labels + ["u"])
    omega = np.array([1.0, 40.0, 300.0])
    np.testing.assert_allclose(ours.frequency_response(omega, squeeze=False).complex,
                               reference.frequency_response(omega, squeeze=False).complex, rtol=1e-8)
    assert ours.input_labels == ["xg_dd"] and ours.output_labels[-1] == "u"


def test_close_loop_solves_the_algebraic_loop():
    """Plant y = x + 2w + 3u (ẋ = −x + u), static controller u = 0.1 y: u = 0.1(x + 2w)/(1 − 0.3)."""
    plant = ct.ss([[-1.0]], [[0.0, 1.0]], [[1.0]], [[2.0, 3.0]], inputs=["w", "u"], outputs=["y"])
    controller = ct.ss([], [], [], [[0.1]], inputs=["y"], outputs=["u"])
    closed = close_loop(plant, controller)
    gain = 0.1 / 0.7
    np.testing.assert_allclose(closed.A, [[-1.0 + gain]], rtol=1e-12)
    np.testing.assert_allclose(closed.B, [[2 * gain]], rtol=1e-12)
    np.testing.assert_allclose(closed.D, [[2 + 3 * 2 * gain], [2 * gain]], rtol=1e-12)


def test_loop_gain_is_controller_times_plant(driver):
    plant, controller = driver
    frequency = np.array([1.0, 7.0, 50.0])
    loop = loop_gain(plant, controller, frequency)
    omega = 2 * np.pi * frequency
    p_yu = plant.frequency_response(omega, squeeze=False).complex[[plant.output_labels.index(n) for n in
                                                                    controller.input_labels], 1]
    k = controller.frequency_response(omega, squeeze=False).complex[0]
    np.testing.assert_allclose(loop.response, np.sum(k * p_yu, axis=0), rtol=1e-10)


def test_roll_off_criterion_on_a_low_pass_loop():
    """A loop gain of 2/(s/ω0 + 1): 20 log10(2/√(1 + (f/f0)²)) = −5 dB at f = f0 √(4·10^0.5 − 1)."""
    f0 = 10.0
    plant = ct.ss([[-2 * np.pi * f0]], [[2 * np.pi * f0]], [[1.0]], [[0.0]], inputs=["u"], outputs=["y"])
    controller = ct.ss([], [], [], [[2.0]], inputs=["y"], outputs=["u"])
    loop = loop_gain(plant, controller, np.logspace(0, 3, 3001))
    crossing = f0 * np.sqrt(4 * 10**0.5 - 1)
    assert loop.last_frequency_above(-5.0) == pytest.approx(crossing, rel=3e-3)
    assert loop.rolls_off(above_hz=1.01 * crossing) and not loop.rolls_off(above_hz=0.9 * crossing)


def test_modal_properties_of_an_oscillator():
    modes = modal_properties(sdof())
    np.testing.assert_allclose(modes.frequency_hz, [4.0], rtol=1e-12)
    np.testing.assert_allclose(modes.damping_ratio, [ZETA], rtol=1e-12)


def test_analysis_errors_are_named():
    with pytest.raises(InputError) as error:
        rms_response(sdof(), disturbance="xg_dd", spectral_density=0.0)
    assert error.value.field == "spectral_density"
    unstable = ct.ss([[1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["xg_dd"], outputs=["y"])
    assert not is_stable(unstable)
    with pytest.raises(DesignError) as error:  # an unstable loop is a design's fault, not the input's
        rms_response(unstable, disturbance="xg_dd", spectral_density=1.0)
    assert error.value.field == "system"
    direct = ct.ss([[-1.0]], [[1.0]], [[1.0]], [[1.0]], inputs=["xg_dd"], outputs=["y"])
    with pytest.raises(InputError) as error:
        rms_response(direct, disturbance="xg_dd", spectral_density=1.0)
    assert error.value.field == "outputs"
    with pytest.raises(InputError) as error:
        close_loop(sdof(), ct.ss([], [], [], [[1.0]], inputs=["nope"], outputs=["xg_dd"]))
    assert error.value.field == "controller inputs"
