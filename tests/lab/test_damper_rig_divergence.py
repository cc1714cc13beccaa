"""The damper rig's compiled loop stops at a diverged force or state (issue 24 §2): the decision the
kernel takes after each step, on the values it has (the run's error is checked in the simulator's
tests, tests/simulate/test_divergence.py)."""

import numpy as np

from aseismic.lab import _kernels


def test_the_force_is_checked_before_the_states_and_none_is_a_distinct_code():
    states = np.zeros(4)
    assert _kernels._diverged(100.0, states) == _kernels.NONE_DIVERGED
    assert _kernels._diverged(np.nan, states) == -1
    assert _kernels._diverged(1e31, np.array([0.0, np.inf, 0.0])) == -1
    assert _kernels._diverged(1.0, np.array([0.0, 2e30, np.nan])) == 1
    assert _kernels._diverged(-1e30, np.array([1e30, -1e30])) == _kernels.NONE_DIVERGED  # the limit itself is finite
