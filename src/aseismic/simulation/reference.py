"""The slow, obvious path through the same closed loop: ``scipy.integrate.solve_ivp`` between
controller samples. Tests compare the compiled engine with it.

Same semantics as :func:`aseismic.simulation.simulate`: the excitation linear between samples, the
controller sampled with zero-order hold, commands held between samples. Only the integration
differs: an adaptive, error-controlled solver on the whole state (plant and device states)
instead of exact plant propagation with predictor–corrector coupling.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from aseismic.devices import _kernels as device_kernels
from aseismic.errors import SimulationError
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
    loop = assemble(plant, excitation, **options)
    rhs = _Plant(loop, excitation)
    controller, devices = loop.controller, loop.device_arrays
    n_sub = controller.steps_per_sample
    z = np.concatenate([np.zeros(rhs.ns)] + [devices.initial_states[d, :size] for d, size in enumerate(rhs.sizes)])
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
            demand = demands[demand_index] if demand_index >= 0 else 0.0
            rhs.commands[d] = law_kernels.command(devices.law_kinds[d], devices.law_parameters[d], demand, measured,
                                                  memory[d])
        for k, index in enumerate(loop.direct_demands):
            rhs.inputs[1 + len(rhs.kinds) + k] = demands[index]
        stop = min(start + n_sub, n_steps)
        inside = record_steps[(record_steps >= start) & (record_steps < stop + (stop == n_steps))]
        z = _integrate(rhs, z, t0, stop * loop.step, inside * loop.step, rows, demands, rtol, atol, method)
    stacked = {key: np.array(value) for key, value in rows.items()}
    return response(loop, stacked["states"], stacked["inputs"], stacked["commands"], stacked["demands"])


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
