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
from aseismic.errors import DesignError, InputError, InputTypeError
from aseismic.linear_systems import matrices
from aseismic.signals import indices


def _check_system(system, field_name: str) -> ct.StateSpace:
    if not isinstance(system, ct.StateSpace):
        raise InputTypeError(f"must be a control.StateSpace, got {type(system).__name__}", field=field_name)
    return system


def close_loop(plant: ct.StateSpace, controller: ct.StateSpace) -> ct.StateSpace:
    """The plant under ``controller``, connected by signal names.

    Each controller input is the plant output of the same name; each controller output drives the
    plant input of the same name. The closed loop keeps the plant's other inputs and all its
    outputs, and adds the controller's outputs (the commands) as outputs. States: the plant's,
    then the controller's. (Written out rather than through ``control.interconnect``, which gives
    the same system, because authority tuning closes thousands of loops.)

    With ``y`` the measured plant outputs and ``e`` the plant's other inputs, the command is
    ``u = (I − D_k D_yu)⁻¹ (C_k x_k + D_k (C_y x + D_ye e))``, substituted into both systems.

    Parameters
    ----------
    plant : control.StateSpace
        The plant, with named inputs and outputs.
    controller : control.StateSpace
        The controller: its inputs are plant outputs, its outputs plant inputs, by name.

    Returns
    -------
    control.StateSpace
        The closed loop, named ``"plant+controller"``: inputs the plant's uncommanded inputs, outputs
        the plant's outputs and then the commands.

    Raises
    ------
    InputError
        On ``plant`` or ``controller`` when not a ``StateSpace``; on ``controller inputs`` or
        ``controller outputs`` when a name is not a plant output or input.

    Examples
    --------
    >>> import control as ct, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> damper = ct.ss([], [], [], [[2.0]], inputs=["d1_dot"], outputs=["f"], name="damper")  # f = 2 ḋ1 (N)
    >>> loop = asc.close_loop(plant, damper)
    >>> loop.input_labels, asc.modal_properties(loop).damping_ratio.round(3).tolist()
    (['xg_dd'], [0.12])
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
    """The largest real part of the poles (the eigenvalues of A), ``max Re λ`` (1/s).

    Parameters
    ----------
    system : control.StateSpace
        The system.

    Returns
    -------
    float
        ``max Re λ``; ``-inf`` for a system without states.

    Raises
    ------
    InputError
        On ``system`` when it is not a ``StateSpace``.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # ζ = 0.02, ω = 10 rad/s
    >>> round(asc.max_real_pole(plant), 6)
    -0.2
    """
    a = matrices(_check_system(system, "system"))[0]
    return float(np.linalg.eigvals(a).real.max()) if a.size else -np.inf


def is_stable(system: ct.StateSpace) -> bool:
    """Every pole strictly in the left half plane: ``max Re λ < 0``.

    Parameters
    ----------
    system : control.StateSpace
        The system.

    Returns
    -------
    bool
        Whether the system is asymptotically stable (a system without states is).

    Raises
    ------
    InputError
        On ``system`` when it is not a ``StateSpace``.

    Examples
    --------
    >>> import control as ct, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> damper = ct.ss([], [], [], [[2.0]], inputs=["d1_dot"], outputs=["f"], name="damper")  # f = 2 ḋ1 (N)
    >>> pushing = ct.ss([], [], [], [[-40.0]], inputs=["d1_dot"], outputs=["f"], name="pushing")  # negative damping
    >>> asc.is_stable(asc.close_loop(plant, damper)), asc.is_stable(asc.close_loop(plant, pushing))
    (True, False)
    """
    return max_real_pole(system) < 0


def covariance(system: ct.StateSpace, disturbance: str, spectral_density: float) -> np.ndarray:
    """The stationary state covariance X under white noise: ``A X + X Aᵀ + 2π S0 b bᵀ = 0``.

    ``b`` is the column of ``disturbance``, ``S0`` its two-sided spectral density per rad/s (the
    module's convention). A is balanced first: these plants mix stiffnesses of 1e7 with
    displacements of 1e-4.

    Parameters
    ----------
    system : control.StateSpace
        A stable system.
    disturbance : str
        The input the white noise drives.
    spectral_density : float
        S0, positive, in (input unit)²·s/rad.

    Returns
    -------
    numpy.ndarray, shape (states, states)
        X, in the states' units squared.

    Raises
    ------
    InputError
        On ``system`` when it is not a ``StateSpace``, on ``disturbance`` when it is not an input,
        on ``spectral_density`` when it is not positive.
    DesignError
        On ``system`` when it is unstable (no stationary covariance).

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # ζ = 0.02, ω = 10 rad/s
    >>> x = asc.covariance(plant, "xg_dd", 1e-4)
    >>> bool(np.isclose(x[0, 0], np.pi * 1e-4 / (2 * 0.02 * 10.0**3)))  # σx² = π S0 / (2 ζ ω³)
    True
    """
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
    """The stationary rms of ``outputs`` under white noise on ``disturbance``: ``σ_i = √(c_i X c_iᵀ)``,
    X from :func:`covariance`.

    Parameters
    ----------
    system : control.StateSpace
        A stable system.
    disturbance : str
        The input the white noise drives.
    spectral_density : float
        S0, the two-sided spectral density per rad/s, positive, in (input unit)²·s/rad.
    outputs : sequence of str, optional
        The outputs (default: all).

    Returns
    -------
    dict of str to float
        Each output's rms, in its unit.

    Raises
    ------
    InputError
        On ``outputs`` or ``disturbance`` when a name is not the system's, or when an output feeds
        straight through from the disturbance (infinite variance); as :func:`covariance`.
    DesignError
        On ``system`` when it is unstable.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()
    >>> {k: round(v, 6) for k, v in asc.rms_response(plant, disturbance="xg_dd", spectral_density=1e-4,
    ...                                                outputs=["x1"]).items()}  # m
    {'x1': 0.002802}
    """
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
    """The loop gain ``H_loop(jω) = K(jω) P_yu(jω)`` (eq. 2.47) on a frequency grid, as
    :func:`loop_gain` computes it.

    Parameters
    ----------
    frequency_hz : numpy.ndarray
        The frequencies (Hz).
    response : numpy.ndarray of complex
        H_loop at each frequency (dimensionless).

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> gain = asc.LoopGain(np.array([1.0, 10.0, 100.0]), np.array([2.0, 0.5, 0.1]))
    >>> gain.magnitude_db.round(1).tolist(), gain.last_frequency_above(-5.0), gain.rolls_off(20.0)
    ([6.0, -6.0, -20.0], 1.0, True)
    """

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
    """The loop gain broken at the plant's command input (Fig. 2.8): from the command through the
    plant to the measurements and through the controller back to its command output,
    ``H_loop(jω) = Σ_j K_j(jω) P_(y_j u)(jω)``; one command.

    Parameters
    ----------
    plant : control.StateSpace
        The plant, with named inputs and outputs.
    controller : control.StateSpace
        One command output (a plant input), inputs plant outputs, by name.
    frequency_hz : array_like of float
        The frequencies (Hz), positive.

    Returns
    -------
    LoopGain
        H_loop on ``frequency_hz``.

    Raises
    ------
    InputError
        On ``plant`` or ``controller`` when not a ``StateSpace`` or when the controller has more
        than one output; on ``controller inputs``/``controller outputs`` for names the plant lacks;
        on ``frequency_hz`` when not finite and positive.

    Examples
    --------
    >>> import control as ct, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> damper = ct.ss([], [], [], [[2.0]], inputs=["d1_dot"], outputs=["f"], name="damper")  # f = 2 ḋ1 (N)
    >>> asc.loop_gain(plant, damper, [1.0, 10.0]).magnitude_db.round(2).tolist()
    [-13.66, -29.72]
    """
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
