"""The hydraulic actuator of eqs. 3.5–3.8 and 3.13–3.22: identified ratios, the force law, Model 2's limit."""

from dataclasses import replace

import numpy as np
import pytest

from aseismic.actuators import HydraulicActuator, model_1, model_2
from aseismic.dissertation.chapter_3.actuators import seed_actuator, seed_tendon
from aseismic.errors import InputError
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
    mechanism = seed_tendon().mechanism()
    np.testing.assert_allclose(model_1(mechanism, other).A, model_1(mechanism, actuator).A, rtol=1e-12)
    np.testing.assert_allclose(model_1(mechanism, other).B, model_1(mechanism, actuator).B, rtol=1e-12)


def test_model_2_is_model_1_with_an_incompressible_fluid(actuator):
    """With the fluid volume shrunk 10⁴ times (τ_h → 1.5 µs), Model 1 tends to Model 2."""
    mechanism = seed_tendon().mechanism()
    stiff = replace(actuator, volume=actuator.volume * 1e-4)
    omega = 2 * np.pi * np.array([0.5, 3.0, 4.5, 10.0, 50.0])
    full = model_1(mechanism, stiff).frequency_response(omega, squeeze=False).complex
    limit = model_2(mechanism, actuator).frequency_response(omega, squeeze=False).complex
    for output in ("xp", "x1", "a1", "f"):
        row = model_2(mechanism, actuator).output_labels.index(output)
        np.testing.assert_allclose(full[row, 1], limit[row, 1], rtol=2e-3)


@pytest.mark.parametrize("change, field", [(dict(area=-1.0), "area"), (dict(gain=0.0), "gain"),
                                           (dict(force_feedback=-1.0), "force_feedback")])
def test_bad_actuator_parameters_are_named(actuator, change, field):
    with pytest.raises(InputError) as error:
        replace(actuator, **change)
    assert error.value.field == field
