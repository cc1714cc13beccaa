"""The compiled closed-loop integrator (numba).

Linear plant propagated exactly over each sub-step (``discretize.first_order_hold``); devices'
internal states advanced by their own RK4 kernel along the plant motion, on as many sub-steps of
the plant step as their stiffness needs at the moment; a discrete controller
sampled every ``n_sub`` sub-steps with zero-order hold. Plant inputs are ordered
``[excitation, device forces..., direct inputs...]``.

Each sub-step is a predictor–corrector: the plant moves with the device forces held, the devices
advance along that predicted motion, and the plant step is redone with the forces varying
linearly from their old to their new values (second order in the sub-step).

The helpers are inlined and index into preallocated arrays instead of slicing them: every array
view or non-inlined call with array arguments costs reference counting in the hot loop.
"""

import numpy as np
from numba import njit

from aseismic.devices._kernels import advance_interval, force, rate_bound, sliding_velocity
from aseismic.semiactive._kernels import command


@njit(cache=True, inline="always")
def _matvec_add(out, matrix, vector):
    for i in range(matrix.shape[0]):
        total = 0.0
        for j in range(matrix.shape[1]):
            total += matrix[i, j] * vector[j]
        out[i] += total


@njit(cache=True, inline="always")
def _attachment_motion(motion, attach_c, attach_d, s, u):
    motion[:] = 0.0
    _matvec_add(motion, attach_c, s)
    _matvec_add(motion, attach_d, u)


@njit(cache=True, inline="always")
def _device_forces(u, kinds, params, states, motion, commands):
    for d in range(kinds.shape[0]):
        u[1 + d] = force(kinds[d], params[d], states[d], motion[2 * d], motion[2 * d + 1], commands[d])


@njit(cache=True, inline="always")
def _advance_device(kind, p, q, x0, v0, x1, v1, command, step, work):
    """Advance a device over one plant step in as many equal RK4 sub-steps as its stiffness at the
    current sliding velocity needs (h·rho <= 1, see ``devices._kernels.rate_bound``)."""
    sliding = max(abs(sliding_velocity(kind, p, q, x0, v0, command)),
                  abs(sliding_velocity(kind, p, q, x1, v1, command)))
    n_sub = max(1, int(np.ceil(step * rate_bound(kind, p, sliding, command))))
    advance_interval(kind, p, q, x0, v0, x1, v1, command, command, step, n_sub, work)


@njit(cache=True, inline="always")
def _sample_controller(s, u, y, meas_c, meas_d, noise, k, xc, xc_next, ad, bd, cc, dc, demands):
    for i in range(y.shape[0]):
        y[i] = noise[k, i]
    _matvec_add(y, meas_c, s)
    _matvec_add(y, meas_d, u)
    demands[:] = 0.0
    _matvec_add(demands, cc, xc)
    _matvec_add(demands, dc, y)
    xc_next[:] = 0.0
    _matvec_add(xc_next, ad, xc)
    _matvec_add(xc_next, bd, y)
    xc[:] = xc_next


@njit(cache=True, inline="always")
def _record(history, row, values):
    for i in range(values.shape[0]):
        history[row, i] = values[i]


@njit(cache=True)
def run_closed_loop(phi, gamma0, gamma1, excitation, s0, attach_c, attach_d, meas_c, meas_d, noise,
                    ad, bd, cc, dc, kinds, params, q0, law_kinds, law_parameters, law_demands,
                    law_force_channels, direct_demands, n_sub, record_every, step):
    """``q0`` holds one row of internal states per device (padded); returns the recorded
    plant states, plant inputs, device commands and controller demands every ``record_every``
    sub-steps."""
    n_steps = excitation.shape[0] - 1
    ns, nu = gamma0.shape
    n_dev = kinds.shape[0]
    n_rec = n_steps // record_every + 1
    states_out = np.empty((n_rec, ns))
    inputs_out = np.empty((n_rec, nu))
    commands_out = np.zeros((n_rec, n_dev))
    demands_out = np.zeros((n_rec, cc.shape[0]))

    s, s_base, s_next = s0.copy(), np.empty(ns), np.empty(ns)
    q = q0.copy()
    u, u_next, du = np.zeros(nu), np.zeros(nu), np.zeros(nu)
    motion, motion_next = np.empty(2 * n_dev), np.empty(2 * n_dev)
    y, demands = np.zeros(meas_c.shape[0]), np.zeros(cc.shape[0])
    xc, xc_next = np.zeros(ad.shape[0]), np.zeros(ad.shape[0])
    commands = np.zeros(n_dev)
    work = np.empty(5 * max(1, q.shape[1]))

    u[0] = excitation[0]
    _attachment_motion(motion, attach_c, attach_d, s, u)
    _device_forces(u, kinds, params, q, motion, commands)
    for j in range(n_steps + 1):
        if j % n_sub == 0:
            _sample_controller(s, u, y, meas_c, meas_d, noise, j // n_sub, xc, xc_next, ad, bd, cc, dc,
                               demands)
            for d in range(n_dev):
                channel = law_force_channels[d]
                measured = y[channel] if channel >= 0 else u[1 + d]
                demand = demands[law_demands[d]] if law_demands[d] >= 0 else 0.0
                commands[d] = command(law_kinds[d], law_parameters[d], demand, measured)
            for k in range(direct_demands.shape[0]):
                u[1 + n_dev + k] = demands[direct_demands[k]]
        if j % record_every == 0:
            row = j // record_every
            _record(states_out, row, s)
            _record(inputs_out, row, u)
            _record(commands_out, row, commands)
            _record(demands_out, row, demands)
        if j == n_steps:
            break

        for i in range(nu):
            u_next[i] = u[i]
        u_next[0] = excitation[j + 1]
        s_base[:] = 0.0
        _matvec_add(s_base, phi, s)
        _matvec_add(s_base, gamma0, u)
        # predictor: device forces held over the step
        for i in range(ns):
            s_next[i] = s_base[i] + gamma1[i, 0] * (u_next[0] - u[0])
        _attachment_motion(motion_next, attach_c, attach_d, s_next, u_next)
        for d in range(n_dev):
            _advance_device(kinds[d], params[d], q[d], motion[2 * d], motion[2 * d + 1], motion_next[2 * d],
                            motion_next[2 * d + 1], commands[d], step, work)
        _device_forces(u_next, kinds, params, q, motion_next, commands)
        # corrector: forces linear over the step
        for i in range(nu):
            du[i] = u_next[i] - u[i]
            u[i] = u_next[i]
        for i in range(ns):
            s[i] = s_base[i]
        _matvec_add(s, gamma1, du)
        _attachment_motion(motion, attach_c, attach_d, s, u)
        _device_forces(u, kinds, params, q, motion, commands)
    return states_out, inputs_out, commands_out, demands_out


@njit(cache=True)
def outputs(states, inputs, c, d):
    """``states @ c.T + inputs @ d.T`` row by row, without BLAS: OpenBLAS's worker threads keep
    spinning after a call and, on a two-core machine, slow the integrator that runs next."""
    result = np.zeros((states.shape[0], c.shape[0]))
    for k in range(states.shape[0]):
        for i in range(c.shape[0]):
            total = 0.0
            for j in range(c.shape[1]):
                total += c[i, j] * states[k, j]
            for j in range(d.shape[1]):
                total += d[i, j] * inputs[k, j]
            result[k, i] = total
    return result
