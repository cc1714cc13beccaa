"""Shear buildings: physics of the state-space model and validation of M, C, K."""

import numpy as np
import pytest

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.structures import ShearBuilding


@pytest.fixture
def building():
    return three_story_mr_benchmark()


@pytest.fixture
def plant(building):
    return building.state_space({"f": 1})


def test_frequencies_are_the_undamped_eigenfrequencies(building, plant):
    poles = np.linalg.eigvals(plant.A)
    damped = np.sort(np.abs(poles[poles.imag > 0])) / (2 * np.pi)
    np.testing.assert_allclose(building.natural_frequencies_hz(), damped, rtol=1e-3)
    assert np.all(poles.real < 0)
    assert np.all((building.damping_ratios() > 0) & (building.damping_ratios() < 0.02))


def test_static_gains_follow_the_stiffness(building, plant):
    outputs = plant.output_labels
    x = [outputs.index(f"x{i}") for i in (1, 2, 3)]
    gain = plant.dcgain()
    ground = -np.linalg.solve(building.stiffness, building.mass @ np.ones(3))
    np.testing.assert_allclose(gain[x, 0], ground, rtol=1e-9)
    force = np.linalg.solve(building.stiffness, building.device_location(1))
    np.testing.assert_allclose(gain[x, 1], force, rtol=1e-9)
    assert gain[x[0], 1] < 0, "a positive damper force pushes the first floor back"


def test_absolute_acceleration_is_relative_plus_ground(plant):
    outputs = plant.output_labels
    omega = 2 * np.pi * 7.0
    response = plant(1j * omega)  # outputs x inputs at s = jω
    for i in (1, 2, 3):
        x, a = response[outputs.index(f"x{i}"), 0], response[outputs.index(f"a{i}"), 0]
        assert a == pytest.approx(1 + (1j * omega) ** 2 * x, rel=1e-9)


def test_drifts_and_velocities(plant):
    outputs = plant.output_labels
    c = np.asarray(plant.C)
    row = {name: c[outputs.index(name)] for name in outputs}
    np.testing.assert_allclose(row["d2"], row["x2"] - row["x1"])
    np.testing.assert_allclose(row["d1"], row["x1"])
    np.testing.assert_allclose(row["d3_dot"], row["v3"] - row["v2"])


def test_device_between_two_floors_acts_on_both():
    building = ShearBuilding(mass=[1.0, 1.0], damping=np.zeros((2, 2)), stiffness=[[2.0, -1.0], [-1.0, 1.0]])
    np.testing.assert_array_equal(building.device_location(2), [1.0, -1.0])


@pytest.mark.parametrize("field, matrices", [
    ("mass", dict(mass=[[1.0, 2.0, 3.0]], damping=np.eye(3), stiffness=np.eye(3))),
    ("stiffness", dict(mass=np.eye(2), damping=np.eye(2), stiffness=[[2.0, -1.0], [-0.5, 1.0]])),
    ("stiffness", dict(mass=np.eye(2), damping=np.eye(2), stiffness=[[1.0, -2.0], [-2.0, 1.0]])),
    ("damping", dict(mass=np.eye(2), damping=[[-1.0, 0.0], [0.0, 1.0]], stiffness=np.eye(2))),
    ("mass", dict(mass=[1.0, np.nan], damping=np.eye(2), stiffness=np.eye(2))),
    ("mass", dict(mass=[0.0, 1.0], damping=np.eye(2), stiffness=np.eye(2))),
    ("damping", dict(mass=np.eye(2), damping=np.eye(3), stiffness=np.eye(2))),
])
def test_bad_matrices_are_refused_by_name(field, matrices):
    with pytest.raises(InputError) as error:
        ShearBuilding(**matrices)
    assert error.value.field == field


@pytest.mark.parametrize("floor", [0, 4, 1.5])
def test_device_floor_must_be_in_the_building(building, floor):
    with pytest.raises(InputError) as error:
        building.state_space({"f": floor})
    assert error.value.field == "floor"
