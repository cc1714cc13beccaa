"""Passivity: over a steady cycle the damper only dissipates energy."""

import numpy as np
import pytest

from aseismic.devices import DAMPER_MODELS, preset, simulate_prescribed, sinusoid

VOLTAGES = [0.0, 0.75, 1.5, 2.25]


def _spring_force(model, x):
    """The conservative accumulator spring, excluded from the dissipated work."""
    if hasattr(model, "k1") and hasattr(model, "x0"):
        return model.k1 * (x - model.x0)
    if hasattr(model, "k0") and hasattr(model, "x0"):  # simple Bouc-Wen
        return model.k0 * (x - model.x0)
    return np.zeros_like(x)


@pytest.mark.parametrize("name", DAMPER_MODELS.names())
@pytest.mark.parametrize("voltage", VOLTAGES)
@pytest.mark.parametrize("frequency, amplitude", [(2.5, 0.015), (1.0, 0.005)])
def test_cycle_work_is_positive(name, voltage, frequency, amplitude):
    model = preset(name)
    fs = 1000.0
    motion = sinusoid(frequency, amplitude, 3.0 / frequency, fs)
    result = simulate_prescribed(model, motion.time, motion.displacement, voltage, velocity=motion.velocity)
    cycle = slice(result.time.size - int(fs / frequency) - 1, None)
    x, f = result.displacement[cycle], result.force[cycle]
    spring = _spring_force(model, x)
    assert abs(np.trapezoid(spring, x)) < 1e-6 * np.max(np.abs(f)) * amplitude
    work = np.trapezoid(f - spring, x)
    assert work > 0.0
    # and not trivially: at least a tenth of the rectangle |f|max * 4 * amplitude
    assert work > 0.1 * 4 * amplitude * np.max(np.abs(f - spring))
