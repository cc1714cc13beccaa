"""Batched runs (``simulate_batch``, ``simulate_many``) give every run's ``simulate`` response
exactly, and a device too stiff to integrate stops the compiled loop at the sub-step limit."""

import dataclasses
import time

import numpy as np
import pytest

from aseismic.devices._kernels import DEFAULT_MAX_SUBSTEPS, MAX_SUBSTEPS_VARIABLE
from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.errors import InputError, SimulationError
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulation import simulate
from aseismic.simulation.engine import assemble, simulate_batch, simulate_many
from aseismic.simulation.strategies import StrategyRunner


@pytest.fixture(scope="module")
def runner():
    return StrategyRunner(table_8_1.setup(table_8_1.Options()))


@pytest.fixture(scope="module")
def controller(runner):
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    return runner.controller(design)


def arguments(runner, **changes):
    s = runner.setup
    return {**dict(plant=runner.plant, excitation=s.excitation, step=s.step, output_rate=runner.output_rate()),
            **changes}


def variants(runner, controller):
    """Clipped-optimal runs that differ in amplitude, record length, damper, noise and seed, and
    a passive and an uncontrolled run (other shapes: their own batched call)."""
    s = runner.setup
    clipped = runner.damper(ClippedOptimal(s.v_max))
    softer = dataclasses.replace(clipped, model=dataclasses.replace(s.damper, alpha_b=0.9 * s.damper.alpha_b))
    return [
        arguments(runner, devices=[clipped], controller=controller),
        arguments(runner, excitation=s.excitation.scaled(0.7), devices=[clipped], controller=controller),
        arguments(runner, devices=[softer], controller=controller, duration=3.0),
        arguments(runner, devices=[clipped], controller=controller, sensor_noise={"a3": 0.05}, seed=3),
        arguments(runner, devices=[runner.damper(ConstantVoltage(s.v_max))]),
        arguments(runner),
    ]


def assert_same(batched, single):
    assert batched.channels.keys() == single.channels.keys()
    np.testing.assert_array_equal(batched.time, single.time)
    for name, values in single.channels.items():
        np.testing.assert_array_equal(batched.channels[name], values, err_msg=name)
    assert batched.provenance == single.provenance


def test_each_batched_response_equals_its_single_run(runner, controller):
    runs = variants(runner, controller)
    singles = [simulate(r.pop("plant"), r.pop("excitation"), **r) for r in variants(runner, controller)]
    loops = [assemble(r.pop("plant"), r.pop("excitation"), **r) for r in runs]
    batched = simulate_batch(loops)
    assert len(batched) == len(singles)
    for b, s in zip(batched, singles):
        assert_same(b, s)
    assert batched[2].time[-1] == pytest.approx(3.0)  # a shorter run in the same call keeps its length


def test_simulate_many_takes_common_and_per_run_arguments(runner, controller):
    s = runner.setup
    common = arguments(runner, devices=[runner.damper(ClippedOptimal(s.v_max))], controller=controller)
    amplitudes = [0.5, 1.0, 1.5]
    many = simulate_many([dict(excitation=s.excitation.scaled(k)) for k in amplitudes], **common)
    for k, response in zip(amplitudes, many):
        single = simulate(common["plant"], s.excitation.scaled(k),
                          **{key: v for key, v in common.items() if key not in ("plant", "excitation")})
        assert_same(response, single)
    peaks = [r.peaks(["x3"])["x3"] for r in many]
    assert peaks[0] < peaks[1] < peaks[2]


def test_simulate_many_refuses_runs_without_a_plant_or_record(runner):
    with pytest.raises(InputError) as error:
        simulate_many([dict(excitation=runner.setup.excitation)])
    assert error.value.field == "runs" and "plant" in error.value.message
    with pytest.raises(InputError) as error:
        simulate_batch([dict(plant=runner.plant)])
    assert error.value.field == "loops"


@pytest.fixture
def past_the_estimate(monkeypatch):
    """The estimate before a run (ASEISMIC_MAX_TOTAL_SUBSTEPS) would refuse the stiff damper first:
    lifted here, so the in-kernel cap is what stops it."""
    monkeypatch.setenv("ASEISMIC_MAX_TOTAL_SUBSTEPS", "1e18")


def stiff_clipped(runner, controller, **changes):
    s = runner.setup
    damper = dataclasses.replace(s.damper, A=1e9)
    return arguments(runner, devices=[dataclasses.replace(runner.damper(ClippedOptimal(s.v_max)), model=damper)],
                     controller=controller, **changes)


def test_a_stiff_damper_stops_at_the_substep_limit(runner, controller, monkeypatch, past_the_estimate):
    """Issue 13 item 6: A = 1e9 needs ~1e5 sub-steps per plant step; the run stops at the first
    step with an error naming the parameter set and the limit instead of running for hours."""
    monkeypatch.delenv(MAX_SUBSTEPS_VARIABLE, raising=False)
    simulate(**{**arguments(runner, controller=controller, devices=[runner.damper(ClippedOptimal(2.25))]),
                "duration": 0.01})  # compiled before the clock starts
    run = stiff_clipped(runner, controller)
    start = time.perf_counter()
    with pytest.raises(SimulationError) as error:
        simulate(run.pop("plant"), run.pop("excitation"), **run)
    assert time.perf_counter() - start < 10.0
    message = error.value.message
    assert error.value.field == "devices[0].model"
    assert "GeneralizedParameters(" in message and "A=1e+09" in message
    assert f"above the limit {DEFAULT_MAX_SUBSTEPS} per step" in message and MAX_SUBSTEPS_VARIABLE in message


def test_the_substep_limit_is_raised_by_the_environment(runner, controller, monkeypatch, past_the_estimate):
    monkeypatch.setenv(MAX_SUBSTEPS_VARIABLE, "1e6")
    run = stiff_clipped(runner, controller, duration=0.002)  # 10 plant steps of ~1.2e5 sub-steps
    response = simulate(run.pop("plant"), run.pop("excitation"), **run)
    assert np.all(np.isfinite(response.channels["f"]))
    monkeypatch.setenv(MAX_SUBSTEPS_VARIABLE, "many")
    with pytest.raises(InputError) as error:
        simulate(runner.plant, runner.setup.excitation, duration=0.01)
    assert error.value.field == MAX_SUBSTEPS_VARIABLE


def test_a_stiff_run_in_a_batch_raises_after_the_others_ran(runner, controller, monkeypatch, past_the_estimate):
    monkeypatch.delenv(MAX_SUBSTEPS_VARIABLE, raising=False)
    good = arguments(runner, devices=[runner.damper(ClippedOptimal(2.25))], controller=controller, duration=1.0)
    with pytest.raises(SimulationError) as error:
        simulate_many([good, stiff_clipped(runner, controller, duration=1.0)])
    assert error.value.field == "devices[0].model" and "A=1e+09" in error.value.message


def test_the_prescribed_runner_and_the_fit_stop_at_the_substep_limit(runner, monkeypatch, past_the_estimate):
    """The same limit per sample interval: the prescribed runner raises, the fit's kernel ends the
    test as a diverged run (nan forces) instead of integrating for hours."""
    from aseismic.devices import simulate_prescribed
    from aseismic.identify import _kernels as fit_kernels

    monkeypatch.delenv(MAX_SUBSTEPS_VARIABLE, raising=False)
    stiff = dataclasses.replace(runner.setup.damper, A=1e9)
    t = np.linspace(0.0, 1.0, 1001)
    x = 0.01 * np.sin(2 * np.pi * 2 * t)
    simulate_prescribed(runner.setup.damper, t[:11], x[:11])  # compiled before the clock starts
    start = time.perf_counter()
    with pytest.raises(SimulationError) as error:
        simulate_prescribed(stiff, t, x)
    assert time.perf_counter() - start < 10.0
    assert error.value.field == "model" and "A=1e+09" in error.value.message
    assert f"above the limit {DEFAULT_MAX_SUBSTEPS} per interval" in error.value.message

    v = np.gradient(x, t)
    counts = np.full(t.size, 3, dtype=np.int64)
    counts[500] = DEFAULT_MAX_SUBSTEPS + 1
    params = np.array([runner.setup.damper.to_array()])
    forces = np.zeros((1, t.size))
    no_trajectories = np.zeros((1, 0, 3))
    fit_kernels.run_batch(stiff.kind, params, np.zeros((1, 1, 3)), np.array([0, t.size]), t, x, v,
                          np.zeros(t.size), counts, forces, no_trajectories, DEFAULT_MAX_SUBSTEPS)
    assert np.all(np.isfinite(forces[0, :501])) and np.all(np.isnan(forces[0, 501:]))
