"""MR damper identification (issue 4): simulated section 7.4 tests and the measured prototype test."""

import time

import numpy as np
import pytest

from aseismic.devices import (
    BinghamParameters,
    BoucWenParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
    preset,
    sinusoid,
)
from aseismic.errors import InputError
from aseismic.identify import DamperTest, damper_norms, fit_damper
from aseismic.io import read_damper_csv
from aseismic.measure.damper_tests import damper_test, section_7_4_tests


@pytest.fixture(scope="module")
def simulated():
    tests = section_7_4_tests(preset("table-7.2"), noise=0.02, duration=2.0)
    return {name: DamperTest.from_record(record) for name, record in tests.items()}


def test_generalized_fit_predicts_the_held_out_test(simulated):
    """Acceptance: fitted on the three tests from another damper's parameters (Table 9.1), it
    predicts the fourth with E_t < 0.05 (the 2 % noise alone gives 0.02)."""
    train = [simulated[k] for k in ("step", "random-motion", "random-motion-command")]
    began = time.perf_counter()
    fit = fit_damper(train, GeneralizedParameters, start=preset("table-9.1"))
    print(f"generalized fit: {time.perf_counter() - began:.1f} s, {fit.evaluations} runs")
    held_out = damper_norms(fit.model, simulated["held-out"])
    assert held_out.E_t < 0.05
    assert damper_norms(preset("table-9.1"), simulated["held-out"]).E_t > 10 * held_out.E_t  # the start was far


def test_models_rank_as_in_table_7_1_at_constant_voltage():
    """Table 7.1's setting (2.5 Hz, 1.5 cm sinusoid at 1.5 V): the proposed model's E_t is several
    times smaller than Bingham's and Bouc-Wen's (seed: 0.035 vs 0.154 and 0.167). Not reproduced:
    Bingham and simple Bouc-Wen, 8 % apart in the seed, come out in the other order here
    (E_t 0.100 vs 0.085)."""
    motion = sinusoid(2.5, 0.015, 1.2, 2000.0)
    test = DamperTest.from_record(damper_test(preset("table-7.2"), motion, 1.5, 0.02, 5, "sine-1.5V"))
    e = {cls.__name__: fit_damper([test], cls, max_evaluations=30).norms["sine-1.5V"].E_t
         for cls in (ModifiedBoucWenParameters, BoucWenParameters, BinghamParameters)}
    assert e["ModifiedBoucWenParameters"] < 0.03
    assert 3 * e["ModifiedBoucWenParameters"] < min(e["BoucWenParameters"], e["BinghamParameters"])
    assert max(e["BoucWenParameters"], e["BinghamParameters"]) < 1.3 * min(e["BoucWenParameters"],
                                                                            e["BinghamParameters"])


def test_voltage_dependence_is_needed_under_a_varying_command(simulated):
    train = [simulated["random-motion-command"]]
    general = fit_damper(train, GeneralizedParameters, start=preset("table-9.1"), max_evaluations=15)
    fixed = fit_damper(train, ModifiedBoucWenParameters, max_evaluations=15)
    name = train[0].name
    assert general.norms[name].E_t < 0.5 * fixed.norms[name].E_t


def test_bounds_that_exclude_the_start_are_an_error(simulated):
    with pytest.raises(InputError) as error:
        fit_damper([simulated["step"]], GeneralizedParameters, bounds={"eta": [200.0, 400.0]})
    assert error.value.field == "bounds.eta" and "excludes the start" in str(error.value)
    with pytest.raises(InputError) as error:
        fit_damper([simulated["step"]], BinghamParameters, fixed=["A"])
    assert error.value.field == "fixed"


@pytest.fixture(scope="module")
def measured(ranran_csv):
    return DamperTest.from_record(read_damper_csv(ranran_csv))


def test_table_7_2_on_the_measured_test(measured):
    assert 0.23 <= damper_norms(preset("table-7.2"), measured).E_t <= 0.24


def test_fit_on_the_first_60_percent_predicts_the_rest(measured):
    """Acceptance: E_t <= 0.20 on the last 40 % (measured: 0.181; Table 7.2 gives 0.241 there)."""
    train, rest = measured.part(0.0, 0.6), measured.part(0.6, 1.0)
    fit = fit_damper([train], GeneralizedParameters)
    predicted = damper_norms(fit.model, rest)
    assert predicted.E_t <= 0.20
    assert predicted.E_t < damper_norms(preset("table-7.2"), rest).E_t
    assert np.isfinite(predicted.E_x)
