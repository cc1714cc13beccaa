"""A run never returns a wrong result (issue 24 §2): a state or force that becomes non-finite or
explodes stops the compiled loop where it happens, and the run is a SimulationError naming the device
or the state and the time, never a response holding nan or 1e307."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from aseismic._validate import DIVERGENCE_LIMIT
from aseismic.devices import simulate_prescribed
from aseismic.devices.models import BinghamParameters
from aseismic.errors import InputError, SimulationError
from aseismic.excitation import GroundMotion, el_centro
from aseismic.semiactive import ConstantVoltage
from aseismic.simulation import Response
from aseismic.simulation.engine import PlacedDevice, assemble, simulate, simulate_batch
from aseismic.structures import ShearBuilding
from aseismic.structures.shear_building import story_stiffness

FLOORS, LIGHT = 6, 22.7  # kg: the new user's six-story building of issue 24


def light_building(c0: float):
    """Six 22.7 kg floors, a Bingham damper under each of floors 1-4 with viscous coefficient ``c0``
    (N·s/m): at 0.2 ms steps c0 = 1e5 is far too stiff for a 22.7 kg floor to be integrated."""
    building = ShearBuilding(mass=[LIGHT] * FLOORS, stiffness=story_stiffness([1e5] * FLOORS),
                             damping=story_stiffness([50.0] * FLOORS))
    plant = building.state_space({f"f{i}": i for i in range(1, 5)})
    devices = [PlacedDevice(BinghamParameters(f_f=670.0, c0=c0, f0=0.0), f"f{i}", f"d{i}", f"d{i}_dot",
                          ConstantVoltage(2.25)) for i in range(1, 5)]
    return plant, devices


def short_record(seconds: float = 2.0) -> GroundMotion:
    record = el_centro().time_compressed(5)
    return GroundMotion("el-centro-start", record.dt, record.acceleration[: int(seconds / record.dt)])


def test_a_device_too_stiff_for_its_light_floor_is_an_error_naming_the_device_and_the_time():
    plant, devices = light_building(1e5)
    with pytest.raises(SimulationError) as error:
        simulate(plant, short_record(), devices=devices)
    assert error.value.field.startswith("devices[")
    device = int(error.value.field[len("devices["):-1])
    assert f"the force of device {device} ('f{device + 1}', BinghamParameters)" in error.value.message
    assert "at t = " in error.value.message and f"{DIVERGENCE_LIMIT:g}" in error.value.message
    time = float(error.value.message.split("at t = ")[1].split(" s")[0])
    assert 0.0 < time < 2.0


def test_the_same_building_with_integrable_dampers_runs_and_its_peaks_are_finite():
    plant, devices = light_building(1e3)
    response = simulate(plant, short_record(), devices=devices)
    peaks = response.peaks()
    assert all(np.isfinite(value) for value in peaks.values())
    assert max(peaks[f"f{i}"] for i in range(1, 5)) < 1e4  # N: a 670 N yield force and 1e3 N·s/m


def unstable_plant(growth: float = 20.0) -> ct.StateSpace:
    """One degree of freedom with negative damping: the free motion grows as exp(growth t)."""
    a = [[0.0, 1.0], [-(2 * np.pi * 2.0) ** 2, 2.0 * growth]]
    return ct.ss(a, [[0.0], [-1.0]], [[1.0, 0.0]], [[0.0]], inputs=["xg_dd"], outputs=["x1"],
                 states=["x1", "v1"])


def test_an_unstable_plant_is_an_error_naming_the_state_and_the_time():
    with pytest.raises(SimulationError) as error:
        simulate(unstable_plant(), el_centro().time_compressed(5))
    assert error.value.field == "plant"
    assert "the plant state 'x1'" in error.value.message or "the plant state 'v1'" in error.value.message
    time = float(error.value.message.split("at t = ")[1].split(" s")[0])
    # from ~1e-3 m the motion needs ln(1e30 / 1e-3) / 20 ≈ 3.8 s to pass the limit
    assert 2.0 < time < 6.0


def test_a_batch_with_one_diverging_run_raises_for_it():
    plant, devices = light_building(1e5)
    good_plant, good_devices = light_building(1e3)
    loops = [assemble(good_plant, short_record(1.0), devices=good_devices),
             assemble(plant, short_record(1.0), devices=devices)]
    with pytest.raises(SimulationError) as error:
        simulate_batch(loops)
    assert error.value.field.startswith("devices[")


def test_a_prescribed_motion_that_diverges_stops_at_its_sample():
    """Bingham with nan-producing input cannot occur (inputs are checked), so an exploding force: a
    displacement within the validated range but a velocity whose viscous force overflows the limit."""
    t = np.linspace(0.0, 1.0, 101)
    v = np.where(t < 0.5, 0.1, 1e28)  # finite inputs; c0 * v beyond the limit from t = 0.5 s
    with pytest.raises(SimulationError) as error:
        simulate_prescribed(BinghamParameters(f_f=10.0, c0=1e4, f0=0.0), t, np.zeros_like(t), velocity=v)
    assert error.value.field == "step"
    assert "the force or a state of BinghamParameters" in error.value.message
    assert "at t = 0.5 s" in error.value.message


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_peaks_and_rms_raise_on_a_non_finite_value_instead_of_skipping_it(bad):
    response = Response(np.arange(4) * 0.1, {"x": np.array([0.0, 1.0, bad, 2.0]), "y": np.ones(4)})
    for summary in (response.peaks, response.rms):
        with pytest.raises(InputError) as error:
            summary()
        assert error.value.field == "channels.x" and "t = 0.2 s" in error.value.message
    assert response.peaks(["y"]) == {"y": 1.0} and response.rms(["y"]) == {"y": 1.0}
