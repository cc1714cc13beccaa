"""Closed-loop analysis: interconnection by name, stability, rms by Lyapunov, loop gain (modes: ``linear_systems``).

White-noise convention (the seed's): a disturbance of *two-sided* spectral density ``S0`` per
rad/s, ``E[d(t) d(t+τ)] = 2π S0 δ(τ)``, so ``σ² = ∫_{−∞}^{∞} |H(jω)|² S0 dω``; for a single-degree-
of-freedom oscillator ``σ_x² = π S0 / (2 ζ ω³)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control as ct
import numpy as np
from scipy.linalg import matrix_balance, solve_continuous_lyapunov

from aseismic._validate import finite_array, positive
from aseismic.errors import DesignError, InputError
from aseismic.linear_systems import matrices
from aseismic.signals import indices


def _check_system(system, field_name: str) -> ct.StateSpace:
    if not isinstance(system, ct.StateSpace):
        raise InputError(f"must be a control.StateSpace, got {type(system).__name__}", field=field_name)
    return system


def close_loop(plant: ct.StateSpace, controller: ct.StateSpace) -> ct.StateSpace:
    """The plant under ``controller``, connected by signal names.

    Each controller input is the plant output of the same name; each controller output drives the
    plant input of the same name. The closed loop keeps the plant's other inputs and all its
    outputs, and adds the controller's outputs (the commands) as outputs. States: the plant's,
    then the controller's. (Written out rather than through ``control.interconnect``, which gives
    the same system, because authority tuning closes thousands of loops.)
    """
    plant, controller = _check_system(plant, "plant"), _check_system(controller, "controller")
    inputs, outputs = list(plant.input_labels), list(plant.output_labels)
    measured = indices(controller.input_labels, outputs, "controller inputs")
    commanded = indices(controller.output_labels, inputs, "controller outputs")
    external = [i for i in range(len(inputs)) if i not in commanded]
    a, b, c, d = matrices(plant)
    a_k, b_k, c_k, d_k = matrices(controller)
    c_y, d_ye, d_yu = c[measured], d[measured][:, external], d[measured][:, commanded]
    # u = C_k x_k + D_k (C_y x + D_ye e + D_yu u), solved for u
    loop = np.linalg.inv(np.eye(len(commanded)) - d_k @ d_yu)
    u_x, u_xk, u_e = loop @ d_k @ c_y, loop @ c_k, loop @ d_k @ d_ye
    b_u, d_u = b[:, commanded], d[:, commanded]
    y_x, y_xk, y_e = c_y + d_yu @ u_x, d_yu @ u_xk, d_ye + d_yu @ u_e
    a_cl = np.block([[a + b_u @ u_x, b_u @ u_xk], [b_k @ y_x, a_k + b_k @ y_xk]])
    b_cl = np.vstack([b[:, external] + b_u @ u_e, b_k @ y_e])
    c_cl = np.vstack([np.hstack([c + d_u @ u_x, d_u @ u_xk]), np.hstack([u_x, u_xk])])
    d_cl = np.vstack([d[:, external] + d_u @ u_e, u_e])
    states = list(plant.state_labels) + [f"{controller.name}.{s}" for s in controller.state_labels]
    return ct.ss(a_cl, b_cl, c_cl, d_cl, inputs=[inputs[i] for i in external],
                 outputs=outputs + list(controller.output_labels), states=states,
                 name=f"{plant.name}+{controller.name}")


def max_real_pole(system: ct.StateSpace) -> float:
    a = _matrices(_check_system(system, "system"))[0]
    return float(np.linalg.eigvals(a).real.max()) if a.size else -np.inf


def is_stable(system: ct.StateSpace) -> bool:
    """Every pole strictly in the left half plane."""
    return max_real_pole(system) < 0


def covariance(system: ct.StateSpace, disturbance: str, spectral_density: float) -> np.ndarray:
    """Stationary state covariance X: A X + X A' + 2π S0 b b' = 0 (A balanced first: these plants
    mix stiffnesses of 1e7 with displacements of 1e-4)."""
    system = _check_system(system, "system")
    s0 = positive(spectral_density, "spectral_density")
    (column,) = indices([disturbance], list(system.input_labels), "disturbance")
    if not is_stable(system):
        raise DesignError(f"is unstable (largest pole real part {max_real_pole(system):.4g}): no stationary rms",
                          field="system")
    a, b = matrices(system)[:2]
    _, (scale, _) = matrix_balance(a, permute=False, separate=True)
    a_b = a * scale[None, :] / scale[:, None]
    b_b = b[:, [column]] / scale[:, None]
    x_b = solve_continuous_lyapunov(a_b, -2 * np.pi * s0 * (b_b @ b_b.T))
    return scale[:, None] * x_b * scale[None, :]


def rms_response(system: ct.StateSpace, *, disturbance: str, spectral_density: float,
                 outputs: Sequence[str] | None = None) -> dict[str, float]:
    """rms of ``outputs`` (default all) for white ``disturbance`` of two-sided density ``S0``."""
    system = _check_system(system, "system")
    names = list(system.output_labels) if outputs is None else list(outputs)
    rows = indices(names, list(system.output_labels), "outputs")
    (column,) = indices([disturbance], list(system.input_labels), "disturbance")
    _, _, c, d = matrices(system)
    direct = [names[i] for i, row in enumerate(rows) if d[row, column] != 0]
    if direct:
        raise InputError(f"output(s) {direct} respond directly to the white disturbance: infinite variance",
                         field="outputs")
    x = covariance(system, disturbance, spectral_density)
    variances = np.einsum("ij,jk,ik->i", c[rows], x, c[rows])
    return {name: float(np.sqrt(max(v, 0.0))) for name, v in zip(names, variances)}


@dataclass(frozen=True)
class LoopGain:
    """The loop gain H_loop = K P_yu (eq. 2.47) on a frequency grid."""

    frequency_hz: np.ndarray
    response: np.ndarray

    @property
    def magnitude_db(self) -> np.ndarray:
        return 20 * np.log10(np.abs(self.response))

    def last_frequency_above(self, limit_db: float = -5.0) -> float | None:
        """The highest grid frequency at which the loop gain reaches ``limit_db`` (None: never)."""
        above = np.flatnonzero(self.magnitude_db >= limit_db)
        return float(self.frequency_hz[above[-1]]) if above.size else None

    def rolls_off(self, above_hz: float, limit_db: float = -5.0) -> bool:
        """The seed's acceptance criterion: below ``limit_db`` at every frequency above ``above_hz``."""
        band = self.frequency_hz > positive(above_hz, "above_hz")
        if not band.any():
            raise InputError("is above the frequency grid", field="above_hz")
        return bool(np.all(self.magnitude_db[band] < limit_db))


def loop_gain(plant: ct.StateSpace, controller: ct.StateSpace, frequency_hz) -> LoopGain:
    """The loop broken at the plant's command input (Fig. 2.8): from the command through the plant
    to the measurements and through the controller back to its command output; one command."""
    plant, controller = _check_system(plant, "plant"), _check_system(controller, "controller")
    if controller.noutputs != 1:
        raise InputError(f"needs one command output, got {controller.noutputs}", field="controller")
    frequency_hz = finite_array(frequency_hz, "frequency_hz", ndim=1)
    if np.any(frequency_hz <= 0):
        raise InputError("must be positive", field="frequency_hz")
    measured = indices(controller.input_labels, list(plant.output_labels), "controller inputs")
    (command,) = indices(controller.output_labels, list(plant.input_labels), "controller outputs")
    omega = 2 * np.pi * frequency_hz
    p_yu = np.asarray(plant.frequency_response(omega, squeeze=False).complex)[measured, command, :]
    k = np.asarray(controller.frequency_response(omega, squeeze=False).complex)[0, :, :]
    return LoopGain(frequency_hz, np.einsum("jw,jw->w", k, p_yu))
