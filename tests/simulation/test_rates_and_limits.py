"""Controller sample rates: every accepted rate runs at that rate (the same Table 8.1 row as a
converged reference), the rest are refused; runs whose work would explode are refused up front."""

import dataclasses
import time

import numpy as np
import pytest

from aseismic.digital import DigitalController
from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.errors import InputError, SimulationError
from aseismic.excitation import el_centro
from aseismic.simulation import simulate, step_for_rate
from aseismic.simulation.strategies import StrategyRunner, summary_channels


@pytest.fixture(scope="module")
def table_setup():
    return table_8_1.setup(table_8_1.Options())


def clipped_peaks(setup):
    return StrategyRunner(setup).clipped_optimal().response.peaks(summary_channels(3))


@pytest.mark.parametrize("rate", [500.0, 1000.0, 3000.0, 10000.0])
def test_accepted_rates_match_a_converged_reference(table_setup, rate):
    """The step is chosen to divide the sample period; a step four times finer changes no peak by 1%."""
    setup = dataclasses.replace(table_setup, fs=rate, step=None)
    assert round(1.0 / (rate * setup.step), 9) == int(round(1.0 / (rate * setup.step)))
    peaks = clipped_peaks(setup)
    reference = clipped_peaks(dataclasses.replace(setup, step=setup.step / 4))
    for channel, value in peaks.items():
        assert value == pytest.approx(reference[channel], rel=0.01), channel


def test_a_rate_above_the_integration_rate_is_no_longer_slow_motion(table_setup):
    """10 kHz used to run the controller once per 5 kHz step, discretized at 10 kHz (x3 2.13 mm);
    run at its own rate it lands beside 5 kHz's 2.03 mm."""
    at_10k = clipped_peaks(dataclasses.replace(table_setup, fs=10000.0, step=None))["x3"]
    at_5k = clipped_peaks(dataclasses.replace(table_setup, fs=5000.0, step=None))["x3"]
    assert at_10k == pytest.approx(at_5k, rel=0.005)


@pytest.fixture(scope="module")
def loop(table_setup):
    runner = StrategyRunner(table_setup)
    design = runner.design(table_setup.regulated(), table_setup.r)
    return runner, design.controller


@pytest.mark.parametrize("rate", [10000.0, 3000.0, 1e12])
def test_rates_not_a_whole_fraction_of_the_step_are_refused(loop, rate):
    runner, controller = loop
    with pytest.raises(InputError) as error:
        runner.simulate(controller=DigitalController(controller, fs=rate, method="zoh"), direct={"f": "fc"})
    assert error.value.field == "controller.fs" and "whole fraction" in error.value.message


@pytest.mark.parametrize("rate", [1e-3, 0.1])
def test_a_controller_that_would_never_sample_is_refused(loop, rate):
    runner, controller = loop
    with pytest.raises(InputError) as error:
        simulate(runner.plant, runner.setup.excitation, controller=DigitalController(controller, fs=rate, method="zoh"),
                 direct={"f": "fc"}, step=step_for_rate(rate), output_rate=rate)
    assert error.value.field == "controller.fs" and "sample" in error.value.message


@pytest.mark.parametrize("rate", [0.0, -5.0, float("nan"), "1000"])
def test_unusable_rates_are_refused(table_setup, rate):
    with pytest.raises(InputError) as error:
        dataclasses.replace(table_setup, fs=rate, step=None)
    assert error.value.field == "fs"


def test_a_record_stretched_past_the_step_limit_is_refused_at_once(table_setup):
    """time_scale = 1e-4 makes El Centro 10⁴ times longer: 2·10⁹ steps and ~16 GB of excitation."""
    start = time.perf_counter()
    stretched = dataclasses.replace(table_setup, excitation=el_centro().time_compressed(1e-4))
    with pytest.raises(SimulationError) as error:
        StrategyRunner(stretched).simulate()
    assert time.perf_counter() - start < 10.0
    assert "ASEISMIC_MAX_STEPS" in error.value.message and error.value.field == "duration"


def test_the_step_limit_is_raised_by_the_environment(table_setup, monkeypatch):
    runner = StrategyRunner(table_setup)
    monkeypatch.setenv("ASEISMIC_MAX_STEPS", "1000")
    with pytest.raises(SimulationError):
        runner.simulate()
    monkeypatch.setenv("ASEISMIC_MAX_STEPS", "1e6")
    assert np.isfinite(runner.simulate().peaks(["x3"])["x3"])
    monkeypatch.setenv("ASEISMIC_MAX_STEPS", "lots")
    with pytest.raises(InputError) as error:
        runner.simulate()
    assert error.value.field == "ASEISMIC_MAX_STEPS"


def test_the_history_memory_limit(table_setup, monkeypatch):
    monkeypatch.setenv("ASEISMIC_MAX_MEMORY_GB", "0.001")
    with pytest.raises(SimulationError) as error:
        StrategyRunner(table_setup).simulate()
    assert "ASEISMIC_MAX_MEMORY_GB" in error.value.message
