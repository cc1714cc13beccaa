"""The fast exact paths give what the general ones give: a loop without devices over longer exact
steps, a classically damped structure's modes from M⁻¹K alone; and the plain fixed-step RK4 loop
the benchmarks time the engine against computes the same closed loop."""

import control as ct
import numpy as np
import pytest
from scipy.signal import lsim

from aseismic.devices.models import BinghamParameters
from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.errors import SimulationError
from aseismic.excitation import el_centro
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.signals import DESIRED_FORCE, FORCE
from aseismic.simulation import PlacedDevice, engine, modal, modal_response, simulate
from aseismic.simulation.reference import simulate_plain_rk4
from aseismic.simulation.strategies import StrategyRunner
from aseismic.structures import LinearStructure, ShearBuilding, ground_influence, story_stiffness
from aseismic.structures.frames import plane_frame


@pytest.fixture(scope="module")
def runner():
    return StrategyRunner(table_8_1.setup(table_8_1.Options()))


def assert_close(fast, slow, rtol):
    assert fast.channels.keys() == slow.channels.keys()
    np.testing.assert_array_equal(fast.time, slow.time)
    for name, values in slow.channels.items():
        np.testing.assert_allclose(fast[name], values, rtol=0, atol=rtol * max(np.abs(values).max(), 1e-300),
                                   err_msg=name)
    assert fast.provenance == slow.provenance


def test_the_exact_stride_of_the_table_8_1_loop():
    """0.2 ms steps, a 2 ms record, outputs and controller at 1 kHz: exact 1 ms steps; none where
    the record's interval is no whole number of steps or the run goes past the record's end."""
    record = el_centro().time_compressed(5)
    assert engine._exact_stride(record, 2e-4, 39940, [5, 5]) == 5
    assert engine._exact_stride(record, 2e-4, 39940, [10]) == 10
    assert engine._exact_stride(record, 3e-4, 100, [1]) == 1
    assert engine._exact_stride(record, 2e-4, 50000, [5]) == 1


@pytest.mark.parametrize("case", ["uncontrolled", "ideal-active"])
def test_a_loop_without_devices_over_exact_steps_gives_the_fine_steps_response(runner, monkeypatch, case):
    """Every channel within 1e-11 of its peak of the run at the asked-for 0.2 ms step (rounding only)."""
    design = runner.design(runner.setup.ideal_active_regulated(), 1e-4)
    options = {"uncontrolled": {}, "ideal-active": dict(controller=runner.controller(design),
                                                         direct={FORCE: DESIRED_FORCE})}
    arguments = {**runner.arguments(**options[case]), "sensor_noise": {"a3": 0.05} if options[case] else {}}
    exact = simulate(**arguments)
    monkeypatch.setattr(engine, "_exact_stride", lambda *args: 1)
    assert_close(exact, simulate(**arguments), rtol=1e-11)


def _frame_structure(**options):
    frame = plane_frame(stories=6, bays=2)
    return LinearStructure(frame.mass, frame.stiffness, dofs={"roof": frame.roof},
                           ground_influence=ground_influence(frame.mass.shape[0], frame.horizontal), **options)


@pytest.mark.parametrize("symmetrized", [True, False])
def test_classical_modes_from_m_inverse_k_match_the_whole_state_matrix(monkeypatch, symmetrized):
    """A frame's condensed M⁻¹K is dense (its lumped mass read off the first row and column: the
    symmetric eigensolver); a shear building's is tridiagonal (the general one)."""
    structure = _frame_structure(rayleigh=((1, 3), 0.02)) if symmetrized else \
        LinearStructure(mass=[2.0, 1.5, 1.0], stiffness=story_stiffness([300.0, 200.0, 100.0]), dofs={"top": 2},
                        rayleigh=((1, 2), 0.03))
    plant = structure.state_space()
    a, b = np.asarray(plant.A), np.asarray(plant.B)[:, 0]
    n = a.shape[0] // 2
    assert (modal._symmetrized_modes(-a[n:, :n]) is not None) == symmetrized
    assert modal._second_order_modes(a, b, np.asarray(plant.C)) is not None
    fast = modal_response(plant, el_centro())
    monkeypatch.setattr(modal, "_second_order_modes", lambda *args: None)
    assert_close(fast, modal_response(plant, el_centro()), rtol=1e-9)


def test_non_classical_damping_takes_the_general_path():
    """A dashpot on the first story only of a two-story building: its M⁻¹C does not commute with M⁻¹K."""
    m, k, c = np.diag([1.0, 1.0]), np.array([[200.0, -100.0], [-100.0, 100.0]]), np.array([[0.5, 0.0], [0.0, 0.0]])
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    b = np.array([0.0, 0.0, -1.0, -1.0])
    assert modal._second_order_modes(a, b, np.eye(4)) is None
    building = ct.ss(a, b[:, None], np.eye(4)[:1], [[0.0]], inputs=["xg_dd"], outputs=["x1"])
    record = el_centro()
    response = modal_response(building, record)
    _, expected, _ = lsim((a, b[:, None], np.eye(4)[:1], [[0.0]]), record.acceleration, record.time)
    np.testing.assert_allclose(response["x1"], expected, rtol=0, atol=1e-6 * np.abs(expected).max())


def test_the_plain_rk4_loop_computes_the_engines_closed_loop(runner):
    """Clipped-optimal, the strong motion (first 0.8 s): peaks within 0.05%, as the solve_ivp reference."""
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    arguments = runner.arguments(devices=[runner.damper(ClippedOptimal(runner.setup.v_max))],
                                 controller=runner.controller(design), duration=0.8)
    fast = simulate(**arguments)
    arguments.pop("step")
    plain = simulate_plain_rk4(**arguments)
    channels = ["x1", "x2", "x3", "d1", "a1", "a3", "f"]
    for channel in channels:
        assert fast.peaks([channel])[channel] == pytest.approx(plain.peaks([channel])[channel], rel=5e-4), channel


def test_the_plain_rk4_loop_at_too_long_a_step_is_an_error_naming_the_step():
    """Bingham dampers of c0 = 1e5 N·s/m on 22.7 kg floors: h·c0/m = 4.4 at 1 ms, past RK4's 2.785."""
    building = ShearBuilding(mass=[22.7] * 2, stiffness=story_stiffness([1e5] * 2), damping=story_stiffness([50.0] * 2))
    damper = PlacedDevice(BinghamParameters(f_f=670.0, c0=1e5, f0=0.0), "f1", "d1", "d1_dot", ConstantVoltage(0.0))
    with pytest.raises(SimulationError) as error:
        simulate_plain_rk4(building.state_space({"f1": 1}), el_centro().time_compressed(5), devices=[damper],
                           step=1e-3, duration=1.0)
    assert error.value.field == "step" and "at t = " in error.value.message
