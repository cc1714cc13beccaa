"""The compiled closed-loop integrator (numba).

Linear plant propagated exactly over each sub-step (``discretize.first_order_hold``); devices'
internal states advanced by their own RK4 kernel along the plant motion, on as many sub-steps of
the plant step as their stiffness needs at the moment; a discrete controller
sampled every ``n_sub`` sub-steps with zero-order hold. Plant inputs are ordered
``[excitation, device forces..., direct inputs...]``.

Each sub-step is a predictor–corrector: the plant moves with the device forces held, the devices
advance along that predicted motion, and the plant step is redone with the forces varying
linearly from their old to their new values (second order in the sub-step).

A device's command is its law's, decided at controller samples (a prescribed history's value at
the sample for a law that reads no demand), held to the next; or it passes a first-order driver
first (``_step_command``: a coil's current behind a current driver), integrated exactly over each
step with the law's command held, the device seeing the driver's output at the step's ends and
its midpoint value over the step.

The helpers are inlined and index into preallocated arrays instead of slicing them: every array
view or non-inlined call with array arguments costs reference counting in the hot loop (the
devices' parameters and states are one flat array each, read at per-device offsets; a view per
device and step cost a quarter of the run). The powers in the devices' rate bounds depend on the
parameters only and are taken once per run (``devices._kernels.rate_constants``).

``loop_kernel(mask)`` is the loop for devices of the model kinds in ``mask``: many loops of one
shape in one call (a single run is a batch of one). Only the kinds a loop has are compiled into
it, each kernel at its first call and then from numba's cache: all five models inlined into one
loop took ~100 s to compile in a fresh checkout, one model a few seconds. The models are
dispatched in the kernel's own code on the mask, a constant of the closure, so numba prunes the
absent models before it inlines the present ones (a branch in an inlined helper is pruned only
after the helper, every model in it, has been inlined). The per-model device step is a closure
with the model a constant too (``_device_step``). Numba's on-disk cache
does not notice an edit of an inlined function in another file: delete the ``.nbi``/``.nbc``
files under ``__pycache__`` after editing ``devices/_kernels.py``.

The kernels release the GIL: the engine runs batches on several threads at once (threads, not
``prange``: OpenMP's workers spin after each parallel region and slowed the Python assembly of the
next runs by half). A device that would need more than
``max_substeps`` RK4 sub-steps in one plant step stops the run: ``status`` then holds
``(1, step index, sub-steps needed, device)`` and the histories end at that step. A plant input
(a device's force, a direct input) or a plant state that is not finite or beyond
``aseismic._kernels.DIVERGENCE_LIMIT`` after a step stops the run too, with ``(2, step index,
DIVERGED_INPUT or DIVERGED_STATE, its index)``: the inputs are checked first (a device that
diverges drives the states with it).
"""

import functools

import numpy as np
from numba import njit

from aseismic._kernels import first_diverged, matvec_add
from aseismic.devices._kernels import (
    BILINEAR,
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
from aseismic.semiactive._kernels import MEMORY_SIZE, command

OK, TOO_MANY_SUBSTEPS, DIVERGED = 0, 1, 2
STATUS_SIZE = 4  # code, step index, sub-steps needed or what diverged, device or its index
DIVERGED_STATE, DIVERGED_INPUT = 0, 1  # status[2] of a diverged run: a plant state or a plant input
# One bit per device model kind (``kinds_mask``): module constants, so the loop's branch on
# ``mask & BIT`` is pruned before typing.
BINGHAM_BIT, GAMOTA_FILISKO_BIT, BOUC_WEN_BIT = 1 << BINGHAM, 1 << GAMOTA_FILISKO, 1 << BOUC_WEN
MODIFIED_BOUC_WEN_BIT, GENERALIZED_BIT, BILINEAR_BIT = 1 << MODIFIED_BOUC_WEN, 1 << GENERALIZED, 1 << BILINEAR
_KIND_BITS = (BINGHAM_BIT, GAMOTA_FILISKO_BIT, BOUC_WEN_BIT, MODIFIED_BOUC_WEN_BIT, GENERALIZED_BIT, BILINEAR_BIT)


@njit(cache=True, inline="always")
def _zero(vector):
    for i in range(vector.shape[0]):
        vector[i] = 0.0


@njit(cache=True, inline="always")
def _attachment_motion(motion, attach_c, attach_d, s, u):
    _zero(motion)
    matvec_add(motion, attach_c, s)
    matvec_add(motion, attach_d, u)


def _device_step(kind: int):
    """The plant step of one device of model ``kind``, the kind a constant of the closure: numba
    prunes the other models from it (the branches of the inlined device kernels) before the loop
    kernel inlines it, so only that model is compiled into the loop.

    ``step(p, po, q, qo, x0, v0, x1, v1, c, step, rate_0, rate_1, cap, work)`` advances the device
    in as many equal RK4 sub-steps as its stiffness at the larger sliding velocity of the step's
    ends needs (h·rho <= 1, see ``devices._kernels.rate_bound``) and returns ``(0, force at the
    step's end)``, or ``(count, 0)`` where the count needed is above ``cap`` (the device is then
    left as it was)."""

    @njit(inline="always")
    def device_step(p, po, q, qo, x0, v0, x1, v1, c, step, rate_0, rate_1, cap, work):
        sliding = max(abs(_sliding_velocity(kind, p, po, q, qo, x0, v0, c)),
                      abs(_sliding_velocity(kind, p, po, q, qo, x1, v1, c)))
        needed = np.ceil(step * _rate_bound(kind, p, po, (rate_0, rate_1), sliding, c))
        if needed > cap:
            return needed, 0.0
        _advance_interval(kind, p, po, q, qo, x0, v0, x1, v1, c, c, step, max(1, int(needed)), work)
        return 0.0, _force(kind, p, po, q, qo, x1, v1, c)

    return device_step


# The models with states (a Bingham model's force is all there is to it).
_gamota_filisko_step = _device_step(GAMOTA_FILISKO)
_bouc_wen_step = _device_step(BOUC_WEN)
_modified_bouc_wen_step = _device_step(MODIFIED_BOUC_WEN)
_generalized_step = _device_step(GENERALIZED)
_bilinear_step = _device_step(BILINEAR)


@njit(cache=True, inline="always")
def _sample_controller(s, u, y, meas_c, meas_d, noise, k, xc, xc_next, ad, bd, cc, dc, demands):
    for i in range(y.shape[0]):
        y[i] = noise[k, i]
    matvec_add(y, meas_c, s)
    matvec_add(y, meas_d, u)
    _zero(demands)
    matvec_add(demands, cc, xc)
    matvec_add(demands, dc, y)
    _zero(xc_next)
    matvec_add(xc_next, ad, xc)
    matvec_add(xc_next, bd, y)
    for i in range(xc.shape[0]):
        xc[i] = xc_next[i]


@njit(cache=True, inline="always")
def _commands(commands, y, u, demands, law_kinds, law_parameters, law_demands, law_force_channels, direct_demands,
              n_dev, memory, histories, sample):
    """The devices' commands from their laws at controller sample ``sample``; the direct inputs'
    demands into ``u``. A law that reads no demand gets its history's value at the sample instead
    (a prescribed command's; zeros for the others), the last one beyond its end (a loop with no
    prescribed command has a history of one sample)."""
    last = histories.shape[1] - 1
    for d in range(n_dev):
        channel = law_force_channels[d]
        measured = y[channel] if channel >= 0 else u[1 + d]
        demand = demands[law_demands[d]] if law_demands[d] >= 0 else histories[d, min(sample, last)]
        commands[d] = command(law_kinds[d], law_parameters[d], demand, measured, memory[d])
    for k in range(direct_demands.shape[0]):
        u[1 + n_dev + k] = demands[direct_demands[k]]


@njit(cache=True, inline="always")
def _start_command(commands, drivers, level, d):
    """The command device ``d`` sees at a step's start: its law's, or with a driver (gain
    ``drivers[d, 1]`` > 0) the driver's output ``level[d]`` times the gain."""
    gain = drivers[d, 1]
    return commands[d] if gain == 0.0 else gain * level[d]


@njit(cache=True, inline="always")
def _step_command(commands, drivers, level, following, d):
    """The command device ``d`` sees over a step: its law's, held; or with a driver (``drivers[d]``
    = decay ``exp(-step / tau)``, gain, limit) its output's midpoint value times the gain, the
    output following ``clip(command / gain, 0, limit)`` exactly over the step with the command
    held, its value at the step's end written into ``following[d]``."""
    decay, gain, limit = drivers[d, 0], drivers[d, 1], drivers[d, 2]
    if gain == 0.0:
        return commands[d]
    target = min(max(commands[d] / gain, 0.0), limit)
    following[d] = target + (level[d] - target) * decay
    return 0.5 * gain * (level[d] + following[d])


@njit(cache=True, inline="always")
def _record(history, row, values):
    for i in range(values.shape[0]):
        history[row, i] = values[i]


@njit(cache=True, inline="always")
def _start(kinds, params, q0, status):
    """A run's device arrays and rate constants, cleared status."""
    n_dev = kinds.shape[0]
    n_p = params.shape[1]
    p = params.reshape(-1)  # C-contiguous: views, made once
    q = q0.copy().reshape(-1)
    rates = np.zeros((max(n_dev, 1), 2))
    for d in range(n_dev):
        rates[d, 0], rates[d, 1] = rate_constants(kinds[d], p, d * n_p)
    for i in range(status.shape[0]):
        status[i] = 0
    return p, q, rates


def kinds_mask(kinds) -> int:
    """The bit set of the device model kinds in ``kinds`` (bit ``1 << kind`` per kind)."""
    mask = 0
    for kind in kinds:
        mask |= 1 << int(kind)
    return mask


@functools.cache
def loop_kernel(mask: int, driven: bool = False):
    """The compiled loop for devices of the kinds in ``mask`` (``kinds_mask``; module docstring),
    with command drivers where ``driven`` (else every driver is ignored: the drivers' branches,
    a tenth of a one-device run, are pruned like the absent models), compiled at its first call
    and cached on disk per mask and ``driven``.

    ``kernel(phi, gamma0, gamma1, excitation, n_steps, s0, attach_c, attach_d, meas_c, meas_d, noise,
    ad, bd, cc, dc, kinds, params, q0, law_kinds, law_parameters, law_demands, law_force_channels,
    direct_demands, histories, drivers, n_sub, record_every, step, max_substeps, states_out, inputs_out,
    commands_out, demands_out, drivers_out, device_states_out, status)`` runs many loops of one shape in
    one call: every argument but ``max_substeps`` has a leading axis, one entry per run
    (``excitation``, ``noise`` and ``histories`` padded; run ``r`` uses ``excitation[r, :n_steps[r] +
    1]``); ``q0`` holds one row of internal states per device (padded); ``histories`` one row per
    device of the command its law reads at each controller sample when it reads no demand
    (``_commands``); ``drivers`` one row per device, ``(exp(-step / tau), gain, limit, initial
    output)`` of its command's driver (``_step_command``), gain 0 for none. The recorded plant states,
    plant inputs, device commands, controller demands, drivers' outputs and, where
    ``device_states_out`` has rows, the devices' internal states (flat, ``n_q`` per device) every
    ``record_every`` sub-steps, and the status (module docstring), are written into the
    preallocated ``*_out`` and ``status`` arrays (rows past a run's length are left alone). A
    device of a kind outside ``mask`` is not simulated: its force stays zero.

    ``error_model="numpy"``: a division by zero gives inf or nan (the run then reports divergence)
    instead of raising; without the raising paths numba can pair and drop the reference counting
    of the arrays handed to the inlined device kernels, which otherwise cost four atomic calls per
    device evaluation.
    """
    if not 0 <= mask < 1 << len(_KIND_BITS):
        raise ValueError(f"not a mask of device kinds: {mask}")

    @njit(cache=True, nogil=True, error_model="numpy")
    def kernel(phi, gamma0, gamma1, excitation, n_steps, s0, attach_c, attach_d, meas_c, meas_d, noise, ad, bd, cc,
               dc, kinds, params, q0, law_kinds, law_parameters, law_demands, law_force_channels, direct_demands,
               histories, drivers, n_sub, record_every, step, max_substeps, states_out, inputs_out, commands_out,
               demands_out, drivers_out, device_states_out, status):
        # The device models are dispatched here, in the kernel's own code, on ``mask`` (a constant
        # of the closure): numba prunes the absent models' branches before it inlines the models.
        # One call per model kind, the kind a constant: with the kind read from ``kinds`` the model's
        # branches keep numba from pairing the reference counts of ``p`` and ``q`` (four atomic
        # calls per force, a third of the Table 8.1 run).
        ns, nu = gamma0.shape[1:]
        n_dev, n_p, n_q = kinds.shape[1], params.shape[2], q0.shape[2]
        cap = float(max_substeps)
        for r in range(excitation.shape[0]):
            p, q, rates = _start(kinds[r], params[r], q0[r], status[r])
            s, s_base, s_next = s0[r].copy(), np.empty(ns), np.empty(ns)
            u, u_next, du = np.zeros(nu), np.zeros(nu), np.zeros(nu)
            motion, motion_next = np.empty(2 * n_dev), np.empty(2 * n_dev)
            y, demands = np.zeros(meas_c.shape[1]), np.zeros(cc.shape[1])
            xc, xc_next = np.zeros(ad.shape[1]), np.zeros(ad.shape[1])
            commands = np.zeros(n_dev)
            drivers_r, histories_r = drivers[r], histories[r]
            level = drivers_r[:, 3].copy()  # the drivers' outputs
            following = level.copy()  # ... at the step's end
            memory = np.zeros((n_dev, MEMORY_SIZE))  # the laws' own states
            work = np.empty(5 * max(1, n_q))

            # this run's matrices, sliced once: a view made inside the step loop costs reference counting
            phi_r, gamma0_r, gamma1_r, excitation_r, h = phi[r], gamma0[r], gamma1[r], excitation[r], step[r]
            attach_c_r, attach_d_r, meas_c_r, meas_d_r = attach_c[r], attach_d[r], meas_c[r], meas_d[r]
            noise_r, ad_r, bd_r, cc_r, dc_r = noise[r], ad[r], bd[r], cc[r], dc[r]
            law_kinds_r, law_parameters_r, law_demands_r = law_kinds[r], law_parameters[r], law_demands[r]
            law_force_channels_r, direct_demands_r, kinds_r = law_force_channels[r], direct_demands[r], kinds[r]
            states_r, inputs_r, commands_r, demands_r = states_out[r], inputs_out[r], commands_out[r], demands_out[r]
            drivers_out_r, device_states_r = drivers_out[r], device_states_out[r]
            u[0] = excitation_r[0]
            to_sample, to_record, sample, row = 0, 0, 0, 0  # steps until the next sample / record
            for j in range(n_steps[r] + 1):
                # the devices' forces at the step's start
                _attachment_motion(motion, attach_c_r, attach_d_r, s, u)
                for d in range(n_dev):
                    kind, po, qo, x, v = kinds_r[d], d * n_p, d * n_q, motion[2 * d], motion[2 * d + 1]
                    c = _start_command(commands, drivers_r, level, d) if driven else commands[d]
                    if mask & GENERALIZED_BIT and kind == GENERALIZED:
                        u[1 + d] = _force(GENERALIZED, p, po, q, qo, x, v, c)
                    elif mask & MODIFIED_BOUC_WEN_BIT and kind == MODIFIED_BOUC_WEN:
                        u[1 + d] = _force(MODIFIED_BOUC_WEN, p, po, q, qo, x, v, c)
                    elif mask & BOUC_WEN_BIT and kind == BOUC_WEN:
                        u[1 + d] = _force(BOUC_WEN, p, po, q, qo, x, v, c)
                    elif mask & GAMOTA_FILISKO_BIT and kind == GAMOTA_FILISKO:
                        u[1 + d] = _force(GAMOTA_FILISKO, p, po, q, qo, x, v, c)
                    elif mask & BILINEAR_BIT and kind == BILINEAR:
                        u[1 + d] = _force(BILINEAR, p, po, q, qo, x, v, c)
                    elif mask & BINGHAM_BIT:
                        u[1 + d] = _force(BINGHAM, p, po, q, qo, x, v, c)
                if to_sample == 0:
                    to_sample = n_sub[r]
                    _sample_controller(s, u, y, meas_c_r, meas_d_r, noise_r, sample, xc, xc_next, ad_r, bd_r, cc_r,
                                       dc_r, demands)
                    _commands(commands, y, u, demands, law_kinds_r, law_parameters_r, law_demands_r,
                              law_force_channels_r, direct_demands_r, n_dev, memory, histories_r, sample)
                    sample += 1
                to_sample -= 1
                if to_record == 0:
                    to_record = record_every[r]
                    _record(states_r, row, s)
                    _record(inputs_r, row, u)
                    _record(commands_r, row, commands)
                    _record(demands_r, row, demands)
                    if driven:
                        _record(drivers_out_r, row, level)
                    if device_states_r.shape[0] > 0:
                        _record(device_states_r, row, q)
                    row += 1
                to_record -= 1
                if j == n_steps[r]:
                    break

                for i in range(nu):
                    u_next[i] = u[i]
                u_next[0] = excitation_r[j + 1]
                _zero(s_base)
                matvec_add(s_base, phi_r, s)
                matvec_add(s_base, gamma0_r, u)
                # predictor: device forces held over the step
                for i in range(ns):
                    s_next[i] = s_base[i] + gamma1_r[i, 0] * (u_next[0] - u[0])
                _attachment_motion(motion_next, attach_c_r, attach_d_r, s_next, u_next)
                # the devices advance along the predicted motion; their forces at its end
                for d in range(n_dev):
                    kind, po, qo, r0, r1 = kinds_r[d], d * n_p, d * n_q, rates[d, 0], rates[d, 1]
                    c = _step_command(commands, drivers_r, level, following, d) if driven else commands[d]
                    x0, v0, x1, v1 = motion[2 * d], motion[2 * d + 1], motion_next[2 * d], motion_next[2 * d + 1]
                    over = 0.0
                    if mask & GENERALIZED_BIT and kind == GENERALIZED:
                        over, u_next[1 + d] = _generalized_step(p, po, q, qo, x0, v0, x1, v1, c, h, r0, r1,
                                                                cap, work)
                    elif mask & MODIFIED_BOUC_WEN_BIT and kind == MODIFIED_BOUC_WEN:
                        over, u_next[1 + d] = _modified_bouc_wen_step(p, po, q, qo, x0, v0, x1, v1, c, h, r0,
                                                                      r1, cap, work)
                    elif mask & BOUC_WEN_BIT and kind == BOUC_WEN:
                        over, u_next[1 + d] = _bouc_wen_step(p, po, q, qo, x0, v0, x1, v1, c, h, r0, r1, cap,
                                                             work)
                    elif mask & GAMOTA_FILISKO_BIT and kind == GAMOTA_FILISKO:
                        over, u_next[1 + d] = _gamota_filisko_step(p, po, q, qo, x0, v0, x1, v1, c, h, r0, r1,
                                                                   cap, work)
                    elif mask & BILINEAR_BIT and kind == BILINEAR:
                        over, u_next[1 + d] = _bilinear_step(p, po, q, qo, x0, v0, x1, v1, c, h, r0, r1, cap, work)
                    elif mask & BINGHAM_BIT:
                        u_next[1 + d] = _force(BINGHAM, p, po, q, qo, x1, v1, c)  # no states
                    if over > 0.0:
                        status[r, 0], status[r, 1] = TOO_MANY_SUBSTEPS, j
                        status[r, 2], status[r, 3] = int(min(over, 9e18)), d
                        break
                if status[r, 0] != OK:
                    break
                if driven:
                    for d in range(n_dev):
                        level[d] = following[d]
                # corrector: forces linear over the step
                for i in range(nu):
                    du[i] = u_next[i] - u[i]
                    u[i] = u_next[i]
                for i in range(ns):
                    s[i] = s_base[i]
                matvec_add(s, gamma1_r, du)
                bad, what = first_diverged(u, 1), DIVERGED_INPUT
                if bad < 0:
                    bad, what = first_diverged(s, 0), DIVERGED_STATE
                if bad >= 0:
                    status[r, 0], status[r, 1], status[r, 2], status[r, 3] = DIVERGED, j + 1, what, bad
                    break

    return kernel


@njit(cache=True, nogil=True)
def outputs(states, inputs, c, d):
    """``states @ c.T + inputs @ d.T`` row by row, without BLAS: OpenBLAS's worker threads keep
    spinning after a call and, on a two-core machine, slow the integrator that runs next. The
    innermost loop runs over the outputs, contiguous in the result and in the transposed matrices
    (it vectorizes; the sums are taken in the same order as a dot product per output)."""
    c_t, d_t = np.ascontiguousarray(c.T), np.ascontiguousarray(d.T)
    result = np.zeros((states.shape[0], c.shape[0]))
    for k in range(states.shape[0]):
        for j in range(c_t.shape[0]):
            x = states[k, j]
            for i in range(c_t.shape[1]):
                result[k, i] += c_t[j, i] * x
        for j in range(d_t.shape[0]):
            x = inputs[k, j]
            for i in range(d_t.shape[1]):
                result[k, i] += d_t[j, i] * x
    return result
