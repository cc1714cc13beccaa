"""The compiled closed loop of the digital controller around a discrete linear plant (numba), for
:func:`aseismic.digital.loop.run_closed_loop`.

One function over contiguous float64 arrays: the matrix products are loops (the shared
``matvec_add``), the converters :func:`~aseismic.digital.converters.convert_values` per channel
(``code = floor(x · inverse + ½)`` clipped to [low, high], times step; step 0: clipped to ±span;
see ``docs/digital.md``).
"""

import numpy as np
from numba import njit

from aseismic._kernels import first_diverged, matvec_add

DIVERGED = 1e6
"""A command beyond this magnitude (its own units), or not finite, is a diverged loop."""


@njit(cache=True)
def _convert(value, table, channel):
    """:func:`convert_values` of one value on ``channel`` of ``table`` (rows step, inverse, low,
    high, span): the converted value and whether it saturated."""
    step = table[0, channel]
    if step > 0.0:
        code = np.floor(value * table[1, channel] + 0.5)
        clipped = min(max(code, table[2, channel]), table[3, channel])
        return clipped * step, clipped != code
    span = table[4, channel]
    return min(max(value, -span), span), abs(value) > span


@njit(cache=True)
def closed_loop(a, bw, bh, bu, cy, dyw, dyh, co, dow, doh, dou, gains, exogenous, ca, cb, cc, cd, adc, dac,
                 limits, state, pipe, commands, outputs, converted, computed):
    """The loop of :mod:`aseismic.digital.loop` over the rows of ``exogenous``, from z = 0, h = 0 and the
    controller's ``state`` and latency ``pipe`` (next command first; both updated in place). Writes
    each sample's issued command, recorded outputs, converted inputs and computed v (before the D/A;
    ``outputs`` and ``computed`` start at zero). Returns (the sample that tripped the latch, the
    sample at which the command or the plant's state diverged (``DIVERGED``; for the state
    ``aseismic._kernels.first_diverged``), stopping there, the pipe's head), -1 for none."""
    z, z_next = np.zeros(a.shape[0]), np.zeros(a.shape[0])
    state_next = np.zeros(state.shape[0])
    sensed, held = np.zeros(cy.shape[0]), np.zeros(bu.shape[1])
    delay = pipe.shape[0]
    trip, head = -1, 0
    for k in range(exogenous.shape[0]):
        w, y, v, u = exogenous[k], converted[k], computed[k], commands[k]
        sensed[:] = 0.0
        matvec_add(sensed, cy, z)
        matvec_add(sensed, dyw, w)
        matvec_add(sensed, dyh, held)
        breach = False
        for i in range(y.shape[0]):
            y[i], _ = _convert(gains[i] * sensed[i], adc, i)
            breach = breach or abs(y[i]) > limits[i]
        matvec_add(v, cc, state)
        matvec_add(v, cd, y)
        saturated = False
        for j in range(u.shape[0]):
            u[j], clipped = _convert(v[j], dac, j)
            saturated = saturated or clipped
        if trip < 0 and (breach or saturated):
            trip = k
        if trip >= 0:
            u[:] = 0.0
            pipe[:] = 0.0
        if delay:
            for j in range(u.shape[0]):
                u[j], pipe[head, j] = pipe[head, j], u[j]
            head = (head + 1) % delay
        for j in range(u.shape[0]):
            if not np.isfinite(u[j]) or abs(u[j]) > DIVERGED:
                return trip, k, head
        out = outputs[k]
        matvec_add(out, co, z)
        matvec_add(out, dow, w)
        matvec_add(out, doh, held)
        matvec_add(out, dou, u)
        state_next[:] = 0.0
        matvec_add(state_next, ca, state)
        matvec_add(state_next, cb, y)
        state[:] = state_next
        z_next[:] = 0.0
        matvec_add(z_next, a, z)
        matvec_add(z_next, bw, w)
        matvec_add(z_next, bh, held)
        matvec_add(z_next, bu, u)
        z, z_next = z_next, z
        held[:] = u
        if first_diverged(z, 0) >= 0:
            return trip, k + 1, head
    return trip, -1, head
