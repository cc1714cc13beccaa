"""H2/LQG controllers from measured accelerations (seed eqs. 8.8–8.13).

The plant is a named ``StateSpace``. The regulator minimizes
``J = E[(C_w z)' Q (C_w z) + r f_c²]`` where ``C_w`` holds the state rows of the weighted outputs
(eq. 8.8 weights ``Cz``, not the feedthrough of the force). The ground acceleration is white
process noise of intensity ``noise_ratio`` (γ) relative to unit, independent measurement noise on
every measured channel (eq. 8.13). The estimator is driven by the measurements and by the
measured control force, so the controller has inputs ``[measurements..., control_input]``
(eq. 8.9 with B̂ = [L, B − LD]) and one output, the desired force ``fc = −K ẑ``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np
from scipy.linalg import solve_continuous_are

from aseismic._validate import positive
from aseismic.errors import DesignError, InputError

DESIRED_FORCE = "fc"


@dataclass(frozen=True)
class LQGDesign:
    """A designed controller with its gains, for inspection."""

    controller: ct.StateSpace
    state_gain: np.ndarray  # K of eq. 8.10
    estimator_gain: np.ndarray  # L of eq. 8.12
    weights: dict
    r: float
    noise_ratio: float
    regulator_poles: np.ndarray  # eigenvalues of A − BK
    estimator_poles: np.ndarray  # eigenvalues of A − LC
    regulator_riccati: np.ndarray  # P of eq. 8.11
    estimator_riccati: np.ndarray  # S of eq. 8.13


def _signal_indices(names, available, field: str) -> list[int]:
    if isinstance(names, str):
        names = [names]
    missing = [name for name in names if name not in available]
    if missing:
        raise InputError(f"unknown signal(s) {missing}; the plant has {list(available)}", field=field)
    return [list(available).index(name) for name in names]


def _riccati(a, b, q, r, what: str) -> np.ndarray:
    """Stabilizing solution of A'X + XA − XBR⁻¹B'X + Q = 0.

    scipy's solver balances the Hamiltonian; python-control's ``lqr`` (slycot) leaves relative
    residuals up to 1e-3 on this package's plants (stiffnesses of 1e6 next to masses of 1e2).
    """
    try:
        solution = solve_continuous_are(a, b, q, r)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise DesignError(f"the {what} Riccati equation has no stabilizing solution ({exc}); "
                          f"is the plant {'stabilizable' if what == 'regulator' else 'detectable'}?",
                          field=what) from None
    if not np.all(np.isfinite(solution)):
        raise DesignError(f"the {what} Riccati solution is not finite", field=what)
    return solution


def lqg_controller(plant: ct.StateSpace, *, measurements: list[str], control_input: str,
                   disturbance_input: str, weights: dict[str, float], r: float,
                   noise_ratio: float) -> LQGDesign:
    """Design the H2/LQG controller of eqs. 8.8–8.13.

    ``weights`` maps plant output names to diagonal entries of Q, ``r`` weights the control force,
    ``noise_ratio`` is γ = S_ẍgẍg / S_vv.
    """
    if not isinstance(plant, ct.StateSpace):
        raise InputError("must be a control.StateSpace", field="plant")
    outputs, inputs = plant.output_labels, plant.input_labels
    measured = _signal_indices(measurements, outputs, "measurements")
    (control,) = _signal_indices(control_input, inputs, "control_input")
    (disturbance,) = _signal_indices(disturbance_input, inputs, "disturbance_input")
    if not weights:
        raise InputError("needs at least one weighted output", field="weights")
    weighted = _signal_indices(list(weights), outputs, "weights")
    q = np.diag([positive(value, f"weights.{name}") for name, value in weights.items()])
    r = positive(r, "r")
    noise_ratio = positive(noise_ratio, "noise_ratio")

    a = np.asarray(plant.A)
    b = np.asarray(plant.B)[:, [control]]
    e = np.asarray(plant.B)[:, [disturbance]]
    c = np.asarray(plant.C)[measured]
    d = np.asarray(plant.D)[measured][:, [control]]
    c_w = np.asarray(plant.C)[weighted]

    p = _riccati(a, b, c_w.T @ q @ c_w, np.array([[r]]), "regulator")
    state_gain = b.T @ p / r  # eq. 8.10
    s = _riccati(a.T, c.T, noise_ratio * e @ e.T, np.eye(len(measured)), "estimator")
    estimator_gain = (c @ s).T  # eq. 8.12
    regulator_poles = np.linalg.eigvals(a - b @ state_gain)
    estimator_poles = np.linalg.eigvals(a - estimator_gain @ c)
    if np.any(regulator_poles.real >= 0) or np.any(estimator_poles.real >= 0):
        raise DesignError("the Riccati solution does not stabilize the plant", field="plant")
    b_hat = np.hstack([estimator_gain, b - estimator_gain @ d])  # eq. 8.9
    controller = ct.ss(a - estimator_gain @ c, b_hat, -state_gain, np.zeros((1, len(measured) + 1)),
                       inputs=[outputs[i] for i in measured] + [inputs[control]],
                       outputs=[DESIRED_FORCE], name="lqg")
    return LQGDesign(controller, state_gain, estimator_gain, dict(weights), r, noise_ratio,
                     regulator_poles, estimator_poles, p, s)
