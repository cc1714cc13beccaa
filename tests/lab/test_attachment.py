"""The rig's optional compliant attachment between the device in the bracing's place and floor 1:
its physics (a stiff one is rigid, the static spring, the node's mode), the MR damper on its node
(rest, the DSP's x_d, the step), and bad input."""

import dataclasses

import control as ct
import numpy as np
import pytest

from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.lab.damper_rig import STEP, simulate
from aseismic.lab.in_place import table_drive
from aseismic.lab.rig import CompliantAttachment
from aseismic.semiactive import ConstantVoltage

STIFFNESS, MASS = 1.25e6, 2.0
"""N/m, kg: the counterfactual of docs/laboratory.md §8 (passive-on's peak x_d/x_1 = 0.754)."""


def _attached(rig, stiffness=STIFFNESS, mass=MASS):
    return dataclasses.replace(rig, attachment=CompliantAttachment(stiffness, mass))


@pytest.fixture(scope="module")
def damper_rig():
    rig = notre_dame_damper()
    return dataclasses.replace(rig, rig=_attached(rig.rig))


@pytest.fixture(scope="module")
def drive(damper_rig):
    """0.6 s of 0–20 Hz table drive at 0.1 g, after 0.01 s of rest."""
    return table_drive(damper_rig, 1.0, (0.0, 20.0), 6000, 3, 100)


def _frequencies(plant) -> np.ndarray:
    poles = np.linalg.eigvals(np.asarray(plant.A, float))
    return np.sort(np.abs(poles[poles.imag > 0])) / (2 * np.pi)


@pytest.mark.parametrize("attached", [True, False])
def test_a_stiff_attachment_leaves_the_rigid_rigs_modes(attached):
    rigid = notre_dame_bracing()
    stiff = _frequencies(_attached(rigid, stiffness=1e12).plant(attached, floor_force=True))
    expected = _frequencies(rigid.plant(attached, floor_force=True))
    assert stiff[:expected.size] == pytest.approx(expected, rel=1e-4)  # the node's mass is floor 1's
    assert stiff[-1] > 1e5  # the node's own mode, far above


def test_a_force_on_the_node_stretches_the_spring_by_f_over_k():
    rigid = notre_dame_bracing()
    plant = _attached(rigid).plant(attached=False, table_locked=True, floor_force=True)
    static = _static(plant)
    x1 = _static(rigid.plant(attached=False, table_locked=True, floor_force=True))["x1"]
    assert static["x1"] == pytest.approx(x1, rel=1e-9)
    assert static["x_n"] == pytest.approx(x1 + 1.0 / STIFFNESS, rel=1e-9)


def _static(plant) -> dict:
    """Output name → static response to one newton on the floor-force input."""
    a, b, c, d = (np.asarray(m, float) for m in (plant.A, plant.B, plant.C, plant.D))
    column = list(plant.input_labels).index("f1")
    gain = d[:, column] - c @ np.linalg.solve(a, b[:, column])
    return dict(zip(plant.output_labels, gain))


def test_the_nodes_mode_is_near_the_spring_on_its_mass():
    plant = _attached(notre_dame_bracing()).plant(attached=False, floor_force=True)
    assert _frequencies(plant)[-1] == pytest.approx(np.sqrt(STIFFNESS / MASS) / (2 * np.pi), rel=0.02)


def test_the_damper_rests_on_its_node_under_the_preload(damper_rig):
    run = simulate(damper_rig, np.zeros(200), 0.0)
    f, x_d, x1 = run.channels["f"], run.channels["x_d"], run.channels["x1"]
    assert f == pytest.approx(damper_rig.damper.k1 * (x_d - damper_rig.damper.x0), rel=1e-9)
    assert x_d - x1 == pytest.approx(-f / STIFFNESS, rel=1e-6)  # the spring carries the preload
    assert np.ptp(x_d) < 1e-12


def test_the_dsp_reads_x_d_on_the_node(damper_rig, drive):
    """A controller whose desired force is x_d itself: at each sample it is the node's displacement
    about its rest (the LVDT zeroed; to its noise floor), not floor 1's."""
    reader = ct.ss([], [], [], [[1.0, 0.0]], inputs=["x_d", "f"], outputs=["fc"])
    run = simulate(damper_rig, drive[:2000], control=DigitalController(reader, fs=1000.0),
              law=ConstantVoltage(2.25))
    samples = slice(0, None, 10)
    read, x_d, x1 = (run.channels[name][samples] for name in ("fc", "x_d", "x1"))
    noise = 10 * damper_rig.rig.sensors["x_d"].noise
    assert np.max(np.abs(read - (x_d - x_d[0]))) < noise < np.max(np.abs(x_d - x1))


def test_halving_the_step_changes_the_peaks_by_under_0_1_percent(damper_rig, drive):
    coarse = simulate(damper_rig, drive, 2.25).channels
    time = np.arange(drive.size) * STEP
    fine = simulate(damper_rig, np.interp(np.arange(2 * drive.size - 1) * STEP / 2, time, drive), 2.25,
                    step=STEP / 2).channels
    for name in ("x1", "x3", "a1", "a3", "x_d", "f"):
        peak = np.max(np.abs(coarse[name] - coarse[name][0]))
        assert np.max(np.abs(fine[name] - fine[name][0])) == pytest.approx(peak, rel=1e-3), name


@pytest.mark.parametrize("call, field", [
    (lambda: CompliantAttachment(stiffness=0.0, mass=MASS), "attachment.stiffness"),
    (lambda: CompliantAttachment(stiffness=STIFFNESS, mass=-1.0), "attachment.mass"),
    (lambda: CompliantAttachment(stiffness=np.nan, mass=MASS), "attachment.stiffness"),
    (lambda: _attached(notre_dame_bracing(), mass=1e3), "attachment.mass"),
    (lambda: dataclasses.replace(notre_dame_bracing(), attachment=(STIFFNESS, MASS)), "rig.attachment"),
])
def test_bad_input_names_the_field(call, field):
    with pytest.raises(InputError) as error:
        call()
    assert error.value.field == field
