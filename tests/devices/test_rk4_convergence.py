"""Order of convergence of the damper kernels' RK4 sub-steps (``_kernels.advance_interval``)."""

import numpy as np

from aseismic.devices import preset, simulate_prescribed

SAMPLE_RATE = 1000.0


def observed_orders(errors) -> np.ndarray:
    """log2 of the error ratios when the step is halved."""
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


def test_rk4_sub_steps_converge_at_fourth_order():
    """Bouc-Wen along a piston motion that never reverses (v > 0, z > 0: the right-hand side is
    smooth, no |v| or |z| kink): halving the sub-step divides the force error by 2^4.

    The motion is linear between samples, and the sub-steps split each sample interval evenly, so
    every RK4 step lies on a smooth piece; the command is constant (the midpoint command of a
    sub-step is then exact). Reference: 32 times finer than the finest step tested.
    """
    model = preset("bouc-wen-1.5v")
    time = np.arange(301) / SAMPLE_RATE
    omega = 2 * np.pi * 2.5
    displacement = 0.02 * time + 0.001 * np.sin(omega * time)
    velocity = 0.02 + 0.001 * omega * np.cos(omega * time)
    assert velocity.min() > 0

    def force(step):
        return simulate_prescribed(model, time, displacement, 0.0, velocity=velocity, step=step,
                                   initial_state=[0.5 * model.z_max]).force

    dt = 1 / SAMPLE_RATE
    reference = force(dt / 1024)
    errors = [np.max(np.abs(force(dt / n) - reference)) for n in (4, 8, 16, 32)]
    orders = observed_orders(errors)
    assert np.all(np.abs(orders - 4.0) < 0.3), orders
