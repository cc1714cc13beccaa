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
view or non-inlined call with array arguments costs reference counting in the hot loop (the
devices' parameters and states are one flat array each, read at per-device offsets; a view per
device and step cost a quarter of the run). The powers in the devices' rate bounds depend on the
parameters only and are taken once per run (``devices._kernels.rate_constants``).

``run_closed_loop`` runs one loop; ``run_closed_loop_batch`` runs many loops of the same shape in
one call. Both release the GIL: the engine runs batches on several threads at once (threads, not
``prange``: OpenMP's workers spin after each parallel region and slowed the Python assembly of the
next runs by half). A device that would need more than
``max_substeps`` RK4 sub-steps in one plant step stops the run: ``status`` then holds
``(1, step index, sub-steps needed, device)`` and the histories end at that step.
"""

import numpy as np
from numba import njit

from aseismic.devices._kernels import (
    BINGHAM,
    BOUC_WEN,
    GAMOTA_FILISKO,
    GENERALIZED,
    MODIFIED_BOUC_WEN,
    _advance_interval,
    _force,
    _rate_bound,
    _sliding_velocity,
    rate_constants,
)
from aseismic.semiactive._kernels import command

OK, TOO_MANY_SUBSTEPS = 0, 1
STATUS_SIZE = 4  # code, step index, sub-steps needed, device


@njit(cache=True, inline="always")
def _matvec_add(out, matrix, vector):
    for i in range(matrix.shape[0]):
        total = 0.0
        for j in range(matrix.shape[1]):
            total += matrix[i, j] * vector[j]
        out[i] += total


@njit(cache=True, inline="always")
def _zero(vector):
    for i in range(vector.shape[0]):
        vector[i] = 0.0


@njit(cache=True, inline="always")
def _attachment_motion(motion, attach_c, attach_d, s, u):
    _zero(motion)
    _matvec_add(motion, attach_c, s)
    _matvec_add(motion, attach_d, u)


@njit(cache=True, inline="always")
def _device_forces(u, kinds, p, n_p, q, n_q, motion, commands):
    # one call per model kind, the kind a constant: with the kind read from ``kinds`` the model's
    # branches keep numba from pairing the reference counts of ``p`` and ``q`` (four atomic calls
    # per force, a third of the Table 8.1 run)
    for d in range(kinds.shape[0]):
        kind, po, qo, x, v, c = kinds[d], d * n_p, d * n_q, motion[2 * d], motion[2 * d + 1], commands[d]
        if kind == GENERALIZED:
            u[1 + d] = _force(GENERALIZED, p, po, q, qo, x, v, c)
        elif kind == MODIFIED_BOUC_WEN:
            u[1 + d] = _force(MODIFIED_BOUC_WEN, p, po, q, qo, x, v, c)
        elif kind == BOUC_WEN:
            u[1 + d] = _force(BOUC_WEN, p, po, q, qo, x, v, c)
        elif kind == GAMOTA_FILISKO:
            u[1 + d] = _force(GAMOTA_FILISKO, p, po, q, qo, x, v, c)
        else:
            u[1 + d] = _force(BINGHAM, p, po, q, qo, x, v, c)


@njit(cache=True, inline="always")
def _advance_device(kind, p, po, q, qo, x0, v0, x1, v1, c, step, rate_0, rate_1, cap, work):
    """Advance one device over a plant step in as many equal RK4 sub-steps as its stiffness at the
    larger sliding velocity of the step's ends needs (h·rho <= 1, see ``devices._kernels.rate_bound``);
    returns 0, or the count needed where it is above ``cap`` (the device is then left as it was)."""
    sliding = max(abs(_sliding_velocity(kind, p, po, q, qo, x0, v0, c)),
                  abs(_sliding_velocity(kind, p, po, q, qo, x1, v1, c)))
    needed = np.ceil(step * _rate_bound(kind, p, po, (rate_0, rate_1), sliding, c))
    if needed > cap:
        return needed
    _advance_interval(kind, p, po, q, qo, x0, v0, x1, v1, c, c, step, max(1, int(needed)), work)
    return 0.0


@njit(cache=True, inline="always")
def _step_devices(u_next, kinds, p, n_p, q, n_q, motion, motion_next, commands, step, rates, cap, work, status):
    """Advance every device over one plant step (``_advance_device``), then write their forces
    into ``u_next``; a device needing more than ``cap`` sub-steps stops the loop with the count and
    the device in ``status``. One call per model kind, as ``_device_forces``."""
    for d in range(kinds.shape[0]):
        kind, po, qo, c, r0, r1 = kinds[d], d * n_p, d * n_q, commands[d], rates[d, 0], rates[d, 1]
        x0, v0, x1, v1 = motion[2 * d], motion[2 * d + 1], motion_next[2 * d], motion_next[2 * d + 1]
        if kind == GENERALIZED:
            over = _advance_device(GENERALIZED, p, po, q, qo, x0, v0, x1, v1, c, step, r0, r1, cap, work)
        elif kind == MODIFIED_BOUC_WEN:
            over = _advance_device(MODIFIED_BOUC_WEN, p, po, q, qo, x0, v0, x1, v1, c, step, r0, r1, cap, work)
        elif kind == BOUC_WEN:
            over = _advance_device(BOUC_WEN, p, po, q, qo, x0, v0, x1, v1, c, step, r0, r1, cap, work)
        elif kind == GAMOTA_FILISKO:
            over = _advance_device(GAMOTA_FILISKO, p, po, q, qo, x0, v0, x1, v1, c, step, r0, r1, cap, work)
        else:
            over = _advance_device(BINGHAM, p, po, q, qo, x0, v0, x1, v1, c, step, r0, r1, cap, work)
        if over > 0.0:
            status[0], status[2], status[3] = TOO_MANY_SUBSTEPS, int(min(over, 9e18)), d
            return
    _device_forces(u_next, kinds, p, n_p, q, n_q, motion_next, commands)


@njit(cache=True, inline="always")
def _sample_controller(s, u, y, meas_c, meas_d, noise, k, xc, xc_next, ad, bd, cc, dc, demands):
    for i in range(y.shape[0]):
        y[i] = noise[k, i]
    _matvec_add(y, meas_c, s)
    _matvec_add(y, meas_d, u)
    _zero(demands)
    _matvec_add(demands, cc, xc)
    _matvec_add(demands, dc, y)
    _zero(xc_next)
    _matvec_add(xc_next, ad, xc)
    _matvec_add(xc_next, bd, y)
    for i in range(xc.shape[0]):
        xc[i] = xc_next[i]


@njit(cache=True, inline="always")
def _record(history, row, values):
    for i in range(values.shape[0]):
        history[row, i] = values[i]


@njit(cache=True, nogil=True, error_model="numpy")
def _run(phi, gamma0, gamma1, excitation, n_steps, s0, attach_c, attach_d, meas_c, meas_d, noise,
          ad, bd, cc, dc, kinds, params, q0, law_kinds, law_parameters, law_demands, law_force_channels,
          direct_demands, n_sub, record_every, step, max_substeps, states_out, inputs_out, commands_out,
          demands_out, status):
    """One loop over ``excitation[:n_steps + 1]``, recording into the ``*_out`` arrays (rows
    ``0 .. n_steps // record_every``); ``status`` as the module docstring says.

    ``error_model="numpy"``: a division by zero gives inf or nan (the run then reports divergence)
    instead of raising; without the raising paths numba can pair and drop the reference counting
    of the arrays handed to the inlined device kernels, which otherwise cost four atomic calls per
    device evaluation.
    """
    ns, nu = gamma0.shape
    n_dev = kinds.shape[0]
    n_p, n_q = params.shape[1], q0.shape[1]
    p = params.reshape(-1)  # C-contiguous: views, made once
    q = q0.copy().reshape(-1)
    rates = np.zeros((max(n_dev, 1), 2))
    for d in range(n_dev):
        rates[d, 0], rates[d, 1] = rate_constants(kinds[d], p, d * n_p)
    for i in range(status.shape[0]):
        status[i] = 0

    s, s_base, s_next = s0.copy(), np.empty(ns), np.empty(ns)
    u, u_next, du = np.zeros(nu), np.zeros(nu), np.zeros(nu)
    motion, motion_next = np.empty(2 * n_dev), np.empty(2 * n_dev)
    y, demands = np.zeros(meas_c.shape[0]), np.zeros(cc.shape[0])
    xc, xc_next = np.zeros(ad.shape[0]), np.zeros(ad.shape[0])
    commands = np.zeros(n_dev)
    work = np.empty(5 * max(1, n_q))
    cap = float(max_substeps)

    u[0] = excitation[0]
    _attachment_motion(motion, attach_c, attach_d, s, u)
    _device_forces(u, kinds, p, n_p, q, n_q, motion, commands)
    to_sample, to_record, sample, row = 0, 0, 0, 0  # steps until the next sample / record
    for j in range(n_steps + 1):
        if to_sample == 0:
            to_sample = n_sub
            _sample_controller(s, u, y, meas_c, meas_d, noise, sample, xc, xc_next, ad, bd, cc, dc, demands)
            sample += 1
            for d in range(n_dev):
                channel = law_force_channels[d]
                measured = y[channel] if channel >= 0 else u[1 + d]
                demand = demands[law_demands[d]] if law_demands[d] >= 0 else 0.0
                commands[d] = command(law_kinds[d], law_parameters[d], demand, measured)
            for k in range(direct_demands.shape[0]):
                u[1 + n_dev + k] = demands[direct_demands[k]]
        to_sample -= 1
        if to_record == 0:
            to_record = record_every
            _record(states_out, row, s)
            _record(inputs_out, row, u)
            _record(commands_out, row, commands)
            _record(demands_out, row, demands)
            row += 1
        to_record -= 1
        if j == n_steps:
            break

        for i in range(nu):
            u_next[i] = u[i]
        u_next[0] = excitation[j + 1]
        _zero(s_base)
        _matvec_add(s_base, phi, s)
        _matvec_add(s_base, gamma0, u)
        # predictor: device forces held over the step
        for i in range(ns):
            s_next[i] = s_base[i] + gamma1[i, 0] * (u_next[0] - u[0])
        _attachment_motion(motion_next, attach_c, attach_d, s_next, u_next)
        _step_devices(u_next, kinds, p, n_p, q, n_q, motion, motion_next, commands, step, rates, cap, work,
                      status)
        if status[0] != OK:
            status[1] = j
            return
        # corrector: forces linear over the step
        for i in range(nu):
            du[i] = u_next[i] - u[i]
            u[i] = u_next[i]
        for i in range(ns):
            s[i] = s_base[i]
        _matvec_add(s, gamma1, du)
        _attachment_motion(motion, attach_c, attach_d, s, u)
        _device_forces(u, kinds, p, n_p, q, n_q, motion, commands)


@njit(cache=True, nogil=True)
def run_closed_loop(phi, gamma0, gamma1, excitation, s0, attach_c, attach_d, meas_c, meas_d, noise,
                    ad, bd, cc, dc, kinds, params, q0, law_kinds, law_parameters, law_demands,
                    law_force_channels, direct_demands, n_sub, record_every, step, max_substeps):
    """``q0`` holds one row of internal states per device (padded); returns the recorded
    plant states, plant inputs, device commands and controller demands every ``record_every``
    sub-steps, and the status (module docstring)."""
    n_steps = excitation.shape[0] - 1
    n_rec = n_steps // record_every + 1
    states_out = np.zeros((n_rec, gamma0.shape[0]))
    inputs_out = np.zeros((n_rec, gamma0.shape[1]))
    commands_out = np.zeros((n_rec, kinds.shape[0]))
    demands_out = np.zeros((n_rec, cc.shape[0]))
    status = np.zeros(STATUS_SIZE, dtype=np.int64)
    _run(phi, gamma0, gamma1, excitation, n_steps, s0, attach_c, attach_d, meas_c, meas_d, noise, ad, bd, cc, dc,
         kinds, params, q0, law_kinds, law_parameters, law_demands, law_force_channels, direct_demands, n_sub,
         record_every, step, max_substeps, states_out, inputs_out, commands_out, demands_out, status)
    return states_out, inputs_out, commands_out, demands_out, status


@njit(cache=True, nogil=True)
def run_closed_loop_batch(phi, gamma0, gamma1, excitation, n_steps, s0, attach_c, attach_d, meas_c, meas_d, noise,
                          ad, bd, cc, dc, kinds, params, q0, law_kinds, law_parameters, law_demands,
                          law_force_channels, direct_demands, n_sub, record_every, step, max_substeps,
                          states_out, inputs_out, commands_out, demands_out, status):
    """``run_closed_loop`` for many loops of one shape: every argument gains a leading
    axis, one entry per run (``excitation`` and ``noise`` padded; run ``r`` uses
    ``excitation[r, :n_steps[r] + 1]``), and the histories and statuses are written into the
    preallocated ``*_out`` and ``status`` arrays (rows past a run's length are left alone)."""
    for r in range(excitation.shape[0]):
        _run(phi[r], gamma0[r], gamma1[r], excitation[r], n_steps[r], s0[r], attach_c[r], attach_d[r], meas_c[r],
             meas_d[r], noise[r], ad[r], bd[r], cc[r], dc[r], kinds[r], params[r], q0[r], law_kinds[r],
             law_parameters[r], law_demands[r], law_force_channels[r], direct_demands[r], n_sub[r],
             record_every[r], step[r], max_substeps, states_out[r], inputs_out[r], commands_out[r], demands_out[r],
             status[r])


@njit(cache=True, nogil=True)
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
