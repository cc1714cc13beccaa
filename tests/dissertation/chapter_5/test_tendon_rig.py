"""The chapter 5 rig (:mod:`aseismic.dissertation.chapter_5.rig`): the tendons' kinematics and
force, the actuator's stabilizing loop, the calibration to the printed poles, the CSI zeros of
u → x_a, and what the tendons leave unchanged."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

from aseismic.actuators import HydraulicActuator, Tendons
from aseismic.dissertation.chapter_5 import rig as nceer
from aseismic.dissertation.chapter_5.rig import SOURCES
from aseismic.dissertation.chapter_6.rig import notre_dame_amd
from aseismic.errors import InputError
from aseismic.lab.presets import preset, with_parameters
from aseismic.units import INCH, LBF


@pytest.fixture(scope="module")
def rig():
    return nceer.nceer_tendon()


def test_building_poles_and_damping_are_the_printed_ones(rig):
    poles = nceer.tendon_poles(rig)
    frequency, damping = np.array(poles["building"]).T
    np.testing.assert_allclose(frequency, [2.33, 7.37, 12.24], rtol=1e-6)
    np.testing.assert_allclose(damping, [0.010, 0.007, 0.004], rtol=1e-5)
    assert np.all(np.array(rig.frame.frequencies_hz) < frequency)  # the tendons stiffen the building


def test_actuator_poles_near_the_printed_ones(rig):
    """Frequencies within 2.5 %, decay rates within 5 %, the real pole at 140 Hz: the fit's compromise
    (one frame coordinate couples the two pairs, see dissertation.chapter_5.rig)."""
    poles = nceer.tendon_poles(rig)
    pairs = np.array(poles["actuator"])
    target = np.array(nceer.ACTUATOR_POLES_HZ)
    assert pairs.size == 2
    np.testing.assert_allclose(pairs.imag, target.imag, rtol=0.025)
    np.testing.assert_allclose(pairs.real, target.real, rtol=0.05)
    assert min(abs(p + 140.0) for p in poles["real"]) < 0.5
    assert nceer.stroke_per_force(rig) == pytest.approx(nceer.STROKE_PER_FORCE, rel=0.05)


def test_command_test_has_eleven_controllable_states(rig):
    """3 building pairs, 2 actuator pairs and the real pole (seed L1398); the torsional placeholder
    is neither excited nor seen."""
    plant = rig.plant(attached=True, table_locked=True)
    a, b = np.asarray(plant.A), np.asarray(plant.B)[:, 1]
    _, vectors = np.linalg.eig(a)
    modal = np.abs(np.linalg.solve(vectors, b)) * np.linalg.norm(vectors, axis=0)
    assert a.shape[0] == 13 and np.sum(modal > 1e-12 * modal.max()) == 11


def test_tendon_force_is_the_stretch_times_k0(rig):
    """f = k_0 (x_a + cos θ x_1) at every frequency (c_0 = 0), and at the first mode f/x_1 is near
    Table 5.2's uncontrolled 444 lbf / 0.065 in = 6830 lb/in (k_0 cos 36° = 6873 lb/in less the stroke's
    share, x_a/x_1 ≈ 3 %, which the seed prints to one digit: within 5 %)."""
    response = rig.frequency_response(["f", "x_a", "x1"], "drive", [1.0, 2.33, 7.0])
    k0, cos = rig.tendons.stiffness, math.cos(rig.tendons.angle)
    np.testing.assert_allclose(response[0], k0 * (response[1] + cos * response[2]), rtol=1e-9)
    ratio = abs(response[0, 1] / response[2, 1]) / (LBF / INCH)
    assert ratio == pytest.approx(444.0 / 0.065, rel=0.05)


def test_zeros_of_command_to_stroke_are_the_building_with_the_frame_held(rig):
    """CSI (L1383): the poles of the building with the tendons on a fixed frame are zeros of u → x_a."""
    plant = rig.plant(attached=True, table_locked=True)["x_a", "u"]
    zeros = plant.zeros() / (2 * np.pi)
    m, c, k = rig.frame.matrices()
    k = k.copy()
    k[0, 0] += rig.tendons.stiffness * math.cos(rig.tendons.angle) ** 2
    held = np.sqrt(scipy.linalg.eigh(k, m)[0]) / (2 * np.pi)
    for frequency in held:
        assert np.min(np.abs(np.abs(zeros) - frequency)) < 1e-4 * frequency, frequency  # zeros() to ~1e-6


def test_positive_command_stretches_the_tendons_and_pulls_floor_1_back(rig):
    static = rig.plant(attached=True, table_locked=True)(0.0).real
    outputs = list(rig.plant(attached=True, table_locked=True).output_labels)
    assert static[outputs.index("x_a"), 1] > 0 and static[outputs.index("f"), 1] > 0
    assert static[outputs.index("x1"), 1] < 0


def test_without_tendons_the_bare_building(rig):
    plant = rig.plant(attached=False, table_locked=True)
    assert "x_a" not in plant.state_labels
    poles = np.linalg.eigvals(np.asarray(plant.A)) / (2 * np.pi)
    lateral = np.sort(np.abs(poles[poles.imag > 0]))[:3]
    np.testing.assert_allclose(lateral, rig.frame.frequencies_hz, rtol=1e-9)


def test_channels_and_preset(rig):
    assert rig.channels == ("x_a", "a1", "a2", "a3") and rig.stroke == "x_a"
    assert preset("nceer-tendon") is rig
    assert "tendons.frame_mass" in SOURCES["nceer-tendon"]
    lighter = with_parameters(rig, {"tendons.frame_mass": 100.0})
    assert lighter.tendons.frame_mass == 100.0


def _stiffness_at_the_frame(rig):
    """Static force per unit x_a of the tendons on the building (the Schur complement on x_a)."""
    _, _, k = rig.frame.matrices()
    stretch = np.array([math.cos(rig.tendons.angle), 0.0, 0.0, 1.0])
    full = np.zeros((4, 4))
    full[:3, :3] = k
    full += rig.tendons.stiffness * np.outer(stretch, stretch)
    return full[3, 3] - full[3, :3] @ np.linalg.solve(full[:3, :3], full[:3, 3])


def test_static_stroke_per_volt_with_position_and_pressure_feedback(rig):
    """At 0 Hz (table fixed) c = γ (u − g_x x_a − δ f_a), f_a = K_f c = k x_a: x_a/u =
    K_f γ / (k (1 + K_f γ δ) + K_f γ g_x); without velocity feedback there is no differentiator state."""
    act = rig.actuator
    plain = dataclasses.replace(rig, actuator=dataclasses.replace(act, velocity_feedback=0.0, force_feedback=0.0))
    assert "z" not in plain.plant().state_labels and "z" in rig.plant().state_labels
    k = _stiffness_at_the_frame(rig)
    for found in (plain, rig):
        a = found.actuator
        plant = found.plant(attached=True, table_locked=True)
        static = plant(0.0).real[list(plant.output_labels).index("x_a"), 1]
        gain = a.force_gain * a.gain
        expected = gain / (k * (1 + gain * a.force_feedback) + gain * a.position_feedback)
        np.testing.assert_allclose(static, expected, rtol=1e-8)


@pytest.mark.parametrize("build, field", [
    (lambda: Tendons(1e6, math.radians(95), 100.0), "tendons.angle"),
    (lambda: Tendons(-1.0, 0.5, 100.0), "tendons.stiffness"),
    (lambda: HydraulicActuator(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, valve_bandwidth_hz=-1.0), "actuator.valve_bandwidth_hz"),
    (lambda: HydraulicActuator(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, force_feedback=-1.0), "actuator.force_feedback"),
    (lambda: dataclasses.replace(notre_dame_amd(), tendons=Tendons(1e6, 0.5, 100.0)), "rig.tendons"),
])
def test_bad_parts_are_refused_naming_the_field(build, field):
    with pytest.raises(InputError) as error:
        build()
    assert error.value.field == field


def test_softened_rig_has_its_building_poles_one_percent_lower(rig):
    """The drift between identification and control tests (L1460): the frame's bare frequencies
    and the tendons' (as a frequency) 1 % lower move the three building poles by 1 %."""
    before = np.array(nceer.tendon_poles(rig)["building"])[:, 0]
    after = np.array(nceer.tendon_poles(rig.softened(0.01))["building"])[:, 0]
    np.testing.assert_allclose(after / before, 0.99, atol=2e-4)
    with pytest.raises(InputError) as error:
        rig.softened(0.7)
    assert error.value.field == "fraction"


def test_building_shapes_give_table_5_2s_uncontrolled_profile(rig):
    """The three directions the poles leave free are pinned by Table 5.2's uncontrolled rms x1, x2 and
    ẍa1 against ẍa3; the fitted stiffness is a physical frame: symmetric, positive definite, adjacent
    floors coupled negatively, floors 1 and 3 positively (bending: a shear building has zero there)."""
    profile = nceer.uncontrolled_profile(rig)
    reference, level = nceer.PROFILE_REFERENCE
    for name, printed in nceer.PROFILE.items():
        assert profile[name] / profile[reference] * level == pytest.approx(printed, rel=1e-6), name
    _, _, k = rig.frame.matrices()
    assert np.all(np.linalg.eigvalsh(k) > 0)
    assert k[0, 1] < 0 and k[1, 2] < 0 and k[0, 2] > 0

