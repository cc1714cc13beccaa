"""Error norms of eqs. 7.12-7.16 against closed-form values."""

import math

import numpy as np
import pytest

from aseismic.errors import InputError
from aseismic.identify import error_norms

OMEGA = 2 * math.pi * 2.5
X, F = 0.015, 1200.0


@pytest.fixture
def cycles():
    t = np.linspace(0.0, 2 * 2 * math.pi / OMEGA, 20001)  # two full cycles, as the seed
    return t, F * np.sin(OMEGA * t), X * np.sin(OMEGA * t), X * OMEGA * np.cos(OMEGA * t)


def test_perfect_prediction_has_zero_error(cycles):
    t, f, x, v = cycles
    assert error_norms(t, f, f, x, v) == (0.0, 0.0, 0.0)


def test_constant_offset_has_closed_form_norms(cycles):
    """f_pre = f_exp + c: eps_t = c, eps_x^2 = c^2 mean|x'| = c^2 2 X w / pi, eps_xdot^2 = c^2 2 X w^2 / pi,
    sigma_f = F / sqrt(2)."""
    t, f, x, v = cycles
    c = 50.0
    sigma = F / math.sqrt(2)
    norms = error_norms(t, f, f + c, x, v)
    assert norms.E_t == pytest.approx(c / sigma, rel=1e-6)
    assert norms.E_x == pytest.approx(c * math.sqrt(2 * X * OMEGA / math.pi) / sigma, rel=1e-4)
    assert norms.E_xdot == pytest.approx(c * math.sqrt(2 * X * OMEGA**2 / math.pi) / sigma, rel=1e-4)
    # the mean of the measured force does not change sigma_f
    assert error_norms(t, f + 300.0, f + 300.0 + c, x, v).E_t == pytest.approx(norms.E_t, rel=1e-9)


def test_norms_need_a_varying_force_and_matching_lengths(cycles):
    t, f, x, v = cycles
    with pytest.raises(InputError) as info:
        error_norms(t, np.ones_like(t), f, x, v)
    assert info.value.field == "f_measured"
    with pytest.raises(InputError) as info:
        error_norms(t, f, f[:-1], x, v)
    assert info.value.field == "f_predicted"
    with pytest.raises(InputError) as info:
        error_norms(t, f, f, np.where(t > 0.1, np.nan, x), v)
    assert info.value.field == "displacement"
    with pytest.raises(InputError) as info:
        error_norms(t[::-1], f, f, x, v)
    assert info.value.field == "time"
