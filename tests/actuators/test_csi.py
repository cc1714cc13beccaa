"""Configurations and Models 1/2/3 against the equations of motion (eqs. 3.23–3.52) and the CSI claims
of section 3.1: the structure's poles are zeros of G_fu and cancel in G_xu."""

from dataclasses import replace

import numpy as np
import pytest

from aseismic.actuators import (
    COMMAND,
    FORCE,
    Mechanism,
    Tendons,
    active_bracing,
    dc_force_gain,
    model_1,
    model_2,
    model_3,
)
from aseismic.dissertation.chapter_3.actuators import (
    seed_actuator,
    seed_mass_driver,
    seed_mass_driver_building,
    seed_tendon_building,
    seed_tendons,
)
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.structures import GROUND_INPUT, ShearBuilding, story_stiffness


@pytest.fixture(scope="module")
def actuator():
    return seed_actuator()


def _mechanisms():
    return {"bracing": active_bracing(three_story_mr_benchmark()), "tendon": _tendon_mechanism(),
            "mass-driver": seed_mass_driver().mechanism(seed_mass_driver_building())}


def _tendon_mechanism():
    return seed_tendons().mechanism(seed_tendon_building())


def _assert_same_roots(computed, expected, rtol):
    assert len(computed) == len(expected)
    for root in expected:
        assert np.min(np.abs(np.asarray(computed) - root)) <= rtol * abs(root), root


def _actuator_terms(actuator):
    tau, force_gain, gamma = actuator.time_constant, actuator.force_gain, actuator.gain
    return force_gain * gamma / tau, force_gain * gamma * actuator.position_feedback / tau, \
        actuator.velocity_damping / tau, 1 / tau


def test_tendon_model_1_is_eq_3_36_with_its_signs_restored(actuator):
    """z1 = [a ȧ x ẋ f]: eq. 3.36 printed every spring and damper term with a lost minus sign."""
    t, building = seed_tendons(), seed_tendon_building()
    (m,), (c,), (k,) = (np.ravel(x) for x in (building.mass, building.damping, building.stiffness))
    m0, k0, c0, cos = t.frame_mass, t.stiffness, t.damping, np.cos(t.angle)
    command, position, velocity, leak = _actuator_terms(actuator)
    expected = np.array([
        [0, 1, 0, 0, 0],
        [-k0 / m0, -c0 / m0, -k0 * cos / m0, -c0 * cos / m0, 1 / m0],
        [0, 0, 0, 1, 0],
        [-k0 * cos / m, -c0 * cos / m, -(k0 * cos**2 + k) / m, -(c0 * cos**2 + c) / m, 0],
        [-position, -velocity, 0, 0, -leak]])
    system = model_1(t.mechanism(building), actuator)
    order = [system.state_labels.index(s) for s in ("xp", "vp", "x1", "v1", "f")]
    np.testing.assert_allclose(np.asarray(system.A)[np.ix_(order, order)], expected, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.asarray(system.B)[order], [[0, 0], [-1, 0], [0, 0], [-1, 0], [0, command]],
                               rtol=1e-12)


def test_mass_driver_model_1_is_eq_3_46_with_its_signs_restored(actuator):
    """z1 = [x1 x2 ẋ1 ẋ2 f]; eq. 3.45's stroke feedback is A²(ẋ2 − ẋ1), a velocity."""
    d, b = seed_mass_driver(), seed_mass_driver_building()
    big, small, k1, k2, c1, c2 = b.mass[0, 0], d.moving_mass, b.stiffness[0, 0], d.stiffness, b.damping[0, 0], d.damping
    command, position, velocity, leak = _actuator_terms(actuator)
    expected = np.array([
        [0, 0, 1, 0, 0], [0, 0, 0, 1, 0],
        [-(k1 + k2) / big, k2 / big, -(c1 + c2) / big, c2 / big, -1 / big],
        [k2 / small, -k2 / small, c2 / small, -c2 / small, 1 / small],
        [position, -position, velocity, -velocity, -leak]])
    system = model_1(d.mechanism(b), actuator)
    np.testing.assert_allclose(system.A, expected, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.asarray(system.B)[:, 1], [0, 0, 0, 0, command], rtol=1e-12)


def test_mass_driver_model_2_is_eq_3_49_and_3_50(actuator):
    """d1 = Aγk_q/k_c and d2 = A²/k_c (per unit stroke at unity feedback) enter as extra stiffness and damping."""
    d, b = seed_mass_driver(), seed_mass_driver_building()
    big, small, k1, k2, c1 = b.mass[0, 0], d.moving_mass, b.stiffness[0, 0], d.stiffness, b.damping[0, 0]
    d1 = actuator.gain * actuator.force_gain * actuator.position_feedback
    d2 = actuator.velocity_damping
    system = model_2(d.mechanism(b), actuator)
    expected = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                         [-(k1 + k2 + d1) / big, (k2 + d1) / big, -(c1 + d2) / big, d2 / big],
                         [(k2 + d1) / small, -(k2 + d1) / small, d2 / small, -d2 / small]])
    np.testing.assert_allclose(system.A, expected, rtol=1e-12)
    u_gain = actuator.gain * actuator.force_gain
    rows = [system.output_labels.index(name) for name in ("a1", "a2", "f")]
    np.testing.assert_allclose(np.asarray(system.D)[rows, 1], [-u_gain / big, u_gain / small, u_gain], rtol=1e-12)


def test_bracing_model_1_pushes_floor_1_and_feeds_back_its_motion(actuator):
    """Eq. 3.26 with eq. 3.25's leakage and natural velocity feedback, which the printed matrix dropped."""
    building = three_story_mr_benchmark()
    system = model_1(active_bracing(building), actuator)
    command, position, velocity, leak = _actuator_terms(actuator)
    np.testing.assert_allclose(np.asarray(system.A)[-1], [-position, 0, 0, -velocity, 0, 0, -leak], rtol=1e-12)
    np.testing.assert_allclose(np.asarray(system.A)[3:6, -1], np.linalg.solve(building.mass, [1, 0, 0]), rtol=1e-12)


@pytest.mark.parametrize("name", ["bracing", "tendon", "mass-driver"])
def test_structure_poles_are_zeros_of_g_fu_and_cancel_in_g_xu(actuator, name):
    """Section 3.1: with the interaction path, the poles of the structure (the mechanism with the
    actuator removed) are zeros of G_fu, and G_xu = G_xf G_fu has none of them left."""
    mechanism = _mechanisms()[name]
    structure_poles = np.linalg.eigvals(np.asarray(mechanism.state_space().A))
    system = model_1(mechanism, actuator)
    fu_zeros = system[FORCE, COMMAND].zeros()
    for pole in structure_poles:
        assert np.min(np.abs(fu_zeros - pole)) < 1e-6 * abs(pole)
    xu_zeros = system[mechanism.stroke, COMMAND].zeros()
    xf_zeros = mechanism.state_space()[mechanism.stroke, FORCE].zeros()
    _assert_same_roots(xu_zeros, xf_zeros, rtol=1e-6)
    for pole in structure_poles:
        assert np.min(np.abs(xu_zeros - pole)) > 1e-3 * abs(pole)


def test_an_undamped_structure_takes_no_force_at_its_natural_frequencies(actuator):
    """Section 3.4: "the actuator cannot apply a force at the natural frequencies of an undamped structure"."""
    building = seed_mass_driver_building()
    undamped = ShearBuilding(building.mass, np.zeros((1, 1)), building.stiffness)
    mechanism = replace(seed_mass_driver(), damping=0.0).mechanism(undamped)
    omega = 2 * np.pi * mechanism.natural_frequencies_hz()
    g_fu = model_1(mechanism, actuator)[FORCE, COMMAND]
    at_resonance = np.abs(g_fu.frequency_response(omega).complex)
    beside = np.abs(g_fu.frequency_response(1.05 * omega).complex)
    assert np.all(at_resonance < 1e-6 * beside)


def test_tendons_pull_floor_1_of_any_shear_building():
    """Stretch s = xp + x1 cos θ: the tendons add c0 s s' and k0 s s' to the building below the frame's
    row; f0 = k0 s + c0 ṡ; holding the frame (xp = 0) leaves the building block (the grounded case)."""
    building = ShearBuilding(mass=[100.0, 80.0], damping=[[30.0, -10.0], [-10.0, 10.0]],
                             stiffness=story_stiffness([2e5, 1e5]))
    tendons = Tendons(stiffness=5e4, angle=0.5, frame_mass=4.0, damping=2.0)
    mechanism = tendons.mechanism(building)
    s = np.array([1.0, np.cos(0.5), 0.0])
    below = ((1, 0), (1, 0))
    assert mechanism.coordinates == ("xp", "x1", "x2") and mechanism.stroke == "xp"
    np.testing.assert_allclose(mechanism.mass, np.diag([4.0, 100.0, 80.0]))
    np.testing.assert_allclose(mechanism.stiffness, np.pad(building.stiffness, below) + 5e4 * np.outer(s, s))
    np.testing.assert_allclose(mechanism.damping, np.pad(building.damping, below) + 2.0 * np.outer(s, s))
    np.testing.assert_allclose(mechanism.force, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(np.concatenate(mechanism.outputs["f0"]), np.concatenate([5e4 * s, 2.0 * s]))
    grounded = tendons.grounded(building)
    np.testing.assert_allclose(grounded.stiffness, mechanism.stiffness[1:, 1:])
    np.testing.assert_allclose(grounded.damping, mechanism.damping[1:, 1:])
    np.testing.assert_allclose(tendons.stretch([0.01, 0.0], [0.0, 0.02]), [0.01, 0.02 * np.cos(0.5)])


def test_eq_3_17_with_position_velocity_and_force_feedback(actuator):
    """G_fu = γk_qG_h / (1 + sAG_hG_xf + δγk_qG_h + (α + ηs)γk_qG_hG_xf), G_xf of the mechanism."""
    looped = replace(actuator, position_feedback=20.0, velocity_feedback=0.4, force_feedback=3e-6)
    mechanism = _tendon_mechanism()
    s = 2j * np.pi * np.array([0.3, 2.0, 4.4, 15.0, 60.0])
    g_xf = mechanism.state_space()["xp", FORCE].frequency_response(s.imag).complex
    kq_gh = looped.force_gain / (looped.time_constant * s + 1)
    a_gh = looped.velocity_damping / (looped.time_constant * s + 1)  # A·G_h = (A²/k_c)/(τs + 1)
    gamma, alpha, eta, delta = looped.gain, looped.position_feedback, looped.velocity_feedback, looped.force_feedback
    expected = gamma * kq_gh / (1 + s * a_gh * g_xf + delta * gamma * kq_gh + (alpha + eta * s) * gamma * kq_gh * g_xf)
    computed = model_1(mechanism, looped)[FORCE, COMMAND].frequency_response(s.imag).complex
    np.testing.assert_allclose(computed, expected, rtol=1e-6)  # state entries up to 1e9: 1e-7 is rounding


def test_tendon_actuator_pole_pair_near_90_hz_and_zeros_at_the_grounded_structure(actuator):
    """Fig. 3.11: a complex pole pair at about 90 Hz from the position loop; the poles of the
    structure with the tendons grounded are zeros of G_au."""
    tendons, building = seed_tendons(), seed_tendon_building()
    system = model_1(tendons.mechanism(building), actuator)
    poles = np.linalg.eigvals(np.asarray(system.A))
    fastest = poles[np.argmax(np.abs(poles))]
    assert abs(fastest.imag) > 0 and 85 < abs(fastest) / (2 * np.pi) < 95
    grounded = np.linalg.eigvals(np.asarray(tendons.grounded(building).state_space().A))
    zeros = system["xp", COMMAND].zeros()
    for pole in grounded:
        assert np.min(np.abs(zeros - pole)) < 1e-6 * abs(pole)


def test_tendon_force_and_actuator_force_are_out_of_phase_above_the_frame_mode(actuator):
    """Fig. 3.12: in phase at low frequency, 180° apart above about 23 Hz (the frame on its tendons)."""
    system = model_1(_tendon_mechanism(), actuator)
    omega = 2 * np.pi * np.array([0.5, 30.0, 60.0])
    ratio = system["f0", COMMAND].frequency_response(omega).complex / system[FORCE, COMMAND].frequency_response(
        omega).complex
    assert abs(np.degrees(np.angle(ratio[0]))) < 1.0
    np.testing.assert_allclose(np.abs(np.degrees(np.angle(ratio[1:]))), 180.0, atol=1.0)
    frame = np.sqrt(seed_tendons().stiffness / seed_tendons().frame_mass) / (2 * np.pi)
    assert 22.0 < frame < 24.0


def test_model_3_is_a_constant_gain_equal_to_model_1s_static_gain(actuator):
    """K0 = DC G_fu; for the tendon it is the position loop's stiffness in series with the tendon's
    effective stiffness k0 k/(k + k0 cos²θ)."""
    tendons = seed_tendons()
    k0, k, cos2 = tendons.stiffness, float(seed_tendon_building().stiffness[0, 0]), np.cos(tendons.angle) ** 2
    effective = k0 * k / (k + k0 * cos2)
    loop = actuator.gain * actuator.force_gain
    expected = loop * effective / (effective + loop * actuator.position_feedback)
    system = model_3(_tendon_mechanism(), actuator)
    assert dc_force_gain(system) == pytest.approx(expected, rel=1e-9)
    assert float(system.D[system.output_labels.index(FORCE), 1]) == pytest.approx(expected, rel=1e-9)
    assert system.input_labels == [GROUND_INPUT, COMMAND]


def test_mechanism_and_configuration_errors_are_named(actuator):
    with pytest.raises(InputError) as error:
        model_1("not a mechanism", actuator)
    assert error.value.field == "mechanism"
    with pytest.raises(InputError) as error:
        Mechanism("m", ("x1",), [[1.0]], [[0.0]], [[1.0]], force=[1.0, 0.0], stroke="x1", stroke_rate="v1")
    assert error.value.field == "force"
    with pytest.raises(InputError) as error:
        Mechanism("m", ("x1",), [[1.0]], [[0.0]], [[1.0]], force=[1.0], stroke="xq", stroke_rate="v1")
    assert error.value.field == "stroke"
    with pytest.raises(InputError) as error:
        replace(seed_tendons(), angle=2.0)
    assert error.value.field == "tendons.angle"
    with pytest.raises(InputError) as error:
        Tendons(1.0, 0.5, frame_mass=0.0)
    assert error.value.field == "tendons.frame_mass"
    with pytest.raises(InputError) as error:
        Tendons(1.0, 0.5, 1.0, damping=-1.0)
    assert error.value.field == "tendons.damping"
    with pytest.raises(InputError) as error:
        seed_tendons().mechanism("not a building")
    assert error.value.field == "building"
