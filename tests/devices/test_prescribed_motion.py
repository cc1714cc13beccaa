"""Prescribed-motion runs: input checks, sub-step convergence, reference ODE solution, Fig. 7.3."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aseismic.devices import (
    BinghamParameters,
    GamotaFiliskoParameters,
    preset,
    simulate_prescribed,
    sinusoid,
    stable_step,
)
from aseismic.errors import InputError, SimulationError

FREQUENCY, AMPLITUDE = 2.5, 0.015  # the seed's Fig. 7.3 test: 2.5 Hz, 1.5 cm
SAMPLE_RATE = 2000.0
PERIOD_SAMPLES = int(SAMPLE_RATE / FREQUENCY)
# Gamota-Filisko with the Bingham fit's c0 = 50 N·s/cm (see presets.py on the printed c0)
GF_BINGHAM_C0 = GamotaFiliskoParameters(f_f=670.0, c0=5000.0, c1=1.3e5, k1=5e6, k2=2e8, f0=-95.0)


@pytest.fixture(scope="module")
def motion():
    return sinusoid(FREQUENCY, AMPLITUDE, 1.2, SAMPLE_RATE)


def last_cycle(result):
    return slice(result.time.size - PERIOD_SAMPLES - 1, result.time.size)


def run(model, motion, voltage=1.5, **kwargs):
    return simulate_prescribed(model, motion.time, motion.displacement, voltage, velocity=motion.velocity, **kwargs)


# ---------------------------------------------------------------- input checks


def test_sinusoid_samples_and_velocity():
    m = sinusoid(2.5, 0.015, 0.4, 1000)
    assert m.time.size == 401 and m.time[-1] == pytest.approx(0.4)
    np.testing.assert_allclose(m.velocity, np.gradient(m.displacement, m.time), atol=2e-4)
    with pytest.raises(InputError) as info:
        sinusoid(-2.5, 0.015, 1, 100)
    assert info.value.field == "frequency"
    with pytest.raises(InputError) as info:
        sinusoid(2.5, 0.015, 1e-5, 100)
    assert info.value.field == "duration"


@pytest.mark.parametrize(
    "change, field",
    [
        (dict(time=[0.0, 0.1, 0.1, 0.3]), "time"),
        (dict(time=[0.0, 0.2, 0.1, 0.3]), "time"),
        (dict(time=[0.0]), "time"),
        (dict(displacement=[0.0, math.nan, 0.0, 0.0]), "displacement"),
        (dict(displacement=[0.0, 0.01, 0.0]), "displacement"),
        (dict(displacement=[[0.0, 0.01, 0.0, 0.0]]), "displacement"),
        (dict(velocity=[0.0, 0.1, 0.0]), "velocity"),
        (dict(voltage=[1.0, 1.0]), "voltage"),
        (dict(voltage=math.inf), "voltage"),
        (dict(voltage="high"), "voltage"),
        (dict(step=0.0), "step"),
        (dict(model="table-7.2"), "model"),
        (dict(initial_state=[0.0, 0.0]), "initial_state"),
    ],
)
def test_bad_input_names_the_field(change, field):
    args = dict(model=preset("table-7.2"), time=[0.0, 0.1, 0.2, 0.3], displacement=[0.0, 0.01, 0.0, -0.01])
    args.update(change)
    with pytest.raises(InputError) as info:
        simulate_prescribed(**args)
    assert info.value.field == field


def test_negative_voltage_is_clipped_to_zero(motion):
    model = preset("table-7.2")
    negative = run(model, motion, voltage=-0.4)
    zero = run(model, motion, voltage=0.0)
    assert np.all(negative.voltage == 0.0)
    np.testing.assert_array_equal(negative.force, zero.force)


def test_velocity_defaults_to_central_differences(motion):
    model = preset("table-7.2")
    derived = simulate_prescribed(model, motion.time, motion.displacement, 1.5)
    np.testing.assert_allclose(derived.velocity, np.gradient(motion.displacement, motion.time))
    exact = run(model, motion)
    cycle = last_cycle(exact)
    assert np.max(np.abs(derived.force[cycle] - exact.force[cycle])) < 0.01 * np.max(np.abs(exact.force))


# ---------------------------------------------------------------- numerics


STATEFUL = ["gamota-filisko-1.5v", "bouc-wen-1.5v", "modified-bouc-wen-1.5v", "table-7.2", "table-9.1"]


@pytest.mark.parametrize("name", STATEFUL)
@pytest.mark.parametrize("voltage", [0.0, 2.25])
def test_halving_the_automatic_step_changes_force_below_0p1_percent(motion, name, voltage):
    model = preset(name)
    auto = run(model, motion, voltage)
    half = run(model, motion, voltage, step=auto.step / 2)
    assert auto.step <= 1.0 / SAMPLE_RATE
    assert np.max(np.abs(auto.force - half.force)) < 1e-3 * np.max(np.abs(half.force))


def test_stiff_gamota_filisko_converges(motion):
    """rho = k2/c0 + (2 k1 + k2)/c1 = 4.16e4 1/s: the step is ~24 us, and halving it agrees."""
    assert stable_step(GF_BINGHAM_C0, 1.0) == pytest.approx(1.0 / (2e8 / 5e3 + (1e7 + 2e8) / 1.3e5))
    auto = run(GF_BINGHAM_C0, motion)
    half = run(GF_BINGHAM_C0, motion, step=auto.step / 2)
    assert np.max(np.abs(auto.force - half.force)) < 1e-3 * np.max(np.abs(half.force))


def test_too_long_a_step_is_reported_not_returned():
    fast = sinusoid(20.0, 0.01, 0.5, 1000.0)  # 1.26 m/s
    with pytest.raises(SimulationError) as info:
        simulate_prescribed(preset("table-7.2"), fast.time, fast.displacement, 2.0, velocity=fast.velocity, step=1e-3)
    assert info.value.field == "step"
    result = simulate_prescribed(preset("table-7.2"), fast.time, fast.displacement, 2.0, velocity=fast.velocity)
    assert np.max(np.abs(result.force)) < 5000.0


def test_automatic_step_scales_with_velocity():
    model = preset("bouc-wen-1.5v")
    assert stable_step(model, 0.2) == pytest.approx(2 * stable_step(model, 0.4))
    assert stable_step(preset("bingham-1.5v"), 1.0) == math.inf
    with pytest.raises(InputError) as info:
        stable_step("bouc-wen-1.5v", 1.0)
    assert info.value.field == "model"


def _generalized_rhs(model, voltage):
    """Eqs. 7.8, 7.9, 7.17, 7.18 written out independently of the kernel, for scipy."""
    omega = 2 * math.pi * FREQUENCY

    def rhs(t, q):
        y, z, u = q
        x, v = AMPLITUDE * math.sin(omega * t), AMPLITUDE * omega * math.cos(omega * t)
        alpha, c0, c1 = model.at_voltage(max(u, 0.0))
        ydot = (alpha * z + c0 * v + model.k0 * (x - y)) / (c0 + c1)
        w = v - ydot
        zdot = -model.gamma * abs(w) * z * abs(z) ** (model.n - 1) - model.beta * w * abs(z) ** model.n + model.A * w
        return [ydot, zdot, -model.eta * (u - voltage)]

    return rhs


@pytest.mark.parametrize("voltage", [0.0, 1.5])
def test_kernel_matches_scipy_reference(motion, voltage):
    model = preset("table-7.2")
    fast = run(model, motion, voltage)
    rhs = _generalized_rhs(model, voltage)
    t_end = 0.6
    keep = motion.time <= t_end
    sol = solve_ivp(
        rhs, (0.0, t_end), [0.0, 0.0, voltage], method="LSODA", t_eval=motion.time[keep], rtol=1e-9, atol=1e-12
    )
    y, z, u = sol.y
    alpha, c0, c1 = model.at_voltage(voltage)
    x, v = motion.displacement[keep], motion.velocity[keep]
    ydot = (alpha * z + c0 * v + model.k0 * (x - y)) / (c0 + c1)
    slow = c1 * ydot + model.k1 * (x - model.x0)
    assert np.max(np.abs(fast.force[keep] - slow)) < 1e-3 * np.max(np.abs(slow))


# ---------------------------------------------------------------- behaviour


def test_bingham_without_viscosity_is_pure_friction(motion):
    model = BinghamParameters(f_f=670.0, c0=0.0, f0=-95.0)
    result = run(model, motion)
    moving = np.abs(motion.velocity) > 1e-6
    expected = 670.0 * np.sign(motion.velocity[moving]) - 95.0
    np.testing.assert_allclose(result.force[moving], expected)
    assert set(np.round(result.force[moving], 9)) == {575.0, -765.0}


def test_gamota_filisko_yields_like_bingham(motion):
    """Stiff k1, k2: the Bingham model in series with a stiff solid. Peaks agree; away from the
    reversals the solid's relaxation (c1/k1 = 26 ms) keeps the forces within a few percent."""
    gf = run(GF_BINGHAM_C0, motion)
    bingham = run(preset("bingham-1.5v"), motion)
    cycle = last_cycle(gf)
    assert gf.force[cycle].max() == pytest.approx(bingham.force[cycle].max(), rel=0.02)
    assert gf.force[cycle].min() == pytest.approx(bingham.force[cycle].min(), rel=0.02)
    away = np.abs(motion.velocity[cycle]) > 0.3 * np.max(motion.velocity)
    gap = np.abs(gf.force[cycle] - bingham.force[cycle])[away]
    assert gap.max() < 0.05 * np.abs(bingham.force[cycle]).max()


def test_seed_gamota_filisko_slips_at_its_yield_force():
    """Slow motion (0.01 Hz): the printed preset shows f_f sgn(v) + c0 v + f0, a Bingham plateau."""
    model = preset("gamota-filisko-1.5v")
    slow = sinusoid(0.01, 0.015, 100.0, 100.0)
    result = simulate_prescribed(model, slow.time, slow.displacement, velocity=slow.velocity)
    v_max = slow.velocity.max()
    assert result.force.max() == pytest.approx(model.f_f + model.c0 * v_max + model.f0, rel=1e-3)
    assert result.force.min() == pytest.approx(-model.f_f - model.c0 * v_max + model.f0, rel=1e-3)


def test_fits_at_1p5v_predict_similar_peak_forces(motion):
    peaks = {}
    for name in ("bingham-1.5v", "bouc-wen-1.5v", "modified-bouc-wen-1.5v"):
        result = run(preset(name), motion)
        peaks[name] = np.max(np.abs(result.force[last_cycle(result)]))
    assert max(peaks.values()) < 1.25 * min(peaks.values()), peaks
    assert all(1000.0 < peak < 3000.0 for peak in peaks.values()), peaks


def test_fig_7_3_generalized_model_versus_voltage(motion):
    """Table 7.2 at 0, 0.75, 1.5, 2.25 V: force grows about linearly with the voltage."""
    voltages = np.array([0.0, 0.75, 1.5, 2.25])
    peaks, swings = [], []
    for voltage in voltages:
        result = run(preset("table-7.2"), motion, voltage)
        force = result.force[last_cycle(result)]
        peaks.append(np.max(np.abs(force)))
        swings.append(np.ptp(force))
    peaks, swings = np.array(peaks), np.array(swings)
    assert np.all(np.diff(peaks) > 0)
    assert 1000.0 < peaks[2] < 1500.0 and peaks[-1] < 3000.0
    slope, intercept = np.polyfit(voltages, swings, 1)
    assert np.max(np.abs(slope * voltages + intercept - swings)) < 0.03 * swings[-1]
    assert intercept > 0.0  # nonzero yield at 0 V (seed, section 7.4)


def test_fig_7_3_loop_directions(motion):
    """Force-displacement loops clockwise (work > 0), force-velocity loops counter-clockwise."""
    result = run(preset("table-7.2"), motion, 1.5)
    cycle = last_cycle(result)
    f, x, v = result.force[cycle], result.displacement[cycle], result.velocity[cycle]
    assert np.trapezoid(f, x) > 0.0  # clockwise in (x, f)
    assert np.trapezoid(f, v) < 0.0  # counter-clockwise in (v, f)
    # at zero velocity with positive displacement (negative acceleration) the force is positive
    at_top = np.argmax(x)
    assert f[at_top] > 0.0 > f[np.argmin(x)]
