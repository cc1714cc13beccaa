"""An H2/LQG design with several control inputs: four actuators on a reduced FE frame."""

import control as ct
import numpy as np
import pytest
from fe_frames import plane_frame

from aseismic.design import lqg_controller, rms_response
from aseismic.design.lqg import demand_names
from aseismic.errors import InputError
from aseismic.structures import LinearStructure, ground_influence

ACTUATORS = [f"f{story}" for story in range(1, 5)]


@pytest.fixture(scope="module")
def plant():
    """The 20-story, 300-DOF frame in its 12 lowest modes, with an ideal actuator in each of the four
    lowest stories; floors 1-4 and the roof measured."""
    frame = plane_frame()
    floors = {f"floor{k}": frame.floors[k - 1] for k in range(1, 5)}
    structure = LinearStructure(frame.mass, frame.stiffness, rayleigh=((1, 3), 0.02),
                                ground_influence=ground_influence(frame.mass.shape[0], frame.horizontal),
                                dofs={**floors, "roof": frame.roof}).reduced(12)
    stories = {name: (frame.floors[k], frame.floors[k - 1] if k else None) for k, name in enumerate(ACTUATORS)}
    return structure.state_space(stories)


def _closed_loop(plant, controller):
    """Ideal actuators, f_j = fc_j: the plant and the controller's states together."""
    inputs, outputs = list(plant.input_labels), list(plant.output_labels)
    a, b, c, d = (np.asarray(m) for m in (plant.A, plant.B, plant.C, plant.D))
    measured = [outputs.index(name) for name in controller.input_labels[:-len(ACTUATORS)]]
    ground, forces = inputs.index("xg_dd"), [inputs.index(name) for name in ACTUATORS]
    ac, bc, cc = (np.asarray(m) for m in (controller.A, controller.B, controller.C))
    bc_y, bc_u = bc[:, :len(measured)], bc[:, len(measured):]
    b_u, d_mu = b[:, forces], d[np.ix_(measured, forces)]
    closed_a = np.block([[a, b_u @ cc], [bc_y @ c[measured], ac + (bc_y @ d_mu + bc_u) @ cc]])
    closed_b = np.vstack([b[:, [ground]], bc_y @ d[measured][:, [ground]]])
    roof = outputs.index("x_roof")
    closed_c = np.hstack([c[[roof]], d[np.ix_([roof], forces)] @ cc])
    return ct.ss(closed_a, closed_b, closed_c, np.zeros((1, 1)), inputs=["xg_dd"], outputs=["x_roof"])


def test_four_actuators_reduce_the_roof_response(plant):
    measurements = [f"a_floor{k}" for k in range(1, 5)] + ["a_roof"]
    design = lqg_controller(plant, measurements=measurements, control=ACTUATORS, disturbance="xg_dd",
                            weights={"x_roof": 1.0}, control_weight=1e-14, noise_ratio=50.0)
    assert design.controller.output_labels == demand_names(ACTUATORS) == ["fc_f1", "fc_f2", "fc_f3", "fc_f4"]
    assert design.controller.input_labels == measurements + ACTUATORS
    assert design.state_gain.shape == (4, plant.nstates)
    closed = _closed_loop(plant, design.controller)
    assert np.max(np.linalg.eigvals(closed.A).real) < 0
    open_loop = ct.ss(plant.A, plant.B[:, [0]], plant.C[[plant.output_labels.index("x_roof")]], [[0.0]],
                      inputs=["xg_dd"], outputs=["x_roof"])
    uncontrolled = rms_response(open_loop, disturbance="xg_dd", spectral_density=1.0)["x_roof"]
    controlled = rms_response(closed, disturbance="xg_dd", spectral_density=1.0)["x_roof"]
    assert controlled < 0.8 * uncontrolled


def test_an_empty_control_list_is_refused(plant):
    with pytest.raises(InputError) as error:
        lqg_controller(plant, measurements=["a_roof"], control=[], disturbance="xg_dd", weights={"x_roof": 1.0},
                       control_weight=1.0, noise_ratio=1.0)
    assert error.value.field == "control"
