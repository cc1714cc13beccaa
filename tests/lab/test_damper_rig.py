"""The chapter 9 rig: its physics (modes, dissipation, preload, driver), the compiled loop against a
scipy reference and its own half step, and bad input."""

import dataclasses

import numpy as np
import pytest
import scipy.integrate

from aseismic.devices import _kernels as device_kernels
from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError, SimulationError
from aseismic.lab.calibrate import local_maxima
from aseismic.lab.damper_rig import STEP, VOLTS_PER_AMP, CurrentDriver, simulate
from aseismic.lab.in_place import table_drive


@pytest.fixture(scope="module")
def rig():
    return notre_dame_damper()


@pytest.fixture(scope="module")
def drive(rig):
    """0.6 s of 0–20 Hz table drive at 0.1 g, after 0.01 s of rest."""
    return table_drive(rig, 1.0, (0.0, 20.0), 6000, 3, 100)


def test_detached_damper_leaves_the_bare_modes_of_chapter_9(rig):
    """Measured table acceleration → ẍa1 with the damper disconnected (the seed's ground column): its
    peaks are the frame's bare modes, 5.88, 17.5, 28.3 Hz (L2554)."""
    grid = np.linspace(2.0, 35.0, 6601)
    a1, table = rig.rig.frequency_response(["a1", "xg_dd"], "drive", grid, attached=False)
    peaks = local_maxima(grid, np.abs(a1 / table))
    assert peaks == pytest.approx([5.88, 17.5, 28.3], abs=0.01)


def test_rest_holds_the_accumulator_preload(rig):
    """x0 acts: at rest the damper pushes k1 (x_s - x0) ≈ -172 N and floor 1 stays deflected by it."""
    run = simulate(rig, np.zeros(200), 0.0)
    f, x = run.channels["f"], run.channels["x_d"]
    assert f == pytest.approx(rig.damper.k1 * (x - rig.damper.x0), rel=1e-9)
    assert f[-1] == pytest.approx(-rig.damper.k1 * rig.damper.x0, rel=0.01)
    assert np.ptp(x) < 1e-12 and x[0] > 0


@pytest.mark.parametrize("volts", [0.0, 2.25])
def test_damper_dissipates_and_its_force_opposes_velocity(rig, drive, volts):
    run = simulate(rig, drive, volts)
    f, v = run.channels["f"], run.channels["v_d"]
    assert np.trapezoid(f * v, dx=STEP) > 0.0  # energy taken from the frame (J)
    assert np.mean((f - f.mean()) * v) > 0.2 * np.std(f) * np.std(v)


def test_current_driver_reaches_95_percent_of_a_step_within_6_5_ms(rig, drive):
    assert rig.driver.settling_time(0.95) < 6.5e-3
    at = 2000
    run = simulate(rig, drive, np.where(np.arange(drive.size) >= at, 2.25, 0.0))
    current = run.channels["i"]
    final = 2.25 / VOLTS_PER_AMP
    reached = np.flatnonzero(current >= 0.95 * final)[0]
    assert (reached - at) * STEP < 6.5e-3
    assert current[at] == 0.0 and current[-1] == pytest.approx(final, rel=1e-9)


def test_compiled_loop_matches_scipy_reference(rig, drive):
    """0.3 s with a 0 → 2.25 V step, against LSODA on the same equations (plant, damper, driver)."""
    n = 3000
    table, command = drive[:n], np.where(np.arange(n) * STEP >= 0.15, 2.25, 0.0)
    force = simulate(rig, table, command).channels["f"]
    reference = _reference_force(rig, table, command)
    assert np.std(force - reference) < 1e-3 * np.std(force)


def _reference_force(rig, table, command):
    plant = rig.plant()
    a, b = np.asarray(plant.A), np.asarray(plant.B)
    ix, iv = (list(plant.state_labels).index(name) for name in ("x1", "v_x1"))
    p, tau, kind = rig.damper.to_array(), rig.driver.time_constant, device_kernels.GENERALIZED
    s0, q0, i0 = rig.rest(0.0)
    ns, n = s0.size, table.size

    def rhs(time, y):
        s, q, current = y[:ns], y[ns:ns + 3], y[-1]
        k = min(int(time / STEP), n - 2)
        d = table[k] + (table[k + 1] - table[k]) * (time / STEP - k)
        f = device_kernels.force(kind, p, q, s[ix], s[iv], VOLTS_PER_AMP * current)
        dq = np.empty(3)
        device_kernels.derivatives(kind, p, q, s[ix], s[iv], VOLTS_PER_AMP * current, dq)
        target = np.clip(command[k] / VOLTS_PER_AMP, 0.0, rig.driver.max_current)
        return np.concatenate([a @ s + b @ np.array([d, -f]), dq, [(target - current) / tau]])

    time = np.arange(n) * STEP
    solution = scipy.integrate.solve_ivp(rhs, (0.0, time[-1]), np.concatenate([s0, q0, [i0]]), method="LSODA",
                                         t_eval=time, rtol=1e-8, atol=1e-12, max_step=STEP)
    y = solution.y
    return np.array([device_kernels.force(kind, p, y[ns:ns + 3, j], y[ix, j], y[iv, j], 0.0) for j in range(n)])


def test_halving_the_step_changes_the_force_by_under_0_1_percent(rig, drive):
    coarse = simulate(rig, drive, 2.25).channels["f"]
    time = np.arange(drive.size) * STEP
    fine = simulate(rig, np.interp(np.arange(2 * drive.size - 1) * STEP / 2, time, drive), 2.25, step=STEP / 2)
    assert np.std(coarse - fine.channels["f"][::2]) < 1e-3 * np.std(coarse)


def test_a_run_too_stiff_is_refused_before_it_starts(rig, drive, monkeypatch):
    monkeypatch.setenv("ASEISMIC_MAX_TOTAL_SUBSTEPS", "1000")
    with pytest.raises(SimulationError) as error:
        simulate(rig, drive, 0.0)
    assert error.value.field == "devices"


@pytest.mark.parametrize("call, field", [
    (lambda rig: simulate("rig", np.zeros(10), 0.0), "rig"),
    (lambda rig: simulate(rig, np.zeros(10), np.zeros(9)), "command"),
    (lambda rig: simulate(rig, np.array([0.0, np.nan]), 0.0), "drive"),
    (lambda rig: simulate(rig, np.zeros(10), 0.0, step=0.0), "step"),
    (lambda rig: CurrentDriver(resistance=-4.0, inductance=0.04, loop_gain=4.0, max_current=1.0), "driver.resistance"),
    (lambda rig: rig.driver.settling_time(1.0), "fraction"),
    (lambda rig: dataclasses.replace(rig, v_max=0.0), "v_max"),
    (lambda rig: dataclasses.replace(rig, damper=rig.driver), "damper"),
])
def test_bad_input_names_the_field(rig, call, field):
    with pytest.raises(InputError) as error:
        call(rig)
    assert error.value.field == field
