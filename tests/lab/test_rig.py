"""The rig's physics: frequencies, damping, static gains, signs, the table's compensation, the
calibrations and the identification records."""

import dataclasses

import control as ct
import numpy as np
import pytest
import scipy.linalg

from aseismic.dissertation.chapter_4.rig import bracing_experiment, notre_dame_bracing
from aseismic.dissertation.chapter_6.rig import notre_dame_amd
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.lab.calibrate import attached_peaks, calibrate_sensor_gain, calibrate_table, flat_drive_rms
from aseismic.lab.experiment import calibrate_rig
from aseismic.lab.presets import preset
from aseismic.lab.records import identification_test
from aseismic.lab.rig import Frame
from aseismic.linear_systems import modal_properties
from aseismic.measure.transfer import estimate_transfer


@pytest.fixture(scope="module")
def rig():
    return notre_dame_bracing()


def test_frame_has_the_printed_modes(rig):
    m, c, k = rig.frame.matrices()
    omega2, shapes = scipy.linalg.eigh(k, m)
    np.testing.assert_allclose(np.sqrt(omega2) / (2 * np.pi), [5.7, 17.3, 28.3], rtol=1e-12)
    modal_damping = np.diag(shapes.T @ c @ shapes) / (2 * np.sqrt(omega2))
    np.testing.assert_allclose(modal_damping, [0.0033, 0.0023, 0.0030], rtol=1e-10)
    assert np.allclose(k, k.T) and np.all(np.linalg.eigvalsh(k) > 0)


def test_frame_refuses_shapes_that_are_not_mass_orthogonal():
    with pytest.raises(InputError) as error:
        Frame((1.0, 1.0), (1.0, 2.0), (0.01, 0.01), ((1.0, 1.0), (0.5, 1.0)))
    assert error.value.field == "frame.shapes"


def test_on_a_locked_table_without_the_bracing_the_rig_has_the_bare_modes(rig):
    plant = rig.plant(attached=False, table_locked=True)
    frequencies, damping = modal_properties(plant)
    np.testing.assert_allclose(frequencies, [5.7, 17.3, 28.3, 47.8], rtol=1e-9)
    np.testing.assert_allclose(damping, [0.0033, 0.0023, 0.0030, 0.003], rtol=1e-6)
    assert np.allclose(np.asarray(plant["xg_dd", :].C), 0) and np.allclose(np.asarray(plant["xg_dd", :].D), 0)


def test_static_force_of_the_position_loop(rig):
    """At 0 Hz with the table locked, f = K_f γ (u − g_x x1) and x1 = F11 f, F11 the frame's
    flexibility at floor 1: a positive command pushes floor 1 positively."""
    plant = rig.plant(attached=True, table_locked=True)
    act = rig.actuator
    _, _, k = rig.frame.matrices()
    flexibility = np.linalg.inv(k)[0, 0]
    static = plant(0.0)
    outputs = list(plant.output_labels)
    expected_f = act.force_gain * act.gain / (1 + act.loop_stiffness * flexibility)
    np.testing.assert_allclose(static[outputs.index("f"), 1].real, expected_f, rtol=1e-9)
    np.testing.assert_allclose(static[outputs.index("x1"), 1].real, flexibility * expected_f, rtol=1e-9)
    assert static[outputs.index("x1"), 1].real > 0


def test_bare_table_compensation_makes_the_bare_table_follow(rig):
    fine = 2000.0
    time = np.arange(4000) / fine
    acceleration = np.sin(2 * np.pi * 5.0 * time) + 0.3 * np.cos(2 * np.pi * 40.0 * time)
    command = rig.drive(acceleration, fine)
    spectrum = np.fft.rfft(command) * rig.table.bare_response(np.fft.rfftfreq(command.size, 1 / fine))
    np.testing.assert_allclose(np.fft.irfft(spectrum, command.size), acceleration, atol=1e-9)


def test_the_table_dips_at_the_structures_resonances(rig):
    """Shake-table–structure interaction: the measured table acceleration per unit of the bare
    table's falls at the attached resonances."""
    frequency = np.linspace(2.0, 60.0, 5801)
    ratio = np.abs(rig.frequency_response(["xg_dd"], "drive", frequency)[0] / rig.table.bare_response(frequency))
    for peak in attached_peaks(rig)[:2]:
        assert ratio[np.argmin(np.abs(frequency - peak))] < 0.7


def test_calibrations_reach_their_targets(rig):
    tuned, found = calibrate_sensor_gain(rig, 41.5, 2)
    assert found.parameter == "actuator.position_feedback" and found.achieved == pytest.approx(41.5, abs=0.01)
    assert attached_peaks(tuned)[2] == pytest.approx(41.5, abs=0.01)
    lines = np.arange(1, 1001) * 0.1
    tuned, found = calibrate_table(tuned, "a3", 2.32, 0.922, lines)
    assert flat_drive_rms(tuned, ["a3"], 0.922, lines)["a3"] == pytest.approx(2.32, rel=1e-8)
    assert "table.bandwidth_hz" in found.line()


def test_chapters_6_and_9_run_on_the_table_chapter_4_calibrates():
    """One Notre Dame table, calibrated once (docs/laboratory.md section 9)."""
    calibrated, _ = calibrate_rig(bracing_experiment())
    assert calibrated.table.bandwidth_hz != notre_dame_bracing().table.bandwidth_hz
    assert notre_dame_amd().table == calibrated.table == notre_dame_damper().rig.table


def test_an_unreachable_calibration_is_an_input_error(rig):
    with pytest.raises(InputError) as error:
        calibrate_sensor_gain(rig, 400.0, 2)
    assert error.value.field == "calibrate.peak_hz"


def test_unknown_preset_names_the_field():
    with pytest.raises(InputError) as error:
        preset("notre-dame")
    assert error.value.field == "rig.preset" and "notre-dame-bracing" in error.value.message


def test_command_test_records_the_locked_table_rig_in_volts(rig):
    record = identification_test(rig, "u", rms=0.01, band=(0.0, 100.0), duration=40.0, fs=512.0, seed=3)
    assert record.excited == "u" and set(record.channels) == {"u", "x_p", "a1", "a2", "a3", "f"}
    estimate = estimate_transfer(record, ["a1", "f"], averages=8)
    keep = (estimate.frequency > 2) & (estimate.frequency < 60) & (estimate.coherence.min(axis=0) > 0.99)
    plant = rig.plant(attached=True, table_locked=True)
    for i, name in enumerate(["a1", "f"]):
        truth = plant[name, "u"](2j * np.pi * estimate.frequency[keep]) * rig.sensors[name].gain
        error_db = np.abs(20 * np.log10(np.abs(estimate.response[i, keep] / truth)))
        assert np.median(error_db) < 0.1  # the record is the rig, in volts
        assert np.max(error_db) < 1.0  # Hanning bias at the peaks with 5 s segments (0.2 Hz lines)


def test_identification_test_refuses_an_unknown_input(rig):
    with pytest.raises(InputError) as error:
        identification_test(rig, "drive", rms=1.0, band=(0.0, 50.0), duration=10.0, fs=256.0, seed=0)
    assert error.value.field == "excited"


def test_sensor_gain_scales_to_ten_volts(rig):
    volts = rig.volts({"a1": np.array([20.0]), "u": np.array([1.5])})
    assert volts["a1"][0] == pytest.approx(10.0) and volts["u"][0] == 1.5


def test_replacing_a_parameter_rebuilds_the_plant(rig):
    stiffer = dataclasses.replace(rig, actuator=rig.actuator.with_sensor_gain(20.0))
    assert attached_peaks(stiffer)[0] > attached_peaks(rig)[0]


@pytest.fixture(scope="module")
def mass_driver_rig():
    return preset("notre-dame-amd")


def test_a_clamped_mass_driver_is_mass_on_floor_3(mass_driver_rig):
    """Clamped (``attached=False``) on a locked table: the frame's K with the driver's whole mass
    (moving and fixed) added to floor 3."""
    rig = mass_driver_rig
    m, _, k = rig.frame.matrices()
    m = m.copy()
    m[2, 2] += rig.mass_driver.moving_mass + rig.mass_driver.fixed_mass
    expected = np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True)) / (2 * np.pi)
    frequencies, _ = modal_properties(rig.plant(attached=False, table_locked=True))
    lateral = sorted(f for f in frequencies if f < 40.0)
    np.testing.assert_allclose(lateral, expected, rtol=1e-3)
    assert all(f < bare for f, bare in zip(lateral, rig.frame.frequencies_hz))


def test_the_mass_drivers_position_loop_holds_its_stroke_at_one_over_g_x(mass_driver_rig):
    rig = mass_driver_rig
    stroke = rig.frequency_response(["x_a"], "u", [0.01])[0, 0]
    assert stroke.real == pytest.approx(1.0 / rig.actuator.position_feedback, rel=1e-3)
    assert rig.stroke == "x_a" and rig.channels == ("a_m", "a1", "a2", "a3")


def test_the_mass_drivers_acceleration_is_floor_3s_plus_its_stroke(mass_driver_rig):
    """On a locked table (no path through the table to the torsion, which a3 also sees)."""
    frequency = np.array([3.0, 12.0, 40.0])
    plant = mass_driver_rig.plant(attached=True, table_locked=True)
    a3, a_m, x_a = (ct.frequency_response(plant[name, "u"], 2 * np.pi * frequency).complex for name in
                    ("a3", "a_m", "x_a"))
    np.testing.assert_allclose(a_m, a3 + (2j * np.pi * frequency) ** 2 * x_a, rtol=1e-9)


def test_below_its_loop_bandwidth_the_mass_follows_the_command_and_the_force_is_its_inertia(mass_driver_rig):
    """At 0.5 Hz (far below the position loop's pole) the stroke follows a positive command in phase,
    and the actuator's force is the moving mass's inertia, −m ω² x_a: in antiphase."""
    x_a, f = mass_driver_rig.frequency_response(["x_a", "f"], "u", [0.5])[:, 0]
    assert x_a.real > 0 and f.real < 0
    assert f.real == pytest.approx(-mass_driver_rig.mass_driver.moving_mass * (2 * np.pi * 0.5) ** 2 * x_a.real,
                                   rel=0.05)
    plant = mass_driver_rig.plant(attached=True, table_locked=True)
    assert "x_a" in plant.state_labels and "f" in plant.state_labels


def shear_building_rig(stiffness: list[float], mass: float):
    """The chapter 4 rig with its frame replaced by a uniform-mass shear building of the given story
    stiffnesses (N/m, from the ground up), 1 % damping in every mode, and a sensor per floor."""
    n = len(stiffness)
    k = np.zeros((n, n))
    for story, value in enumerate(stiffness):
        k[story, story] += value
        if story:
            k[story - 1, story - 1] += value
            k[story - 1, story] -= value
            k[story, story - 1] -= value
    omega2, shapes = scipy.linalg.eigh(k, mass * np.eye(n))
    frame = Frame(masses=(mass,) * n, frequencies_hz=tuple(np.sqrt(omega2) / (2 * np.pi)), damping=(0.01,) * n,
                  shapes=tuple(map(tuple, shapes)))
    preset_rig = notre_dame_bracing()
    sensors = {name: sensor for name, sensor in preset_rig.sensors.items() if not name.startswith("a")}
    sensors |= {f"a{i}": preset_rig.sensors["a1"] for i in range(1, n + 1)}
    torsion = dataclasses.replace(preset_rig.torsion, sensor_shape=(0.0,) * n)
    return dataclasses.replace(preset_rig, name=f"shear-{n}", frame=frame, torsion=torsion, sensors=sensors), k


@pytest.mark.parametrize("stiffness", [[3e5, 2e5], [5e5, 4e5, 3e5, 2e5, 1e5]])
def test_a_rig_of_any_number_of_floors_has_the_shear_buildings_modes(stiffness):
    rig, k = shear_building_rig(stiffness, 80.0)
    n = len(stiffness)
    assert rig.floors == n and rig.channels == ("x_p", *(f"a{i}" for i in range(1, n + 1)), "f")
    np.testing.assert_allclose(rig.frame.matrices()[2], k, rtol=1e-10, atol=1e-9 * np.max(k))
    expected = np.sqrt(scipy.linalg.eigh(k, 80.0 * np.eye(n), eigvals_only=True)) / (2 * np.pi)
    frequencies, damping = modal_properties(rig.plant(attached=False, table_locked=True))
    frame_modes = np.abs(frequencies - rig.torsion.frequency_hz) > 1e-6  # the torsional mode aside
    np.testing.assert_allclose(np.sort(frequencies[frame_modes]), expected, rtol=1e-9)
    np.testing.assert_allclose(damping[frame_modes], 0.01, rtol=1e-9)
    attached = rig.plant(attached=True)
    assert {f"a{n}", f"x{n}", f"d{n}", "f"} <= set(attached.output_labels)
    assert np.all(np.real(np.linalg.eigvals(attached.A)) < 0)


def test_a_two_floor_rigs_ground_test_shows_its_modes():
    rig, k = shear_building_rig([3e5, 2e5], 80.0)
    expected = np.sqrt(scipy.linalg.eigh(k, 80.0 * np.eye(2), eigvals_only=True)) / (2 * np.pi)
    record = identification_test(rig, "xg_dd", rms=1.0, band=(0.0, 50.0), duration=64.0, fs=128.0, seed=4,
                                 attached=False)
    assert set(record.channels) == {"xg_dd", "x_p", "a1", "a2", "f"}
    response = estimate_transfer(record, ["a2"], averages=4)
    magnitude = np.abs(response.response[0])
    between = response.frequency < np.mean(expected)  # each mode's band: below and above their midpoint
    peaks = [response.frequency[band][np.argmax(magnitude[band])] for band in (between, ~between)]
    step = response.frequency[1] - response.frequency[0]
    assert np.all(np.abs(np.array(peaks) - expected) <= step), (peaks, expected)


def test_a_torsion_of_another_number_of_floors_names_the_key():
    rig, _ = shear_building_rig([3e5, 2e5], 80.0)
    with pytest.raises(InputError) as error:
        dataclasses.replace(rig, torsion=notre_dame_bracing().torsion)
    assert error.value.field == "torsion.sensor_shape"


def test_a_ground_test_from_rest_starts_at_rest_and_settles_to_the_periodic_one(rig):
    """``periodic=False``: the same noise faded in, the rig at rest when it starts; the start-up
    transient is in the record, and once it has decayed the two records are the same (the same
    sensor noise, the same converters)."""
    common = dict(rms=1.0, band=(1.0, 50.0), duration=64.0, fs=128.0, seed=4)
    periodic = identification_test(rig, "xg_dd", **common)
    from_rest = identification_test(rig, "xg_dd", periodic=False, **common)
    a1, start = periodic["a1"], from_rest["a1"]
    assert np.std(start[:32] - a1[:32]) > 0.5 * np.std(a1)  # the first 1/4 s: fading in from rest
    tail = slice(-1024, None)  # the last 8 s, after 56 s (the slowest mode decays as exp(-0.1 t))
    assert np.max(np.abs(start[tail] - a1[tail])) < 0.02 * np.std(a1)
    with pytest.raises(InputError) as error:
        identification_test(rig, "xg_dd", periodic="no", **common)
    assert error.value.field == "periodic"
    with pytest.raises(InputError) as error:  # a 0 Hz noise's displacement command cannot start from rest
        identification_test(rig, "xg_dd", periodic=False, **(common | {"band": (0.0, 50.0)}))
    assert error.value.field == "band"
