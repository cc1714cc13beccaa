"""The chapter 9 controlled tests' pieces: the DSP on the damper rig's loop, the design model from
the identified structure, the drives, the cases and the weight calibration."""

import control as ct
import numpy as np
import pytest

from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_9.experiment import identification_plan
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.excitation import el_centro
from aseismic.lab.damper_design import clipped_optimal, design_model
from aseismic.lab.damper_experiment import (
    DamperDesign,
    calibrate_design,
    earthquake_drive,
    random_drive,
    run_case,
    spectrum_exponent,
)
from aseismic.lab.damper_rig import STEP, simulate
from aseismic.lab.damper_structure import identify_structure
from aseismic.semiactive import ConstantVoltage
from aseismic.units import CM, G


@pytest.fixture(scope="module")
def rig():
    return notre_dame_damper()


@pytest.fixture(scope="module")
def model(rig):
    return design_model(identify_structure(rig, identification_plan()), rig)


@pytest.fixture(scope="module")
def quake(rig):
    return earthquake_drive(rig, el_centro(), speed=5.0, amplitude=1.2)


def silent():
    """A controller whose desired force is always zero."""
    return ct.ss([], [], [], np.zeros((1, 5)), inputs=["a1", "a2", "a3", "x_d", "f"], outputs=["fc"])


def test_design_model_has_the_rigs_static_compliance_and_signs(rig, model):
    held = rig.rig.plant(attached=False, table_locked=True, floor_force=True)
    static = -np.linalg.solve(np.asarray(held.A), np.asarray(held.B)[:, -1])
    labels = list(held.state_labels)
    gain = ct.dcgain(model)
    outputs = list(model.output_labels)
    for name in ("x1", "x3"):  # a damper force opposes floor 1: the ring's force is -f
        row = outputs.index("x_d" if name == "x1" else name)
        assert gain[row, 1] == pytest.approx(-static[labels.index(name)], rel=0.02), name
    assert gain[outputs.index("a3"), 0] == pytest.approx(1.0, abs=0.01)  # the floors follow a slow table


def test_a_controller_that_asks_no_force_keeps_the_damper_off(rig, quake):
    off = simulate(rig, quake[:20000], 0.0)
    silent_run = simulate(rig, quake[:20000], control=DigitalController(silent(), fs=1000.0))
    assert np.max(silent_run.channels["v"]) == 0.0
    np.testing.assert_allclose(silent_run.channels["x3"], off.channels["x3"], atol=1e-12)


def test_a_constant_law_on_the_dsp_is_the_passive_run(rig, quake):
    # The DSP starts from rest at 0 V and commands V_max from its first sample: one step ahead of an
    # open-loop command stepping to V_max after the first step.
    on = simulate(rig, quake[:20000], np.r_[0.0, np.full(19999, rig.v_max)])
    held = simulate(rig, quake[:20000], control=DigitalController(silent(), fs=1000.0),
                    law=ConstantVoltage(rig.v_max))
    scale = np.max(np.abs(on.channels["x3"] - on.channels["x3"][0]))
    np.testing.assert_allclose(held.channels["x3"], on.channels["x3"], atol=1e-2 * scale)


def test_clipped_optimal_commands_only_zero_or_v_max_held_over_a_dsp_period(rig, model, quake):
    run = simulate(rig, quake[:20000], control=DigitalController(clipped_optimal(model, {"a3": 1.0}, 1e-5), fs=1000.0))
    volts = run.channels["v"]
    assert set(np.unique(volts)) == {0.0, rig.v_max}
    ratio = int(round(1.0 / (1000.0 * STEP)))
    assert np.all(volts.reshape(-1, ratio) == volts.reshape(-1, ratio)[:, :1])


def test_drives_have_their_levels(rig):
    record = el_centro()
    drive = earthquake_drive(rig, record, speed=5.0, amplitude=0.8)
    padded = np.concatenate([drive, np.zeros(drive.size)])
    frequency = np.fft.rfftfreq(padded.size, STEP)
    bare = np.fft.irfft(np.fft.rfft(padded) * rig.rig.table.bare_response(frequency), padded.size)
    assert np.max(np.abs(bare)) == pytest.approx(0.8 * record.peak, rel=0.02)  # the bare table plays the record
    shaped = random_drive(rig, rms=0.1 * G, band=(0.0, 20.0), duration=10.0, exponent=1.0, seed=1)
    assert shaped.size == int(round(10.0 / STEP)) + 1


def test_spectrum_exponent_reaches_its_target_and_refuses_the_unreachable(rig):
    power = spectrum_exponent(rig, channel="x3", target=0.467 * CM, rms=0.20 * G, band=(0.0, 20.0))
    flatter = spectrum_exponent(rig, channel="x3", target=0.6 * CM, rms=0.20 * G, band=(0.0, 20.0))
    assert 0.0 < flatter < power < 2.0  # more of the first mode: flatter
    with pytest.raises(InputError) as caught:
        spectrum_exponent(rig, channel="x3", target=1.0, rms=0.20 * G, band=(0.0, 20.0))
    assert caught.value.field == "target"


def test_a_run_reports_every_channel_about_the_rigs_rest(rig, quake):
    """The LVDTs are zeroed and the piezoelectric ring reads no static preload: at rest every channel
    reads 0, and the preload the damper holds (k1·x0, 172 N) is not in the peak force."""
    assert max(run_case(rig, np.zeros(2000), rig.v_max, transient=True).peak.values()) < 1e-9
    run = simulate(rig, quake[:20000], 0.0)
    dynamic = np.max(np.abs(run.channels["f"] - run.channels["f"][0]))
    assert abs(run.channels["f"][0]) == pytest.approx(rig.damper.k1 * rig.damper.x0, rel=0.02)
    assert run_case(rig, quake[:20000], 0.0, transient=True).peak["f"] == pytest.approx(dynamic, rel=1e-12)


def test_the_dsp_reads_its_sensors_about_the_rest_value(rig):
    """At rest a controller that asks for what it reads of x_d and of the force ring asks for no more
    than the sensors' noise: the LVDT is zeroed and the piezoelectric ring reads no static preload."""
    reads = ct.ss([], [], [], [[0.0, 0.0, 0.0, 1e5, 1.0]], inputs=["a1", "a2", "a3", "x_d", "f"], outputs=["fc"])
    run = simulate(rig, np.zeros(2000), control=DigitalController(reads, fs=1000.0))
    noise = 1e5 * rig.rig.sensors["x_d"].noise + rig.rig.sensors["f"].noise
    assert np.max(np.abs(run.channels["fc"])) < 5 * noise < 0.05 * rig.damper.k1 * rig.damper.x0


def test_calibration_reaches_the_peak_force(rig, model, quake):
    weight, _ = calibrate_design(rig, model, DamperDesign("B", {"a3": 1.0}, 668.0), quake)
    control = DigitalController(clipped_optimal(model, {"a3": 1.0}, weight), fs=1000.0)
    assert run_case(rig, quake, control, transient=True).peak["f"] == pytest.approx(668.0, rel=0.05)


def test_a_peak_force_beyond_reach_is_the_designs_shortfall(rig, model, quake):
    """Beyond the damper's force at V_max the law saturates: the design keeps the lowest weight and
    says it fell short, with the force it reaches."""
    short = quake[:20000]
    weight, match = calibrate_design(rig, model, DamperDesign("B", {"a3": 1.0}, 5000.0), short, bounds=(1e-6, 1e-9))
    on = run_case(rig, short, rig.v_max, transient=True).peak["f"]
    assert weight == 1e-9 and not match.reached and 0.0 < match.value < on < 5000.0


def test_bad_inputs_name_their_fields(rig, model):
    with pytest.raises(InputError) as caught:
        simulate(rig, np.zeros(100), control=DigitalController(ct.ss([], [], [], [[1.0]], inputs=["f"], outputs=["u"]),
                                                               fs=1000.0))
    assert caught.value.field == "control"
    with pytest.raises(InputError) as caught:
        simulate(rig, np.zeros(100), control=DigitalController(silent(), fs=3000.0))
    assert caught.value.field == "control.fs"
    with pytest.raises(InputError) as caught:
        simulate(rig, np.zeros(100), control=DigitalController(silent(), fs=1000.0, latency=1e-4))
    assert caught.value.field == "control"
    with pytest.raises(InputError) as caught:
        DamperDesign("B", {}, 668.0)
    assert caught.value.field == "design.B.weights"
    with pytest.raises(InputError) as caught:
        run_case(rig, np.zeros(100), -1.0, transient=True)
    assert caught.value.field == "case"
    with pytest.raises(InputError) as caught:
        random_drive(rig, rms=1.0, band=(0.0, 20.0), duration=1.0, exponent=0.0, seed=0)
    assert caught.value.field == "duration"
    with pytest.raises(InputError) as caught:
        design_model(object(), rig)
    assert caught.value.field == "identification"
