"""The engine's command paths beside the laws: a command history given in advance, a first-order
driver between the law and the device, and a run that starts away from rest with zeroed sensors."""

import math

import control as ct
import numpy as np
import pytest

from aseismic.devices import preset
from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError, SimulationError
from aseismic.excitation import el_centro
from aseismic.semiactive import ConstantVoltage, PrescribedCommand
from aseismic.simulation import CommandDriver, PlacedDevice, simulate
from aseismic.simulation.reference import simulate_reference

STEP = 2e-4


@pytest.fixture(scope="module")
def plant():
    return three_story_mr_benchmark().state_space({"f": 1})


@pytest.fixture(scope="module")
def record():
    return el_centro().time_compressed(5)


def damper(law, **options):
    return PlacedDevice(preset("table-7.2").with_offset_removed(), "f", "d1", "d1_dot", law, **options)


def test_a_constant_history_is_the_constant_law(plant, record):
    held = simulate(plant, record, devices=[damper(ConstantVoltage(2.25))], duration=1.0)
    given = simulate(plant, record, devices=[damper(PrescribedCommand(np.full(10, 2.25), dt=0.1))], duration=1.0)
    for channel in ("x3", "f", "f_command"):
        assert np.array_equal(held[channel], given[channel]), channel


def test_a_history_is_held_per_sample_and_its_last_value_beyond(plant, record):
    law = PrescribedCommand([0.0, 1.0, 2.25], dt=0.2)
    run = simulate(plant, record, devices=[damper(law)], duration=1.0, output_rate=1000.0)
    expected = np.array([0.0, 1.0, 2.25])[np.minimum((run.time / 0.2 + 1e-9).astype(int), 2)]
    assert np.array_equal(run["f_command"], expected)


def test_a_driver_lags_the_command_exactly(plant, record):
    """A step of the command to 4.5 V through a 0–1 A, 3 V/A driver of 5 ms: the output follows
    ``1 - exp(-t / tau)``, clipped at 1 A, and the device sees 3 V/A times it (its filtered
    command tends to 3 V)."""
    tau = 5e-3
    driver = CommandDriver(tau, gain=3.0, limit=1.0)
    run = simulate(plant, record, devices=[damper(PrescribedCommand([4.5], dt=1.0), driver=driver)], duration=0.2,
                   output_rate=1.0 / STEP, step=STEP, record_device_states=True)
    assert run["f_driver"] == pytest.approx(1.0 - np.exp(-run.time / tau), abs=1e-12)
    assert run["f_state2"][-1] == pytest.approx(3.0, rel=1e-6)


def test_a_driver_starts_at_its_initial_output(plant, record):
    driver = CommandDriver(1e-3, gain=3.0, limit=1.0, initial=0.5)
    run = simulate(plant, record, devices=[damper(PrescribedCommand([1.5], dt=1.0), driver=driver)], duration=0.1)
    assert np.ptp(run["f_driver"]) == 0.0 and run["f_driver"][0] == 0.5


def test_a_run_from_an_initial_state_reads_its_sensors_zeroed():
    """A free single-story building displaced 1 cm, a pure-gain controller on x1 with x1's reading
    zeroed at that state: the first demand is zero, then the free vibration's."""
    plant = ct.ss([[0.0, 1.0], [-1e3, -1.0]], [[0.0, 0.0], [-1.0, 1.0]], [[1.0, 0.0]], [[0.0, 0.0]],
                  inputs=["xg_dd", "f"], outputs=["x1"], states=["x1", "v1"])
    gain = DigitalController(ct.ss([], [], [], [[-10.0]], inputs=["x1"], outputs=["fc"]), fs=1000.0)
    run = simulate(plant, el_centro().scaled(1e-12), controller=gain, direct={"f": "fc"}, duration=0.5,
                   initial_state=[0.01, 0.0], sensor_offset={"x1": 0.01})
    assert run["x1"][0] == 0.01 and run["fc"][0] == 0.0
    assert run["fc"][100] == pytest.approx(-10.0 * (run["x1"][100] - 0.01), rel=1e-9)


def test_a_device_starts_at_its_initial_state(plant, record):
    start = (0.0, 0.0, 2.25)  # y, z and the filtered command u (V)
    run = simulate(plant, record, devices=[damper(ConstantVoltage(2.25), initial_state=start)], duration=0.1,
                   record_device_states=True)
    assert [run[f"f_state{k}"][0] for k in range(3)] == list(start)
    assert np.ptp(run["f_state2"]) < 1e-12


def test_the_reference_has_no_driver(plant, record):
    driven = damper(ConstantVoltage(1.0), driver=CommandDriver(1e-3, gain=3.0))
    with pytest.raises(InputError) as error:
        simulate_reference(plant, record, devices=[driven], duration=0.1)
    assert error.value.field == "devices"


def test_the_work_estimate_takes_the_velocity_bound(plant, record, monkeypatch):
    monkeypatch.setenv("ASEISMIC_MAX_TOTAL_SUBSTEPS", "1000")
    device = damper(ConstantVoltage(2.25))
    with pytest.raises(SimulationError) as error:
        simulate(plant, record, devices=[device], duration=1.0, velocity_bound=10.0)
    assert "velocity bound 10 m/s" in str(error.value) and error.value.field == "devices"


@pytest.mark.parametrize("call, field", [
    (lambda: CommandDriver(0.0, gain=3.0), "driver.time_constant"),
    (lambda: CommandDriver(1e-3, gain=-3.0), "driver.gain"),
    (lambda: CommandDriver(1e-3, gain=3.0, limit=0.0), "driver.limit"),
    (lambda: CommandDriver(1e-3, gain=3.0, limit=1.0, initial=2.0), "driver.initial"),
    (lambda: PrescribedCommand([0.0, np.nan], dt=0.1), "values"),
    (lambda: PrescribedCommand([0.0], dt=0.0), "dt"),
    (lambda: damper(ConstantVoltage(0.0), driver="coil"), "driver"),
    (lambda: damper(ConstantVoltage(0.0), initial_state=(0.0,)), "initial_state"),
])
def test_bad_blocks_name_their_fields(call, field):
    with pytest.raises(InputError) as error:
        call()
    assert error.value.field == field


@pytest.mark.parametrize("options, field", [
    (dict(initial_state=[0.0]), "initial_state"),
    (dict(sensor_offset={"a3": 1.0}), "sensor_offset"),
    (dict(velocity_bound=-1.0), "velocity_bound"),
    (dict(record_device_states="yes"), "record_device_states"),
])
def test_bad_run_options_name_their_fields(plant, record, options, field):
    with pytest.raises(InputError) as error:
        simulate(plant, record, devices=[damper(ConstantVoltage(0.0))], duration=0.1, **options)
    assert error.value.field == field


def test_a_driver_s_target_is_its_command_clipped():
    driver = CommandDriver(1e-3, gain=3.0, limit=1.0)
    assert [driver.target(v) for v in (-1.0, 1.5, 6.0)] == [0.0, 0.5, 1.0]
    assert math.isinf(CommandDriver(1e-3, gain=3.0).limit)
