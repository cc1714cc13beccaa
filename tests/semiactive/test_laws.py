"""The clipped-optimal law of eq. 8.4 and the passive laws."""

import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.semiactive._kernels import MEMORY_SIZE, command


@pytest.mark.parametrize("demand, force, expected", [
    (100.0, 50.0, 2.25),  # same sign, more force wanted: full voltage
    (20.0, 50.0, 0.0),  # less force wanted
    (-100.0, 50.0, 0.0),  # opposite sign
    (-100.0, -50.0, 2.25),
    (100.0, 0.0, 0.0),  # H(0) = 0
    (50.0, 50.0, 0.0),
])
def test_clipped_optimal_truth_table(demand, force, expected):
    law = ClippedOptimal(2.25)
    assert command(law.kind, law.parameter, demand, force, np.zeros(MEMORY_SIZE)) == expected


def test_constant_voltage_ignores_the_demand():
    law = ConstantVoltage(1.5)
    assert command(law.kind, law.parameter, 1e6, -3.0, np.zeros(MEMORY_SIZE)) == 1.5


@pytest.mark.parametrize("make, field", [(lambda: ClippedOptimal(0.0), "v_max"), (lambda: ClippedOptimal(-1), "v_max"),
                                         (lambda: ConstantVoltage(-0.5), "voltage"),
                                         (lambda: ClippedOptimal(float("nan")), "v_max")])
def test_bad_voltages_are_refused(make, field):
    with pytest.raises(InputError) as error:
        make()
    assert error.value.field == field
