"""Tests on the rig with the digital controller: the lifted recursion against a brute-force
fine-grid simulation, the periodic steady state, stability, divergence and bad inputs."""

import dataclasses

import control as ct
import numpy as np
import pytest
import scipy.signal

from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
from aseismic.errors import InputError, SimulationError
from aseismic.excitation import band_limited_white_noise
from aseismic.lab.calibrate import flat_drive_rms
from aseismic.lab.closed_loop import rig_test
from aseismic.lab.rig import Sensor
from aseismic.measure.acquisition import AntiAliasFilter

FS, FINE = 1000.0, 5000.0


@pytest.fixture(scope="module")
def quiet_rig():
    rig = notre_dame_bracing()
    return dataclasses.replace(rig, sensors={name: Sensor(s.span, 0.0) for name, s in rig.sensors.items()})


def drive_for(rig, period=2.0, rms=1.0, seed=5):
    flat = band_limited_white_noise(period - 1 / FINE, 1 / FINE, rms, (0.0, 100.0), seed, flat=True).acceleration
    return rig.drive(flat, FINE)


def velocity_feedback(gain=-0.002):
    """u = gain · a1 (V per V), a static discrete controller with the seed's latency."""
    static = ct.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[gain]], 1 / FS, inputs=["a1"], outputs=["u"])
    return DigitalController(static, latency=SEED_BOARD.latency(FS))


def test_control_part_matches_a_fine_grid_simulation(quiet_rig):
    rig = quiet_rig
    drive = drive_for(rig)
    controlled = rig_test(rig, drive, FINE, fs=FS, attached=True, controller=velocity_feedback(), settle=0.5)
    zeroed = rig_test(rig, drive, FINE, fs=FS, attached=True, settle=0.5)
    ratio = int(FINE / FS)
    update = 1  # 200 μs latency: one fine step
    held = np.concatenate([np.zeros(update), np.repeat(controlled.u, ratio)])[: controlled.u.size * ratio]
    column = rig.plant(attached=True)[["x1", "a1"], "u"]
    phi, gamma, c, d, _ = scipy.signal.cont2discrete((column.A, column.B, column.C, column.D), 1 / FINE, "zoh")
    _, outputs, _ = scipy.signal.dlsim((phi, gamma, c, d, 1 / FINE), held)
    x1 = outputs[::ratio, 0]
    np.testing.assert_allclose(controlled.truth["x1"] - zeroed.truth["x1"], x1, atol=1e-9 * np.max(np.abs(x1)))
    a1 = scipy.signal.sosfilt(AntiAliasFilter(0.3 * FS, order=4).sos(FINE), outputs[:, 1])[::ratio]
    np.testing.assert_allclose(controlled.measured["a1"] - zeroed.measured["a1"], a1, atol=1e-9 * np.max(np.abs(a1)))


def test_without_a_controller_the_rms_is_the_periodic_steady_state(quiet_rig):
    rig = quiet_rig
    drive = drive_for(rig, period=4.0)
    run = rig_test(rig, drive, FINE, fs=FS, attached=False, settle=0.0)
    lines = np.fft.rfftfreq(drive.size, 1 / FINE)
    lines = lines[(lines > 0) & (lines <= 100.0)]
    expected = flat_drive_rms(rig, ["x1", "d2"], run.rms["xg_dd"], lines)
    assert run.rms["x1"] == pytest.approx(expected["x1"], rel=1e-3)
    assert run.rms["d2"] == pytest.approx(expected["d2"], rel=1e-3)


def test_band_rms_splits_the_periods_rms_by_frequency(quiet_rig):
    run = rig_test(quiet_rig, drive_for(quiet_rig, period=4.0), FINE, fs=FS, attached=False, settle=0.0)
    bands = [(0.0, 7.0), (7.0, 20.0), (20.0, FS / 2)]
    parts = [run.band_rms("a3", band) for band in bands]
    # the frame's first mode (5.7 Hz) carries most of ẍa3; the bands add up to the whole (Parseval)
    assert parts[0] > parts[1] > 0.0
    period = run.measured["a3"][-run.period_samples:]
    assert np.sqrt(np.sum(np.square(parts))) == pytest.approx(np.sqrt(np.mean((period - period.mean()) ** 2)),
                                                              rel=1e-9)
    assert run.band_rms("u", (0.0, 10.0)) == 0.0  # no controller


@pytest.mark.parametrize("channel, band, field", [("a9", (0.0, 1.0), "channel"), ("a1", (5.0, 5.0), "band"),
                                                  ("a1", (-1.0, 5.0), "band")])
def test_band_rms_names_a_bad_input(quiet_rig, channel, band, field):
    run = rig_test(quiet_rig, drive_for(quiet_rig), FINE, fs=FS, attached=False, settle=0.0)
    with pytest.raises(InputError) as caught:
        run.band_rms(channel, band)
    assert caught.value.field == field


def test_a_stabilizing_loop_has_spectral_radius_below_one_and_an_unstable_one_diverges(quiet_rig):
    """No D/A converter here, so nothing shuts the positive feedback off before it diverges."""
    rig = quiet_rig
    drive = drive_for(rig)
    stable = rig_test(rig, drive, FINE, fs=FS, attached=True, controller=velocity_feedback(-0.002), settle=0.5)
    assert stable.spectral_radius < 1 and not stable.events
    with pytest.raises(SimulationError) as error:
        rig_test(rig, drive, FINE, fs=FS, attached=True, controller=velocity_feedback(+5.0), settle=5.0)
    assert "diverged" in error.value.message


def test_bad_inputs_name_the_field(quiet_rig):
    rig = quiet_rig
    drive = drive_for(rig)
    with pytest.raises(InputError) as error:
        rig_test(rig, drive, 4500.0, fs=FS, attached=True)
    assert error.value.field == "analog_fs"
    with pytest.raises(InputError) as error:
        rig_test(rig, drive, FINE, fs=FS, attached=False, controller=velocity_feedback())
    assert error.value.field == "controller"
    wrong = ct.ss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[1.0]], 1 / FS, inputs=["x3"], outputs=["u"])
    with pytest.raises(InputError) as error:
        rig_test(rig, drive, FINE, fs=FS, attached=True, controller=DigitalController(wrong))
    assert "does not measure" in error.value.message


def test_a_force_past_its_limit_on_the_rig_shuts_the_controller_off(quiet_rig):
    rig = quiet_rig
    drive = drive_for(rig)
    static = ct.ss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), [[-0.002, 0.0]], 1 / FS,
                   inputs=["a1", "f"], outputs=["u"])
    unlimited = rig_test(rig, drive, FINE, fs=FS, attached=True, controller=DigitalController(static), settle=0.5)
    limit_volts = 0.8 * np.max(np.abs(unlimited.measured["f"])) * rig.sensors["f"].gain  # reached, not at once
    controller = DigitalController(static, latency=SEED_BOARD.latency(FS), limits={"f": limit_volts})
    run = rig_test(rig, drive, FINE, fs=FS, attached=True, controller=controller, settle=0.5)
    first = run.events[0]
    assert first.reason == "limit" and first.channel == "f" and abs(first.value) > limit_volts
    assert np.all(run.u[first.sample:] == 0.0) and np.any(run.u[:first.sample] != 0.0)


def test_a_transient_run_from_rest_is_the_response_to_the_padded_record(quiet_rig):
    """``duration``: the first seconds of a drive padded with zeros to a long period, from rest, equal
    the plant's response to the record from rest (the wrapped-around tail has died out)."""
    rig = quiet_rig
    time = np.arange(int(30.0 * FINE)) / FINE
    displacement = np.where(time < 1.0, np.sin(np.pi * time) ** 2 * np.sin(2 * np.pi * 6.0 * time), 0.0)
    pulse = np.gradient(np.gradient(displacement, 1 / FINE), 1 / FINE)  # a table motion that ends at rest
    drive = rig.drive(pulse, FINE)
    run = rig_test(rig, drive, FINE, fs=FS, attached=True, settle=0.0, duration=3.0)
    assert run.u.size == 3000
    column = rig.plant(attached=True)[["x3"], "drive"]
    ratio = int(FINE / FS)
    times = time[: 3000 * ratio]
    _, x3 = ct.forced_response(column, times, drive[: times.size] - drive[0])  # the drive's mean is removed
    np.testing.assert_allclose(run.truth["x3"], x3[::ratio], atol=1e-4 * np.max(np.abs(x3)))
    assert run.peak["x3"] == pytest.approx(np.max(np.abs(x3[::ratio])), rel=1e-4)
