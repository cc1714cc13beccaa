"""The switching semi-active laws (Jansen and Dyke 2000): each law's command on a few states,
against a hand computation of its published definition."""

import control as ct
import numpy as np
import pytest

from aseismic.design.switching import (
    absolute_rate_demands,
    lyapunov_demands,
    lyapunov_matrix,
    stroke_rate_demands,
)
from aseismic.errors import DesignError
from aseismic.semiactive import DissipativeSwitch, ModulatedFriction, _kernels
from aseismic.structures import LinearStructure

V_MAX = 2.25


def _command(law, signal, force):
    return _kernels.command(law.kind, law.parameter, signal, force, np.zeros(_kernels.MEMORY_SIZE))


@pytest.mark.parametrize(("signal", "force", "volts"), [(0.2, 30.0, V_MAX), (-0.2, 30.0, 0.0), (-0.2, -30.0, V_MAX),
                                                       (0.2, -30.0, 0.0), (0.0, 30.0, 0.0), (0.2, 0.0, 0.0)])
def test_the_switch_is_on_while_the_device_removes_energy(signal, force, volts):
    assert _command(DissipativeSwitch(V_MAX, "s_f"), signal, force) == volts


def _oscillator():
    structure = LinearStructure(mass=[100.0], stiffness=[[4.0e5]], modal_damping=0.05, dofs={"1": 0})
    return structure.state_space({"f": (0, None)})


def test_the_lyapunov_matrix_solves_its_equation_by_hand():
    """vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) = −vec(Q), solved with numpy alone."""
    plant = _oscillator()
    a = np.asarray(plant.A)
    q = np.diag([1.0, 0.0])
    kron = np.kron(np.eye(2), a.T) + np.kron(a.T, np.eye(2))
    by_hand = np.linalg.solve(kron, -q.reshape(-1, order="F")).reshape(2, 2, order="F")
    np.testing.assert_allclose(lyapunov_matrix(a, q), by_hand, rtol=1e-10)


def test_an_unstable_structure_has_no_lyapunov_law():
    with pytest.raises(DesignError):
        lyapunov_matrix([[0.1]], [[1.0]])


def test_the_lyapunov_signal_is_minus_b_transpose_p_on_the_estimate():
    plant = _oscillator()
    law = lyapunov_demands(plant, controls=["f"], measurements=["a_1"], disturbance="xg_dd", weights={"x_1": 1.0})
    p = lyapunov_matrix(plant.A, np.outer(plant.C[0], plant.C[0]))  # x_1 is the first output
    b_f = np.asarray(plant.B)[:, 1]
    np.testing.assert_allclose(np.asarray(law.C)[0], -b_f @ p, rtol=1e-9)
    estimate = np.array([0.01, -0.3])  # m, m/s: moving back toward rest, fast
    signal = float(np.asarray(law.C)[0] @ estimate)
    assert signal == pytest.approx(-(b_f @ p @ estimate))
    # B_f = [0, −1/m], so s = (P12 x + P22 v) / m: of the sign of the velocity here. A force f pushes
    # the floor by −f, so the law is on for the force of the velocity's sign, the one that opposes it.
    assert signal < 0
    law_volts = {force: _command(DissipativeSwitch(V_MAX, "s_f"), signal, force) for force in (50.0, -50.0)}
    expected = {force: V_MAX if signal * force > 0 else 0.0 for force in (50.0, -50.0)}
    assert law_volts == expected
    assert law_volts == {50.0: 0.0, -50.0: V_MAX}


def test_maximum_energy_switches_on_force_and_stroke_rate_of_one_sign():
    law = stroke_rate_demands({"f1": "stroke_f1_dot", "f2": "stroke_f2_dot"})
    signals = np.asarray(law.D) @ np.array([0.05, -0.05])  # m/s
    switch = DissipativeSwitch(V_MAX, "s_f1")
    assert [_command(switch, s, 40.0) for s in signals] == [V_MAX, 0.0]  # resisting, then pushing along


def test_bang_bang_adds_the_ground_velocity_across_a_device_from_the_ground():
    law = absolute_rate_demands({"f1": "stroke_f1_dot", "f2": "stroke_f2_dot"}, {"f1": 1.0, "f2": 0.0}, "a_xg_dd")
    t = np.linspace(0.0, 1.0, 1001)
    ground, stroke_rate = np.full_like(t, 2.0), np.full_like(t, -0.5)  # m/s², m/s
    response = ct.forced_response(law, t, np.vstack([ground, stroke_rate, stroke_rate]))
    s1, s2 = response.outputs[:, -1]
    assert s1 == pytest.approx(-0.5 + 2.0 * 1.0, rel=1e-6)  # the ground has gained 2 m/s
    assert s2 == pytest.approx(-0.5)  # between two floors: the stroke rate alone
    switch = DissipativeSwitch(V_MAX, "s_f1")
    assert (_command(switch, s1, 40.0), _command(switch, s2, 40.0)) == (V_MAX, 0.0)


def test_modulated_friction_follows_the_last_extremum_of_the_deformation():
    """By hand: s = g_n Δ rises to 3, falls to −2, rises again. P[s] is 0 until the first turn, then 3
    (the top), then −2 (the bottom); the device is on while |f| < |P[s]|."""
    law = ModulatedFriction(V_MAX, "s_f1")
    memory = np.zeros(_kernels.MEMORY_SIZE)
    signals = [0.0, 1.0, 3.0, 2.0, 0.0, -2.0, -1.0, 0.0]
    forces = [0.0, 2.0, 2.5, 2.9, 3.1, 1.0, 1.5, 2.5]
    volts = [_kernels.command(law.kind, law.parameter, s, f, memory) for s, f in zip(signals, forces)]
    #        P:  0    0    0    3      3    3      -2      -2
    assert volts == [0.0, 0.0, 0.0, V_MAX, 0.0, V_MAX, V_MAX, 0.0]
    assert memory[2] == -2.0
