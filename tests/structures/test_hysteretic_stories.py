"""Yielding (Bouc–Wen) stories in the compiled loop: the reference path, the energy balance and the
hysteresis that yielding leaves."""

import numpy as np
import pytest

from aseismic.excitation import GroundMotion, el_centro
from aseismic.semiactive import ConstantVoltage
from aseismic.simulation import PlacedDevice, simulate
from aseismic.simulation.energy import energy_balance
from aseismic.simulation.reference import simulate_reference
from aseismic.structures import LinearStructure, story_stiffness
from aseismic.structures.hysteretic import BoucWenStory, hysteretic_energy

STORIES = [BoucWenStory(stiffness=1.2e6, yield_drift=1.5e-3, post_yield_ratio=0.1, n=2.0),
           BoucWenStory(stiffness=1.0e6, yield_drift=1.5e-3, post_yield_ratio=0.1, n=2.0),
           BoucWenStory(stiffness=0.8e6, yield_drift=1.5e-3, post_yield_ratio=0.1, n=2.0)]
BETWEEN = {f"h{k}": (k - 1, k - 2 if k > 1 else None) for k in (1, 2, 3)}


@pytest.fixture(scope="module")
def runs():
    """A three-story scaled frame whose stories yield under El Centro at twice its intensity, 5x
    faster (its first 2.5 s, the strong motion: the reference path is slow); the compiled loop and
    the solve_ivp reference."""
    structure = LinearStructure(mass=[98.3] * 3, stiffness=story_stiffness([s.linear_stiffness for s in STORIES]),
                                modal_damping=0.02, dofs={"1": 0, "2": 1, "3": 2})
    plant = structure.state_space(BETWEEN)
    devices = [PlacedDevice(story.model(), force_input=name, displacement=f"stroke_{name}",
                          velocity=f"stroke_{name}_dot", law=ConstantVoltage(0.0))
               for story, name in zip(STORIES, BETWEEN)]
    record = el_centro().scaled(2.0).time_compressed(5.0)
    motion = GroundMotion("el-centro-strong-part", record.dt, record.acceleration[: int(2.5 / record.dt)])
    fast = simulate(plant, motion, devices=devices)
    slow = simulate_reference(plant, motion, devices=devices, rtol=1e-8, atol=1e-12)
    return structure, motion, fast, slow


def test_the_stories_yield(runs):
    _, _, fast, _ = runs
    drift = np.max(np.abs(fast["stroke_h1"]))
    assert drift > 1.3 * STORIES[0].yield_drift
    energy = hysteretic_energy(STORIES[0], fast["stroke_h1"], fast["h1"], fast.time)
    assert energy > 0.0


@pytest.mark.parametrize("channel", ["x_3", "a_3", "stroke_h1", "h1", "h3"])
def test_the_compiled_loop_follows_the_reference_path(runs, channel):
    _, _, fast, slow = runs
    assert fast.peaks([channel])[channel] == pytest.approx(slow.peaks([channel])[channel], rel=5e-3)


def test_the_energy_balances(runs):
    """Input = kinetic + strain + damping + the stories' hysteretic work, within 1 % of the input."""
    structure, motion, fast, _ = runs
    energies = energy_balance(structure, fast, motion, {name: f"stroke_{name}" for name in BETWEEN})
    assert abs(energies["balance"][-1]) < 0.01 * np.max(energies["input"])
    dissipated = sum(hysteretic_energy(story, fast[f"stroke_{name}"], fast[name], fast.time)
                     for story, name in zip(STORIES, BETWEEN))
    assert 0.05 * energies["input"][-1] < dissipated < energies["input"][-1]


def test_story_parameters_are_checked():
    from aseismic.errors import InputError

    with pytest.raises(InputError) as error:
        BoucWenStory(stiffness=1e6, yield_drift=1e-3, post_yield_ratio=1.5)
    assert error.value.field == "post_yield_ratio"
