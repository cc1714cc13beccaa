"""The closed-loop engine against its slow reference, linear theory and physics."""

import control as ct
import numpy as np
import pytest
from scipy.signal import lsim

from aseismic.devices import preset
from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.excitation import GroundMotion, el_centro
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulation import DEFAULT_STEP, PlacedDevice, simulate
from aseismic.simulation.reference import simulate_reference
from aseismic.simulation.strategies import StrategyRunner
from aseismic.structures import ShearBuilding

SUMMARY = ["x1", "x2", "x3", "d1", "d2", "d3", "a1", "a2", "a3", "f"]


@pytest.fixture(scope="module")
def runner():
    return StrategyRunner(table_8_1.setup(table_8_1.Options()))


@pytest.fixture(scope="module")
def cases(runner):
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    return {
        "passive-on": dict(devices=[runner.damper(ConstantVoltage(2.25))]),
        "clipped-optimal": dict(devices=[runner.damper(ClippedOptimal(2.25))],
                                controller=DigitalController(design.controller, fs=1000.0, method="zoh")),
    }


@pytest.mark.parametrize("case", ["passive-on", "clipped-optimal"])
def test_engine_matches_the_solve_ivp_reference(runner, cases, case):
    """The strong motion (first 0.8 s of the 5x record) by both paths: peaks within 0.05%."""
    fast = simulate(runner.plant, runner.setup.excitation, duration=0.8, **cases[case])
    slow = simulate_reference(runner.plant, runner.setup.excitation, duration=0.8, **cases[case])
    for channel in SUMMARY:
        assert fast.peaks([channel])[channel] == pytest.approx(slow.peaks([channel])[channel], rel=5e-4), channel
    assert np.abs(fast["x3"] - slow["x3"]).max() < 1e-3 * slow.peaks(["x3"])["x3"]


@pytest.mark.parametrize("case", ["passive-on", "clipped-optimal"])
def test_default_step_is_converged(runner, cases, case):
    """Halving the step changes no peak of the whole El Centro run by 0.1% or more."""
    default = simulate(runner.plant, runner.setup.excitation, step=DEFAULT_STEP, **cases[case]).peaks(SUMMARY)
    halved = simulate(runner.plant, runner.setup.excitation, step=DEFAULT_STEP / 2, **cases[case]).peaks(SUMMARY)
    for channel in SUMMARY:
        assert default[channel] == pytest.approx(halved[channel], rel=1e-3), channel


def test_linear_plant_is_propagated_exactly():
    plant = three_story_mr_benchmark().state_space()
    record = el_centro().time_compressed(5)
    response = simulate(plant, record, duration=2.0)
    time = response.time
    _, expected, _ = lsim((plant.A, plant.B, plant.C, plant.D), record.at(time), time)
    x3 = plant.output_labels.index("x3")
    np.testing.assert_allclose(response["x3"], expected[:, x3], atol=1e-6 * np.abs(expected[:, x3]).max())


def test_damper_only_takes_energy_out(runner, cases):
    response = simulate(runner.plant, runner.setup.excitation, **cases["passive-on"])
    power = response["f"] * response["d1_dot"]
    work = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(response.time))
    assert work > 0


def test_ideal_velocity_feedback_equals_a_linear_damper():
    """A continuous controller f = c·ḋ1 on an ideal actuator is the same building with c added."""
    building = three_story_mr_benchmark()
    c = 2000.0
    damped = ShearBuilding(building.mass, building.damping + np.diag([c, 0, 0]), building.stiffness)
    record = el_centro().time_compressed(5)
    gain = ct.ss([], [], [], [[c]], inputs=["d1_dot"], outputs=["fc"])
    every_step = DigitalController(gain, fs=1 / 5e-5, method="zoh")
    active = simulate(building.state_space({"f": 1}), record, controller=every_step, direct={"f": "fc"}, step=5e-5,
                      duration=3.0)
    passive = simulate(damped.state_space(), record, step=5e-5, duration=3.0)
    for channel in ("x1", "x3", "a3"):
        assert active.peaks([channel])[channel] == pytest.approx(passive.peaks([channel])[channel], rel=2e-3)


def test_sensor_noise_is_seeded(runner, cases):
    noisy = dict(cases["clipped-optimal"], sensor_noise={"a3": 0.05}, duration=1.0)
    first = simulate(runner.plant, runner.setup.excitation, seed=1, **noisy)
    again = simulate(runner.plant, runner.setup.excitation, seed=1, **noisy)
    other = simulate(runner.plant, runner.setup.excitation, seed=2, **noisy)
    np.testing.assert_array_equal(first["f"], again["f"])
    assert not np.array_equal(first["f"], other["f"])
    assert first.provenance["seed"] == 1


@pytest.mark.parametrize("change, field", [
    (dict(sensor_noise={"x3": 0.1}), "sensor_noise"),
    (dict(step=0.0), "step"),
    (dict(step=3e-4), "controller.fs"),
    (dict(devices=[], direct={"f": "nothing"}), "direct"),
    (dict(direct={"f": "fc"}), "devices"),  # f is already driven by the damper
    (dict(excitation_input="ground"), "plant inputs"),
    (dict(output_rate=-1.0), "output_rate"),
])
def test_bad_loop_descriptions_are_named(runner, cases, change, field):
    with pytest.raises(InputError) as error:
        simulate(runner.plant, runner.setup.excitation, **(cases["clipped-optimal"] | change))
    assert error.value.field == field


def test_plant_and_excitation_types_are_checked(runner):
    with pytest.raises(InputError) as error:
        simulate("plant", runner.setup.excitation)
    assert error.value.field == "plant"
    with pytest.raises(InputError) as error:
        simulate(runner.plant, np.zeros(10))
    assert error.value.field == "excitation"


def test_short_record_runs():
    record = GroundMotion("pulse", 0.001, [0.0, 1.0, 0.0])
    response = simulate(three_story_mr_benchmark().state_space(), record)
    assert response.time[-1] == pytest.approx(0.002)


@pytest.mark.parametrize("name", ["bingham-1.5v", "gamota-filisko-1.5v", "bouc-wen-1.5v", "modified-bouc-wen-1.5v",
                                  "table-7.2", "table-9.1"])
def test_every_damper_model_runs_in_the_loop(name):
    """Each preset as a passive damper under the first floor: bounded, dissipative, and it reduces x3."""
    building = three_story_mr_benchmark()
    plant = building.state_space({"f": 1})
    record = el_centro().time_compressed(5)
    damper = PlacedDevice(preset(name), "f", "d1", "d1_dot", ConstantVoltage(1.5))
    response = simulate(plant, record, devices=[damper], duration=3.0)
    bare = simulate(building.state_space(), record, duration=3.0)
    assert np.all(np.isfinite(response["f"]))
    assert response.peaks(["x3"])["x3"] < bare.peaks(["x3"])["x3"]
    power = (response["f"] - response["f"].mean()) * response["d1_dot"]
    assert np.sum(power) > 0


def test_two_devices_match_the_reference():
    building = three_story_mr_benchmark()
    plant = building.state_space({"f1": 1, "f2": 2})
    record = el_centro().time_compressed(5)
    model = preset("table-7.2").with_offset_removed()
    devices = [PlacedDevice(model, "f1", "d1", "d1_dot", ConstantVoltage(2.25)),
               PlacedDevice(model, "f2", "d2", "d2_dot", ConstantVoltage(0.5))]
    fast = simulate(plant, record, devices=devices, duration=0.6)
    slow = simulate_reference(plant, record, devices=devices, duration=0.6)
    for channel in ("x3", "a3", "f1", "f2", "f2_command"):
        assert fast.peaks([channel])[channel] == pytest.approx(slow.peaks([channel])[channel], rel=5e-4), channel


def test_attachments_are_checked():
    with pytest.raises(InputError) as error:
        PlacedDevice("table-7.2", "f", "d1", "d1_dot")
    assert error.value.field == "model"
    with pytest.raises(InputError) as error:
        PlacedDevice(preset("table-7.2"), "f", "d1", "d1_dot", law=2.25)
    assert error.value.field == "law"
    with pytest.raises(InputError) as error:
        simulate(three_story_mr_benchmark().state_space({"f": 1}), el_centro(), devices=["damper"])
    assert error.value.field == "devices"
