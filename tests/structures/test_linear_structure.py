"""Linear structures from an FE model's matrices: condensation, damping, outputs, and the exact
modal response against independent references."""

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
from fe_frames import plane_frame

from aseismic.errors import InputError
from aseismic.excitation import el_centro
from aseismic.linear_systems import modal_properties
from aseismic.simulation import modal_response
from aseismic.structures import LinearStructure, ShearBuilding, ground_influence, story_stiffness


@pytest.fixture(scope="module")
def frame():
    return plane_frame(stories=20, bays=4)  # 300 DOFs, 100 of them massless rotations


def _structure(frame, **options):
    n = frame.mass.shape[0]
    options.setdefault("rayleigh", ((1, 3), 0.02))
    return LinearStructure(frame.mass, frame.stiffness, ground_influence=ground_influence(n, frame.horizontal),
                           dofs={"roof": frame.roof}, **options)


def test_condensation_keeps_the_frequencies_of_the_full_model(frame):
    """The massless rotations condensed statically give the finite eigenvalues of the full pencil
    (K, M), singular M and all (LAPACK's QZ, an independent method)."""
    structure = _structure(frame)
    pencil = scipy.linalg.eig(frame.stiffness, frame.mass, right=False)
    finite = np.sort(pencil[np.isfinite(pencil)].real)
    assert structure.n_coordinates == finite.size == 200
    np.testing.assert_allclose(structure.natural_frequencies_hz()[:20], np.sqrt(finite[:20]) / (2 * np.pi), rtol=1e-8)


def test_rayleigh_damping_holds_its_ratio_at_its_two_modes(frame):
    structure = _structure(frame, rayleigh=((1, 3), 0.02))
    modes = modal_properties(np.linalg.eigvals(structure.state_space().A))
    ratios = modes.damping_ratio[np.argsort(modes.frequency_hz)][::2] if modes.damping_ratio.size > 200 \
        else modes.damping_ratio
    assert ratios[0] == pytest.approx(0.02, rel=1e-6)
    assert ratios[2] == pytest.approx(0.02, rel=1e-6)
    assert ratios[1] < 0.02  # Rayleigh damping dips between its two modes


def test_modal_damping_gives_every_mode_its_ratio():
    structure = LinearStructure(mass=[2.0, 1.0], stiffness=story_stiffness([300.0, 100.0]), modal_damping=[0.01, 0.05])
    modes = modal_properties(np.linalg.eigvals(structure.state_space().A))
    np.testing.assert_allclose(sorted(modes.damping_ratio), [0.01, 0.05], rtol=1e-9)


def test_a_shear_building_is_one_linear_structure():
    building = ShearBuilding(mass=[98.3] * 3, damping=[[175, -50, 0], [-50, 100, -50], [0, -50, 50]],
                             stiffness=1e5 * np.array([[12, -6.84, 0], [-6.84, 13.7, -6.84], [0, -6.84, 6.84]]))
    structure = building.linear_structure().state_space({"f": (0, None)})
    reference = building.state_space({"f": 1})
    pairs = [("x_3", "x3"), ("v_2", "v2"), ("a_3", "a3"), ("d2", "d2"), ("d1_dot", "d1_dot")]
    for s in (2j * np.pi * 3.0, 2j * np.pi * 17.0):
        ours, theirs = structure(s), reference(s)
        for mine, seed in pairs:
            np.testing.assert_allclose(ours[structure.output_labels.index(mine)],
                                       theirs[reference.output_labels.index(seed)], rtol=1e-10)


def _newmark_modal_roof(structure, motion, substeps=20):
    """Independent reference: real modes of the condensed model (classical damping), each mode an
    SDOF integrated by the average-acceleration Newmark method on a step dt/substeps with the
    record interpolated linearly, superposed at the roof."""
    omega2, shapes = scipy.linalg.eigh(structure.stiffness, structure.mass)
    omega = np.sqrt(omega2)
    zeta = np.diag(shapes.T @ structure.damping @ shapes) / (2 * omega)
    gamma = shapes.T @ structure.participation["xg_dd"]
    h = motion.dt / substeps
    times = np.arange(len(motion)) * motion.dt
    fine = np.interp(np.arange((len(motion) - 1) * substeps + 1) * h, times, motion.acceleration)
    q, v = np.zeros_like(omega), np.zeros_like(omega)
    acc = -gamma * fine[0]
    k_eff = omega2 + 2 * zeta * omega * 2 / h + 4 / h**2
    roof_row = structure.recovery[structure.dofs["roof"]] @ shapes
    roof = np.empty(len(motion))
    roof[0] = 0.0
    for step in range(1, fine.size):
        load = -gamma * fine[step]
        rhs = load + (4 / h**2) * q + (4 / h) * v + acc + 2 * zeta * omega * (2 / h * q + v)
        q_next = rhs / k_eff
        v_next = 2 / h * (q_next - q) - v
        acc = 4 / h**2 * (q_next - q) - 4 / h * v - acc
        q, v = q_next, v_next
        if step % substeps == 0:
            roof[step // substeps] = roof_row @ q
    return roof


def test_uncontrolled_roof_peak_matches_modal_superposition(frame):
    structure = _structure(frame)
    motion = el_centro()
    ours = modal_response(structure.state_space(), motion, ["x_roof"])["x_roof"]
    reference = _newmark_modal_roof(structure, motion)
    assert np.max(np.abs(ours)) == pytest.approx(np.max(np.abs(reference)), rel=5e-3)  # the acceptance
    assert np.max(np.abs(ours - reference)) < 1e-4 * np.max(np.abs(reference))  # measured 1.0e-5: Newmark's step


def test_viscous_dampers_between_named_dofs_match_the_state_space_reference(frame):
    """Dampers make the damping non-classical; the complex modes stay exact. Reference: the dense
    state-space solution (scipy's lsim, first-order hold). El Centro's first sample is not zero, so
    this also holds the start from rest (a filter started as if the record stepped up from zero one
    sample earlier was 0.1 % off)."""
    first, second = frame.floors[0], frame.floors[1]
    structure = _structure(frame).with_viscous_dampers({"d1": ((first, None), 2.0e7), "d2": ((second, first), 2.0e7)})
    system = structure.state_space()
    motion = el_centro()
    ours = modal_response(system, motion, ["x_roof", "f_d1"])
    times = np.arange(len(motion)) * motion.dt
    ground = system.input_labels.index("xg_dd")
    rows = [system.output_labels.index(name) for name in ("x_roof", "f_d1")]
    dense = scipy.signal.StateSpace(system.A, system.B[:, [ground]], system.C[rows], system.D[rows][:, [ground]])
    _, reference, _ = scipy.signal.lsim(dense, motion.acceleration, times, interp=True)
    for column, name in enumerate(("x_roof", "f_d1")):
        peak = np.max(np.abs(reference[:, column]))
        assert ours.peaks([name])[name] == pytest.approx(peak, rel=5e-3)  # the acceptance
        np.testing.assert_allclose(ours[name], reference[:, column], atol=1e-9 * peak)  # both exact: 2e-13 measured
    def first_mode_damping(structure):
        modes = modal_properties(np.linalg.eigvals(structure.state_space().A))
        return modes.damping_ratio[np.argmin(modes.frequency_hz)]

    assert first_mode_damping(structure) > first_mode_damping(_structure(frame)) + 1e-3  # the dampers damp


def test_modal_truncation_keeps_the_roof_response(frame):
    structure = _structure(frame)
    motion = el_centro()
    full = modal_response(structure.state_space(), motion, ["x_roof"]).peaks(["x_roof"])["x_roof"]
    reduced = modal_response(structure.reduced(12).state_space(), motion, ["x_roof"]).peaks(["x_roof"])["x_roof"]
    assert reduced == pytest.approx(full, rel=1e-2)


@pytest.mark.parametrize(("options", "field"), [
    (dict(damping=np.eye(3), rayleigh=((1, 2), 0.02)), "rayleigh"),
    (dict(dofs={"top": 3}), "dofs.top"),
    (dict(ground_influence=[1.0, 1.0]), "ground_influence"),
    (dict(drifts={"d": (2,)}), "drifts.d"),
])
def test_bad_inputs_name_their_field(options, field):
    with pytest.raises(InputError) as error:
        LinearStructure(mass=[1.0, 1.0, 1.0], stiffness=story_stiffness([3.0, 2.0, 1.0]), **options)
    assert error.value.field == field


def test_a_device_on_a_massless_dof_is_refused():
    structure = LinearStructure(mass=[[2.0, 0.0], [0.0, 0.0]], stiffness=[[12.0, -6.0], [-6.0, 4.0]])
    with pytest.raises(InputError, match="no mass") as error:
        structure.state_space({"f": (1, None)})
    assert error.value.field == "devices.f"


def test_a_singular_massless_block_is_refused():
    with pytest.raises(InputError, match="massless") as error:
        LinearStructure(mass=[[1.0, 0.0], [0.0, 0.0]], stiffness=[[1.0, 0.0], [0.0, 0.0]])
    assert error.value.field == "stiffness"


def test_the_base_shear_is_the_sum_of_the_inertia_forces():
    """Statically the whole mass follows the ground (V = Σm ẍg); at every instant V = Σ m_i a_i."""
    mass = [2.0e3, 1.5e3, 1.0e3]
    structure = LinearStructure(mass=mass, stiffness=story_stiffness([3e6, 2e6, 1e6]), modal_damping=0.02,
                                dofs={"1": 0, "2": 1, "3": 2}).with_viscous_dampers({"v": ((0, None), 5e4)})
    system = structure.state_space({"f": (1, 0)})
    rows = [system.output_labels.index(name) for name in ("base_shear", "a_1", "a_2", "a_3")]
    assert float(system.dcgain()[rows[0], 0]) == pytest.approx(sum(mass), rel=1e-9)
    response = modal_response(system, el_centro(), ["base_shear", "a_1", "a_2", "a_3"])
    inertia = sum(m * response[f"a_{k}"] for k, m in enumerate(mass, start=1))
    np.testing.assert_allclose(response["base_shear"], inertia, atol=1e-9 * np.max(np.abs(inertia)))
