"""The identification plant is Model 1 of the actuators package: the same system as the hand
assembly it replaced, kept here (and only here) as the reference."""

import control as ct
import numpy as np
import pytest

from aseismic.actuators import ClosedLoopActuator, HydraulicActuator, active_bracing, model_1
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.lab import csi_bracing_plant
from aseismic.structures import ShearBuilding


def hand_assembled(building, floor, stiffness, time_constant, damping):
    """The former ``csi_bracing_plant``: the building's f input negated, one row for the force."""
    tau, k_a, c_a = time_constant, stiffness, damping
    structure = building.state_space({"f": floor})
    a_s, b_s, c_s, d_s = (np.asarray(m, float) for m in (structure.A, structure.B, structure.C, structure.D))
    n = a_s.shape[0]
    labels = list(structure.output_labels)
    drift, drift_rate = c_s[labels.index(f"d{floor}")], c_s[labels.index(f"d{floor}_dot")]
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = a_s
    a[:n, n] = -b_s[:, 1]
    a[n, :n] = -(k_a * drift + c_a * drift_rate) / tau
    a[n, n] = -1.0 / tau
    b = np.zeros((n + 1, 2))
    b[:n, 0] = b_s[:, 0]
    b[n, 1] = k_a / tau
    c = np.zeros((len(labels) + 1, n + 1))
    c[:-1, :n] = c_s
    c[:-1, n] = -d_s[:, 1]
    c[-1, n] = 1.0
    d = np.zeros((len(labels) + 1, 2))
    d[:-1, 0] = d_s[:, 0]
    return ct.ss(a, b, c, d, inputs=["xg_dd", "u"], outputs=[*labels, "f"],
                 states=[*structure.state_labels, "f"], name=f"{building.name}+actuator")


def chain(stories):
    mass = np.full(stories, 150.0)
    k = 8e5 * (np.diag([2.0] * (stories - 1) + [1.0]) - np.eye(stories, k=1) - np.eye(stories, k=-1))
    return ShearBuilding(mass, 1e-3 * k + 0.5 * np.diag(mass), k, name=f"{stories}-story")


CASES = {
    "defaults": (three_story_mr_benchmark(), 1, 1.0e5, 0.01, 1.5e3),
    "top-floor": (three_story_mr_benchmark(), 3, 2.0e5, 0.02, 5.0e2),
    "two-story": (chain(2), 2, 8e4, 0.008, 1.2e3),
    "four-story": (chain(4), 1, 8e4, 0.008, 1.2e3),
    "no-oil-damping": (chain(4), 3, 1.0e5, 0.01, 0.0),
}


@pytest.mark.parametrize("case", CASES)
def test_plant_is_the_former_hand_assembly(case):
    building, floor, stiffness, time_constant, damping = CASES[case]
    plant = csi_bracing_plant(building, floor, stiffness, time_constant, damping)
    reference = hand_assembled(building, floor, stiffness, time_constant, damping)
    assert plant.name == reference.name
    for labels in ("input_labels", "output_labels", "state_labels"):
        assert getattr(plant, labels) == getattr(reference, labels)
    for name in "ABCD":
        np.testing.assert_allclose(getattr(plant, name), getattr(reference, name), rtol=1e-12, atol=0)
    omega = 2 * np.pi * np.array([0.3, 2.0, 5.5, 16.0, 40.0, 150.0])
    response, expected = plant(1j * omega), reference(1j * omega)
    np.testing.assert_allclose(response, expected, rtol=1e-10, atol=1e-10 * np.abs(expected).max())
    poles, reference_poles = np.sort_complex(plant.poles()), np.sort_complex(reference.poles())
    np.testing.assert_allclose(poles, reference_poles, rtol=1e-10)


def test_defaults_and_checks_are_kept():
    building = three_story_mr_benchmark()
    assert np.array_equal(csi_bracing_plant(building).A, hand_assembled(building, 1, 1.0e5, 0.01, 1.5e3).A)
    for field, kwargs in (("time_constant", {"time_constant": 0.0}), ("stiffness", {"stiffness": -1.0}),
                          ("damping", {"damping": -1.0}), ("floor", {"floor": 4})):
        with pytest.raises(InputError) as caught:
            csi_bracing_plant(building, **kwargs)
        assert caught.value.field == field


def test_bracing_under_a_higher_floor_strokes_the_drift():
    """The brace on floor 1 pushes floor 2 up and floor 1 back; its stroke is d2 = x2 - x1."""
    building = three_story_mr_benchmark()
    mechanism = active_bracing(building, floor=2)
    assert (mechanism.stroke, mechanism.stroke_rate) == ("d2", "d2_dot")
    np.testing.assert_array_equal(mechanism.force, [-1.0, 1.0, 0.0])
    np.testing.assert_array_equal(mechanism.outputs["d2"][0], [-1.0, 1.0, 0.0])


def test_closed_loop_actuator_is_a_hydraulic_one_under_position_control():
    """k = γ k_q A/k_c, τ = V/(2βk_c), c = A²/k_c with α = 1 V/m give the same Model 1."""
    hydraulic = HydraulicActuator(area=2e-3, flow_gain=4e-3, flow_pressure=5e-11, bulk_modulus=1.4e9,
                                  volume=1.5e-4, gain=2.5, position_feedback=1.0)
    closed = ClosedLoopActuator(hydraulic.gain * hydraulic.force_gain, hydraulic.time_constant,
                                hydraulic.velocity_damping)
    mechanism = active_bracing(three_story_mr_benchmark())
    for name in "ABCD":
        np.testing.assert_allclose(getattr(model_1(mechanism, closed), name),
                                   getattr(model_1(mechanism, hydraulic), name), rtol=1e-12, atol=0)


def test_a_response_from_rest_is_the_oscillators_step_response():
    """A unit step into ẍ + 2ζω ẋ + ω² x = u from rest: x = (1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t))/ω²,
    exact (a constant's band-limited interpolation is the constant)."""
    from aseismic.lab.testbed import response_from_rest

    omega, zeta, fs = 2 * np.pi * 5.0, 0.02, 1000.0
    oscillator = ct.ss([[0.0, 1.0], [-omega**2, -2 * zeta * omega]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])
    t = np.arange(4000) / fs
    damped = omega * np.sqrt(1 - zeta**2)
    exact = (1 - np.exp(-zeta * omega * t) * (np.cos(damped * t) + zeta / np.sqrt(1 - zeta**2)
                                                * np.sin(damped * t))) / omega**2
    np.testing.assert_allclose(response_from_rest(oscillator, np.ones(t.size), fs)[0], exact, atol=1e-12 / omega**2)


def test_a_response_from_rest_settles_to_the_periodic_response():
    from aseismic.lab.testbed import periodic_response, response_from_rest

    lag = ct.ss([[-20.0]], [[20.0]], [[1.0]], [[0.0]])
    u = np.random.default_rng(1).standard_normal(2000)
    rest, steady = response_from_rest(lag, u, 100.0)[0], periodic_response(lag, u, 100.0)[0]
    assert abs(rest[0]) < 1e-12 < abs(steady[0])
    np.testing.assert_allclose(rest[500:], steady[500:], atol=1e-12)  # 5 s: e^{-100} of the start's state
    with pytest.raises(InputError) as error:
        response_from_rest(ct.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]]), u, 100.0)
    assert error.value.field == "system"
