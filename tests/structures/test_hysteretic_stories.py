"""Yielding stories (Bouc–Wen and bilinear) in the compiled loop: the reference path, the energy
balance and the hysteresis that yielding leaves; the bilinear spring's loop against its closed form."""

import numpy as np
import pytest

from aseismic.devices import BilinearParameters, simulate_prescribed
from aseismic.errors import InputError
from aseismic.excitation import GroundMotion, el_centro
from aseismic.semiactive import ConstantVoltage
from aseismic.simulation import PlacedDevice, simulate
from aseismic.simulation.energy import energy_balance
from aseismic.simulation.reference import simulate_reference
from aseismic.structures import LinearStructure, story_stiffness
from aseismic.structures.hysteretic import BilinearStory, BoucWenStory, hysteretic_energy

KINDS = {"bouc-wen": lambda k: BoucWenStory(stiffness=k, yield_drift=1.5e-3, post_yield_ratio=0.1, n=2.0),
         "bilinear": lambda k: BilinearStory(stiffness=k, yield_drift=1.5e-3, post_yield_ratio=0.1)}
BETWEEN = {f"h{k}": (k - 1, k - 2 if k > 1 else None) for k in (1, 2, 3)}


@pytest.fixture(scope="module", params=list(KINDS))
def runs(request):
    """A three-story scaled frame whose stories yield under El Centro at twice its intensity, 5x
    faster (its first 2.5 s, the strong motion: the reference path is slow); its stories, the
    compiled loop and the reference: solve_ivp for the smooth Bouc–Wen stories; for the bilinear
    ones, whose ``ż`` jumps at each yield and unloading, the compiled loop at a quarter of its step
    (its return map is exact for a linear drift over a step; what remains is the plant–device
    coupling, of second order in the step)."""
    stories = [KINDS[request.param](k) for k in (1.2e6, 1.0e6, 0.8e6)]
    structure = LinearStructure(mass=[98.3] * 3, stiffness=story_stiffness([s.linear_stiffness for s in stories]),
                                modal_damping=0.02, dofs={"1": 0, "2": 1, "3": 2})
    plant = structure.state_space(BETWEEN)
    devices = [PlacedDevice(story.model(), force_input=name, displacement=f"stroke_{name}",
                            velocity=f"stroke_{name}_dot", law=ConstantVoltage(0.0))
               for story, name in zip(stories, BETWEEN)]
    record = el_centro().scaled(2.0).time_compressed(5.0)
    motion = GroundMotion("el-centro-strong-part", record.dt, record.acceleration[: int(2.5 / record.dt)])
    fast = simulate(plant, motion, devices=devices)
    if request.param == "bilinear":  # a discontinuous ż defeats an adaptive solver: the loop at a quarter of its step
        slow = simulate(plant, motion, devices=devices, step=fast.provenance["step"] / 4)
    else:
        slow = simulate_reference(plant, motion, devices=devices, rtol=1e-8, atol=1e-12)
    return stories, structure, motion, fast, slow


def test_the_stories_yield(runs):
    stories, _, _, fast, _ = runs
    drift = np.max(np.abs(fast["stroke_h1"]))
    assert drift > 1.3 * stories[0].yield_drift
    energy = hysteretic_energy(stories[0], fast["stroke_h1"], fast["h1"], fast.time)
    assert energy > 0.0


@pytest.mark.parametrize("channel", ["x_3", "a_3", "stroke_h1", "h1", "h3"])
def test_the_compiled_loop_follows_the_reference_path(runs, channel):
    _, _, _, fast, slow = runs
    assert fast.peaks([channel])[channel] == pytest.approx(slow.peaks([channel])[channel], rel=5e-3)


def test_the_energy_balances(runs):
    """Input = kinetic + strain + damping + the stories' hysteretic work, within 1 % of the input."""
    stories, structure, motion, fast, _ = runs
    energies = energy_balance(structure, fast, motion, {name: f"stroke_{name}" for name in BETWEEN})
    assert abs(energies["balance"][-1]) < 0.01 * np.max(energies["input"])
    dissipated = sum(hysteretic_energy(story, fast[f"stroke_{name}"], fast[name], fast.time)
                     for story, name in zip(stories, BETWEEN))
    assert 0.05 * energies["input"][-1] < dissipated < energies["input"][-1]


def test_the_bilinear_loop_is_its_parallelogram():
    """Two drift cycles of amplitude Y = 4 D: the force stays within ±α D, is α D on the loading
    branch past yield, and each cycle dissipates the parallelogram's 4 α D (Y − D) (to the
    trapezoidal rule's error at 20,000 samples a cycle)."""
    spring = BilinearParameters(alpha=1.8e6, z_max=1.5e-3)
    amplitude = 4 * spring.z_max
    time = np.linspace(0.0, 2.0, 40_001)  # two cycles of 1 Hz
    drift = amplitude * np.sin(2 * np.pi * time)
    velocity = 2 * np.pi * amplitude * np.cos(2 * np.pi * time)
    force = simulate_prescribed(spring, time, drift, 0.0, velocity=velocity).force
    assert np.max(np.abs(force)) == pytest.approx(spring.yield_force, rel=1e-12)
    quarter = np.argmin(np.abs(time - 0.25))  # the first peak of the drift, on the loading branch
    assert force[quarter] == pytest.approx(spring.yield_force, rel=1e-12)
    second = time >= 1.0
    work = np.sum(0.5 * (force[second][1:] + force[second][:-1]) * np.diff(drift[second]))
    assert work == pytest.approx(4 * spring.yield_force * (amplitude - spring.z_max), rel=1e-4)
    story = BilinearStory(stiffness=2.0e6, yield_drift=1.5e-3, post_yield_ratio=0.1)
    assert story.model() == spring and story.linear_stiffness == pytest.approx(2.0e5)


def test_story_parameters_are_checked():
    with pytest.raises(InputError) as error:
        BoucWenStory(stiffness=1e6, yield_drift=1e-3, post_yield_ratio=1.5)
    assert error.value.field == "post_yield_ratio"
    with pytest.raises(InputError) as error:
        BilinearStory(stiffness=1e6, yield_drift=-1e-3)
    assert error.value.field == "yield_drift"
    with pytest.raises(InputError) as error:
        BilinearParameters(alpha=1e6, z_max=0.0)
    assert error.value.field == "z_max"
