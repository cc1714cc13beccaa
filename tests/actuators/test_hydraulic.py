"""The hydraulic actuator of eqs. 3.5–3.8 and 3.13–3.22: identified ratios, the force law, Model 2's limit."""

from dataclasses import replace

import numpy as np
import pytest

from aseismic.actuators import HydraulicActuator, model_1, model_2
from aseismic.dissertation.chapter_3.actuators import seed_actuator, seed_tendon_building, seed_tendons
from aseismic.errors import InputError
from aseismic.identify import frequency_response
from aseismic.units import INCH, LBF


@pytest.fixture(scope="module")
def actuator():
    return seed_actuator()


def test_identified_ratios_are_the_seeds(actuator):
    """k_qA/k_c = 12,500 lb/V (eq. 3.22), V/2βk_c = 0.015 s (eq. 3.21), A/k_q = 0.15 V·s/V at 1 V/in."""
    assert actuator.force_gain == pytest.approx(12_500 * LBF, rel=1e-12)
    assert actuator.time_constant == pytest.approx(0.015, rel=1e-12)
    assert actuator.velocity_damping == pytest.approx(0.15 * 12_500 * LBF / INCH, rel=1e-12)  # 1875 lb·s/in
    stiffness = actuator.gain * actuator.force_gain * actuator.position_feedback
    assert stiffness == pytest.approx(2.5 * 12_500 * LBF / INCH, rel=1e-12)  # 31,250 lb/in


def test_force_law_is_eq_3_7_with_the_servo_loop():
    actuator = replace(seed_actuator(), velocity_feedback=3.0, force_feedback=2e-6)
    u, x, v, f = 0.3, 2e-3, -0.05, 1.5e3
    a = actuator
    valve = a.gain * (u - a.position_feedback * x - a.velocity_feedback * v - a.force_feedback * f)
    expected = 2 * a.bulk_modulus / a.volume * (a.area * a.flow_gain * valve - a.flow_pressure * f - a.area**2 * v)
    law = a.force_rate()
    rate = law.command * u + law.displacement * x + law.velocity * v + law.force * f
    assert rate == pytest.approx(expected, rel=1e-12)


def test_incompressible_law_zeroes_the_force_rate(actuator):
    """Model 2's algebraic force (eq. 3.28) is where ḟ = 0."""
    u, x, v = 0.2, -1e-3, 0.03
    f = actuator.incompressible_force()
    force = f.command * u + f.displacement * x + f.velocity * v
    law = actuator.force_rate()
    rate = law.command * u + law.displacement * x + law.velocity * v + law.force * force
    assert rate == pytest.approx(0.0, abs=1e-12 * abs(law.force * force))


def test_piston_area_and_bulk_modulus_do_not_change_the_model(actuator):
    """Only the identified ratios enter the dynamics; A and β merely apportion them."""
    other = HydraulicActuator.from_identified(
        force_gain=actuator.force_gain, time_constant=0.015, area_over_flow_gain=0.15,
        displacement_gain=actuator.position_feedback, gain=2.5, area=5 * actuator.area, bulk_modulus=7e8)
    mechanism = seed_tendons().mechanism(seed_tendon_building())
    np.testing.assert_allclose(model_1(mechanism, other).A, model_1(mechanism, actuator).A, rtol=1e-12)
    np.testing.assert_allclose(model_1(mechanism, other).B, model_1(mechanism, actuator).B, rtol=1e-12)


def test_model_2_is_model_1_with_an_incompressible_fluid(actuator):
    """With the fluid volume shrunk 10⁴ times (τ_h → 1.5 µs), Model 1 tends to Model 2."""
    mechanism = seed_tendons().mechanism(seed_tendon_building())
    stiff = replace(actuator, volume=actuator.volume * 1e-4)
    omega = 2 * np.pi * np.array([0.5, 3.0, 4.5, 10.0, 50.0])
    full = model_1(mechanism, stiff).frequency_response(omega, squeeze=False).complex
    limit = model_2(mechanism, actuator).frequency_response(omega, squeeze=False).complex
    for output in ("xp", "x1", "a1", "f"):
        row = model_2(mechanism, actuator).output_labels.index(output)
        np.testing.assert_allclose(full[row, 1], limit[row, 1], rtol=2e-3)


@pytest.mark.parametrize("change, field", [(dict(area=-1.0), "actuator.area"), (dict(gain=0.0), "actuator.gain"),
                                           (dict(force_feedback=-1.0), "actuator.force_feedback"),
                                           (dict(valve_bandwidth_hz=-1.0), "actuator.valve_bandwidth_hz")])
def test_bad_actuator_parameters_are_named(actuator, change, field):
    with pytest.raises(InputError) as error:
        replace(actuator, **change)
    assert error.value.field == field


@pytest.mark.parametrize("option", ["valve_bandwidth_hz", "differentiator_hz"])
def test_a_lagged_actuator_has_no_force_law(actuator, option):
    """The spool and the differentiator are states: ḟ is no law in (u, x, ẋ, f)."""
    with pytest.raises(InputError) as error:
        replace(actuator, velocity_feedback=1.0, **{option: 100.0}).force_rate()
    assert error.value.field == f"actuator.{option}"


def test_a_fast_valve_and_differentiator_approach_the_ideal_model_1(actuator):
    """Model 1 with the spool lag and the analog differentiator tends to eq. 3.7's as their corners
    rise: the options add states, not other physics."""
    mechanism = seed_tendons().mechanism(seed_tendon_building())
    ideal = replace(actuator, velocity_feedback=2.0)
    lagged = replace(ideal, valve_bandwidth_hz=1e6, differentiator_hz=1e6)
    system = model_1(mechanism, lagged)
    assert system.state_labels[-3:] == ["spool", "f", "z"]
    hz = [1.0, 5.0, 20.0, 80.0]
    # the package's resolvent: python-control 0.10.2's own evaluation of this stiff system (poles near
    # 6e6 rad/s beside 10 rad/s) errs by 0.7 % in its smallest responses
    for name in system.input_labels:
        np.testing.assert_allclose(frequency_response(system, name, hz),
                                   frequency_response(model_1(mechanism, ideal), name, hz), rtol=1e-3)


def test_a_recalibrated_sensor_keeps_the_identified_ratios(actuator):
    """K_f and τ stay; the loop stiffness K_f γ α and C_a = K_f (A/k_q) α scale with α."""
    other = actuator.with_sensor_gain(3.0 * actuator.position_feedback)
    assert other.force_gain == pytest.approx(actuator.force_gain, rel=1e-12)
    assert other.time_constant == pytest.approx(actuator.time_constant, rel=1e-12)
    assert other.loop_stiffness == pytest.approx(3.0 * actuator.loop_stiffness, rel=1e-12)
    assert other.velocity_damping == pytest.approx(3.0 * actuator.velocity_damping, rel=1e-12)
