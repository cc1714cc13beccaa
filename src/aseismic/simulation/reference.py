"""The slow, obvious path through the same closed loop: ``scipy.integrate.solve_ivp`` between
controller samples. Tests compare the compiled engine with it.

Same semantics as :func:`aseismic.simulation.simulate`: the excitation linear between samples, the
controller sampled with zero-order hold, commands held between samples. Only the integration
differs: an adaptive, error-controlled solver on the whole state (plant and device states)
instead of exact plant propagation with predictor–corrector coupling.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from aseismic._validate import DIVERGENCE_LIMIT, diverged
from aseismic.devices import _kernels as device_kernels
from aseismic.errors import InputError, SimulationError
from aseismic.excitation import GroundMotion
from aseismic.semiactive import _kernels as law_kernels
from aseismic.simulation.engine import LoopAssembly, assemble, response
from aseismic.simulation.response import Response


class _Plant:
    """Right-hand side of the continuous closed loop with commands and direct inputs held."""

    def __init__(self, loop: LoopAssembly, excitation: GroundMotion):
        self.loop, self.excitation = loop, excitation
        self.kinds, self.params = loop.device_arrays.kinds, loop.device_arrays.parameters
        self.sizes = [int(device_kernels.n_states(k)) for k in self.kinds]
        self.ns = loop.a.shape[0]
        self.inputs = np.zeros(loop.b.shape[1])
        self.commands = np.zeros(len(self.kinds))

    def split(self, z):
        s, rest, states = z[: self.ns], z[self.ns :], []
        for size in self.sizes:
            states.append(rest[:size])
            rest = rest[size:]
        return s, states

    def inputs_at(self, t, z) -> np.ndarray:
        s, states = self.split(z)
        u = self.inputs.copy()
        u[0] = self.excitation.at(t)
        motion = self.loop.attach_c @ s + self.loop.attach_d @ u
        for d, (kind, p, q) in enumerate(zip(self.kinds, self.params, states)):
            u[1 + d] = device_kernels.force(kind, p, q, motion[2 * d], motion[2 * d + 1], self.commands[d])
        return u

    def __call__(self, t, z):
        s, states = self.split(z)
        u = self.inputs_at(t, z)
        motion = self.loop.attach_c @ s + self.loop.attach_d @ u
        rates = [self.loop.a @ s + self.loop.b @ u]
        for d, (kind, p, q) in enumerate(zip(self.kinds, self.params, states)):
            dq = np.zeros(len(q))
            device_kernels.derivatives(kind, p, np.ascontiguousarray(q), motion[2 * d], motion[2 * d + 1],
                                       self.commands[d], dq)
            rates.append(dq)
        return np.concatenate(rates)


def simulate_reference(plant, excitation: GroundMotion, *, rtol: float = 1e-9, atol: float = 1e-12,
                       method: str = "LSODA", **options) -> Response:
    """Simulate like :func:`aseismic.simulation.simulate` with ``solve_ivp`` (slow; for checks)."""
    loop = _assemble(plant, excitation, options)
    rhs = _Plant(loop, excitation)
    controller, devices = loop.controller, loop.device_arrays
    n_sub = controller.steps_per_sample
    z = np.concatenate([loop.initial_state] + [devices.initial_states[d, :size] for d, size in enumerate(rhs.sizes)])
    xc = np.zeros(controller.a.shape[0])
    memory = np.zeros((len(rhs.kinds), law_kernels.MEMORY_SIZE))  # the laws' own states
    n_steps = loop.excitation.shape[0] - 1
    record_steps = np.arange(0, n_steps + 1, loop.record_every)
    rows = {"states": [], "inputs": [], "commands": [], "demands": []}
    for start in range(0, max(n_steps, 1), n_sub):
        t0 = start * loop.step
        u = rhs.inputs_at(t0, z)
        y = loop.meas_c @ z[: rhs.ns] + loop.meas_d @ u + loop.noise[start // n_sub]
        demands = controller.c @ xc + controller.d @ y
        xc = controller.a @ xc + controller.b @ y
        for d in range(len(rhs.kinds)):
            channel, demand_index = devices.force_channels[d], devices.law_demands[d]
            measured = y[channel] if channel >= 0 else u[1 + d]
            history = devices.histories[d]
            demand = demands[demand_index] if demand_index >= 0 else history[min(start // n_sub, history.size - 1)]
            rhs.commands[d] = law_kernels.command(devices.law_kinds[d], devices.law_parameters[d], demand, measured,
                                                  memory[d])
        for k, index in enumerate(loop.direct_demands):
            rhs.inputs[1 + len(rhs.kinds) + k] = demands[index]
        stop = min(start + n_sub, n_steps)
        inside = record_steps[(record_steps >= start) & (record_steps < stop + (stop == n_steps))]
        z = _integrate(rhs, z, t0, stop * loop.step, inside * loop.step, rows, demands, rtol, atol, method)
    stacked = {key: np.array(value) for key, value in rows.items()}
    return response(loop, stacked["states"], stacked["inputs"], stacked["commands"], stacked["demands"],
                    *_unrecorded(loop, len(rows["states"])))


def _assemble(plant, excitation: GroundMotion, options: dict) -> LoopAssembly:
    """The engine's loop, refused where it has what the reference paths do not integrate."""
    loop = assemble(plant, excitation, **options)
    if any(device.driver is not None for device in loop.devices) or loop.record_device_states:
        raise InputError("the reference paths integrate no command driver and record no device states",
                         field="devices")
    return loop


def _unrecorded(loop: LoopAssembly, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """The drivers' outputs and devices' states the reference paths do not record (``_assemble``)."""
    return np.zeros((rows, len(loop.devices))), np.zeros((rows, 0))


def _integrate(rhs, z, t0, t1, record_times, rows, demands, rtol, atol, method):
    """Integrate from t0 to t1, appending the records at ``record_times``; returns the state at t1."""
    if t1 <= t0:
        samples = [z] * len(record_times)
    else:
        solution = solve_ivp(rhs, (t0, t1), z, method=method, rtol=rtol, atol=atol, dense_output=True)
        if not solution.success:
            raise SimulationError(f"solve_ivp failed at t = {t0:g} s: {solution.message}", field="reference")
        samples = [solution.sol(t) for t in record_times]
        z = solution.y[:, -1]
    for t, sample in zip(record_times, samples):
        rows["states"].append(sample[: rhs.ns])
        rows["inputs"].append(rhs.inputs_at(t, sample))
        rows["commands"].append(rhs.commands.copy())
        rows["demands"].append(demands.copy())
    return z


PLAIN_RK4_STEP = 5e-5  # s; h·rho <= 0.55 for the Table 7.2 damper up to 0.1 m/s at 2.25 V (RK4: 2.785)


@njit(cache=True)
def _plain_inputs(s, q, xg, u, attach_c, kinds, params, n_q, commands):
    """The plant inputs ``[ẍg, device forces, direct inputs]`` at plant state ``s`` and device states ``q``."""
    u[0] = xg
    motion = attach_c @ s
    for d in range(kinds.shape[0]):
        u[1 + d] = device_kernels.force(kinds[d], params[d], q[d * n_q:(d + 1) * n_q], motion[2 * d],
                                        motion[2 * d + 1], commands[d])
    return motion


@njit(cache=True)
def _plain_rates(s, q, xg, u, a, b, attach_c, kinds, params, n_q, commands):
    """The closed loop's state derivatives ``(ds, dq)`` with commands and direct inputs held."""
    motion = _plain_inputs(s, q, xg, u, attach_c, kinds, params, n_q, commands)
    dq = np.zeros_like(q)
    for d in range(kinds.shape[0]):
        rate = np.zeros(n_q)
        device_kernels.derivatives(kinds[d], params[d], q[d * n_q:(d + 1) * n_q], motion[2 * d], motion[2 * d + 1],
                                   commands[d], rate)
        dq[d * n_q:(d + 1) * n_q] = rate
    return a @ s + b @ u, dq


@njit(cache=True)
def _plain_rk4_loop(a, b, excitation, s0, attach_c, meas_c, meas_d, noise, ad, bd, cc, dc, kinds, params, q0,
                    law_kinds, law_parameters, law_demands, force_channels, direct_demands, histories, n_sub,
                    record_every, h):
    ns, n_dev, n_q = a.shape[0], kinds.shape[0], q0.shape[1]
    n_steps = excitation.shape[0] - 1
    rows = n_steps // record_every + 1
    states, inputs = np.zeros((rows, ns)), np.zeros((rows, b.shape[1]))
    commands_out, demands_out = np.zeros((rows, n_dev)), np.zeros((rows, cc.shape[0]))
    s, q, xc = s0.copy(), q0.copy().reshape(-1), np.zeros(ad.shape[0])
    u, commands, demands = np.zeros(b.shape[1]), np.zeros(n_dev), np.zeros(cc.shape[0])
    memory = np.zeros((n_dev, law_kernels.MEMORY_SIZE))
    for j in range(n_steps + 1):
        _plain_inputs(s, q, excitation[j], u, attach_c, kinds, params, n_q, commands)
        if j % n_sub == 0:
            y = meas_c @ s + meas_d @ u + noise[j // n_sub]
            demands = cc @ xc + dc @ y
            xc = ad @ xc + bd @ y
            for d in range(n_dev):
                measured = y[force_channels[d]] if force_channels[d] >= 0 else u[1 + d]
                sample = min(j // n_sub, histories.shape[1] - 1)
                demand = demands[law_demands[d]] if law_demands[d] >= 0 else histories[d, sample]
                commands[d] = law_kernels.command(law_kinds[d], law_parameters[d], demand, measured, memory[d])
            for k in range(direct_demands.shape[0]):
                u[1 + n_dev + k] = demands[direct_demands[k]]
        if j % record_every == 0:
            row = j // record_every
            states[row], inputs[row], commands_out[row], demands_out[row] = s, u, commands, demands
        if j == n_steps:
            break
        xg0, xg1 = excitation[j], excitation[j + 1]
        xg_mid = 0.5 * (xg0 + xg1)
        s1, q1 = _plain_rates(s, q, xg0, u, a, b, attach_c, kinds, params, n_q, commands)
        s2, q2 = _plain_rates(s + 0.5 * h * s1, q + 0.5 * h * q1, xg_mid, u, a, b, attach_c, kinds, params, n_q,
                              commands)
        s3, q3 = _plain_rates(s + 0.5 * h * s2, q + 0.5 * h * q2, xg_mid, u, a, b, attach_c, kinds, params, n_q,
                              commands)
        s4, q4 = _plain_rates(s + h * s3, q + h * q3, xg1, u, a, b, attach_c, kinds, params, n_q, commands)
        s = s + h / 6.0 * (s1 + 2.0 * s2 + 2.0 * s3 + s4)
        q = q + h / 6.0 * (q1 + 2.0 * q2 + 2.0 * q3 + q4)
    return states, inputs, commands_out, demands_out


def simulate_plain_rk4(plant, excitation: GroundMotion, *, step: float = PLAIN_RK4_STEP, **options) -> Response:
    """The closed loop of :func:`aseismic.simulation.simulate` by the obvious code: one fixed-step
    classical RK4 on the whole state (plant and device states) at ``step``, array expressions and
    a call per stage, the controller sampled as the engine samples it. The reference ``aseismic
    bench`` times the engine against (``reference/plain-rk4-clipped``); its ``step`` must be
    short enough for the devices' stiffness (the default is, for the Table 7.2 damper under El
    Centro), else the run diverges.

    Parameters
    ----------
    plant : control.StateSpace
        As :func:`~aseismic.simulation.simulate`.
    excitation : GroundMotion
        The ground acceleration (m/s²).
    step : float
        The RK4 step (s); it must divide the controller's period and the output period.
    **options
        :func:`~aseismic.simulation.simulate`'s other keywords (``devices``, ``controller``,
        ``sensor_noise``, ``seed``, ``output_rate``, ``duration``, ...).

    Returns
    -------
    Response
        As :func:`~aseismic.simulation.simulate`.

    Raises
    ------
    InputError
        As :func:`~aseismic.simulation.simulate` for the same arguments.
    SimulationError
        On ``step`` where the run diverged (a step too long for the devices' stiffness).

    Examples
    --------
    The Table 7.2 damper at 2.25 V under the first floor of the seed's three-story model:

    >>> from aseismic.dissertation.chapter_7_8.dampers import DAMPERS
    >>> from aseismic.excitation import el_centro
    >>> from aseismic.semiactive import ConstantVoltage
    >>> from aseismic.simulation import PlacedDevice
    >>> from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    >>> plant = three_story_mr_benchmark().state_space({"f": 1})
    >>> damper = PlacedDevice(DAMPERS["table-7.2"].with_offset_removed(), "f", "d1", "d1_dot", ConstantVoltage(2.25))
    >>> response = simulate_plain_rk4(plant, el_centro().time_compressed(5), devices=[damper], duration=2.0)
    >>> round(response.peaks(["x3"])["x3"] * 100, 3)  # cm
    0.257
    """
    loop = _assemble(plant, excitation, dict(options, step=step))
    c, d = loop.controller, loop.device_arrays
    recorded = _plain_rk4_loop(loop.a, loop.b, loop.excitation, loop.initial_state, loop.attach_c, loop.meas_c,
                               loop.meas_d, loop.noise, c.a, c.b, c.c, c.d, d.kinds, d.parameters, d.initial_states,
                               d.law_kinds, d.law_parameters, d.law_demands, d.force_channels, loop.direct_demands,
                               d.histories, c.steps_per_sample, loop.record_every, loop.step)
    bad = np.flatnonzero(~np.all(np.isfinite(recorded[0]) & (np.abs(recorded[0]) <= DIVERGENCE_LIMIT), axis=1))
    if bad.size:
        raise diverged("the plant states", bad[0] * loop.record_every * loop.step, "step",
                       f"the fixed step {loop.step:g} s is too long for the devices' stiffness; try a shorter one")
    return response(loop, *recorded, *_unrecorded(loop, recorded[0].shape[0]))
