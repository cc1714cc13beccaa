"""The compiled loop of the MR damper rig (numba): the linear rig with the damper and its current
driver closed around it, under an open-loop table drive and voltage command.

It is the closed-loop engine's scheme (:mod:`aseismic.simulation._kernels`) for one device, whose
step it calls (``_generalized_step``): the linear rig propagated exactly over each step
(``first_order_hold``), the damper's states advanced by their RK4 kernel on as many sub-steps as
their stiffness needs, predictor–corrector on the force. What the engine has no place for is here:
the command is a history given in advance, not a law at controller samples, and it passes the
current driver, ``i' = (i* - i) / tau`` with ``i*`` the commanded current, integrated exactly over
each step (the command held), before it reaches the damper's own filter (eq. 7.18) as the current's
equivalent voltage, held over the step at its midpoint value.

Plant inputs are ``[drive, f1]``; ``f1 = -f``, the damper's force on its end, floor 1 or the rig's
attachment node (the damper's force resists its own positive velocity; ``x_row``, ``v_row`` read it).

With a controller (``ratio`` > 0) the commanded current is not given but decided by the DSP every
``ratio`` steps: it samples the measurements (plant outputs and the damper force, plus their noise),
steps its discrete controller to the desired force ``fc`` and applies the clipped-optimal law
(eq. 8.4, :func:`aseismic.semiactive._kernels.command`), the voltage held to the next sample.
"""

import numpy as np
from numba import njit

from aseismic._kernels import first_diverged, is_diverged
from aseismic.devices._kernels import GENERALIZED, _force, rate_constants
from aseismic.semiactive._kernels import MEMORY_SIZE
from aseismic.semiactive._kernels import command as law_command
from aseismic.simulation._kernels import DIVERGED, OK, TOO_MANY_SUBSTEPS, _generalized_step


@njit(cache=True, inline="always")
def _dot(row, vector):
    total = 0.0
    for i in range(row.shape[0]):
        total += row[i] * vector[i]
    return total


NONE_DIVERGED = -2


@njit(cache=True, inline="always")
def _diverged(force, s):
    """-1 where the damper's ``force`` diverged (``is_diverged``), else the first diverged plant
    state's index, else ``NONE_DIVERGED``."""
    if is_diverged(force):
        return -1
    bad = first_diverged(s, 0)
    return NONE_DIVERGED if bad < 0 else bad


@njit(cache=True, inline="always")
def _propagate(out, phi, gamma0, s, u0, u1):
    for i in range(phi.shape[0]):
        total = gamma0[i, 0] * u0 + gamma0[i, 1] * u1
        for j in range(phi.shape[1]):
            total += phi[i, j] * s[j]
        out[i] = total


@njit(cache=True)
def _dsp_sample(k, s, drive, force, read, feed, noise, ad, bd, cd, dd, xc, y, law, v_max, memory):
    """The DSP's sample ``k``: measurements ``read s + feed [drive, -force]`` then the force, plus
    ``noise[k]``; the controller steps; returns (desired force, voltage)."""
    m = read.shape[0]
    for i in range(m):
        y[i] = _dot(read[i], s) + feed[i, 0] * drive - feed[i, 1] * force + noise[k, i]
    y[m] = force + noise[k, m]
    demand = 0.0
    for i in range(y.shape[0]):
        demand += dd[0, i] * y[i]
    for i in range(xc.shape[0]):
        demand += cd[0, i] * xc[i]
    updated = ad @ xc + bd @ y
    for i in range(xc.shape[0]):
        xc[i] = updated[i]
    return demand, law_command(law, v_max, demand, y[m], memory)


@njit(cache=True, nogil=True, error_model="numpy")
def run_damper_rig(phi, gamma0, gamma1, drive, target, decay, volts_per_amp, x_row, v_row, p, q, s, current,
                   step, max_substeps, states_out, force_out, current_out, filtered_out, status,
                   ratio, read, feed, noise, ad, bd, cd, dd, law, v_max, max_current, command_out, demand_out):
    """Integrate from the plant state ``s``, damper state ``q`` and driver current ``current`` (A)
    over ``drive.size - 1`` steps of ``step`` s: ``drive`` (m) per step, linear across it;
    ``target`` the commanded current (A) per step, held over it; ``decay = exp(-step / tau)``.
    ``x_row``, ``v_row`` read the damper's displacement and velocity from the plant state. Writes
    every step's plant state, damper force (N), current (A) and the damper's filtered command
    u (V) into the ``*_out`` arrays; ``status`` is ``(OK, 0, 0)``, ``(TOO_MANY_SUBSTEPS, step
    index, sub-steps needed)``, or ``(DIVERGED, step index, -1)`` where the damper's force (``(DIVERGED,
    step index, i)`` where plant state ``i``) is not finite or beyond ``DIVERGENCE_LIMIT``
    (``aseismic._kernels.first_diverged``), the histories then ending there. ``ratio`` > 0: the DSP of the
    module docstring (``read``, ``feed``: the measured rows; ``noise``: per sample and measurement;
    ``ad``..``dd``: the discrete controller; ``law``, ``v_max``: the command law), writing each
    step's voltage and desired force into ``command_out``, ``demand_out``; ``target`` then unused."""
    ns = phi.shape[0]
    s, q = s.copy(), q.copy()
    base, predicted = np.empty(ns), np.empty(ns)
    work = np.empty(15)
    rate_0, rate_1 = rate_constants(GENERALIZED, p, 0)
    cap = float(max_substeps)
    status[0], status[1], status[2] = OK, 0, 0
    x, v = _dot(x_row, s), _dot(v_row, s)
    force = _force(GENERALIZED, p, 0, q, 0, x, v, volts_per_amp * current)
    xc, y = np.zeros(ad.shape[0]), np.zeros(bd.shape[1])
    memory = np.zeros(MEMORY_SIZE)  # the law's own state
    wanted, volts, demand = 0.0, 0.0, 0.0
    for j in range(drive.shape[0]):
        if ratio > 0:
            if j % ratio == 0:
                demand, volts = _dsp_sample(j // ratio, s, drive[j], force, read, feed, noise, ad, bd, cd, dd, xc,
                                            y, law, v_max, memory)
                wanted = min(max(volts / volts_per_amp, 0.0), max_current)
            command_out[j], demand_out[j] = volts, demand
        else:
            wanted = target[j]
        for i in range(ns):
            states_out[j, i] = s[i]
        force_out[j], current_out[j], filtered_out[j] = force, current, q[2]
        if j == drive.shape[0] - 1:
            break
        following = wanted + (current - wanted) * decay
        command = 0.5 * volts_per_amp * (current + following)
        _propagate(base, phi, gamma0, s, drive[j], -force)
        for i in range(ns):
            predicted[i] = base[i] + gamma1[i, 0] * (drive[j + 1] - drive[j])
        x_next, v_next = _dot(x_row, predicted), _dot(v_row, predicted)
        over, force_next = _generalized_step(p, 0, q, 0, x, v, x_next, v_next, command, step, rate_0, rate_1, cap,
                                             work)
        if over > 0.0:
            status[0], status[1], status[2] = TOO_MANY_SUBSTEPS, j, int(min(over, 9e18))
            return
        for i in range(ns):
            s[i] = base[i] + gamma1[i, 0] * (drive[j + 1] - drive[j]) + gamma1[i, 1] * (force - force_next)
        current = following
        x, v = _dot(x_row, s), _dot(v_row, s)
        force = _force(GENERALIZED, p, 0, q, 0, x, v, volts_per_amp * current)
        bad = _diverged(force, s)
        if bad > NONE_DIVERGED:
            status[0], status[1], status[2] = DIVERGED, j + 1, bad
            return
