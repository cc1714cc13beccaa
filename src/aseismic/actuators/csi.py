"""Control–structure interaction: an actuator attached to a mechanism, in the seed's three models.

* **Model 1** — full dynamics and CSI: the force is a state, ``ḟ`` from eq. 3.7 with the servo loop
  closed, driven by the mechanism's stroke and stroke rate (eqs. 3.26, 3.36, 3.46).
* **Model 2** — incompressible fluid, ``ḟ = 0``: the force is the algebraic law of eq. 3.28, the
  hydraulic stiffness and damping stay (eqs. 3.29–3.30, 3.39–3.40, 3.49–3.50).
* **Model 3** — ``G_fu`` taken constant, ``f = K0 u`` with K0 the DC gain of Model 1's ``G_fu``
  (eqs. 3.31–3.32, 3.41–3.42, 3.51–3.52).

Every model is a named ``StateSpace`` with inputs ``xg_dd`` (m/s²) and ``u`` (command: V, or m for a
:class:`~aseismic.actuators.hydraulic.ClosedLoopActuator`), and the
mechanism's outputs plus the actuator force ``f`` (N). In Models 2 and 3 the command reaches the
force, and so the accelerations, directly: their ``D`` is not zero.
"""

from __future__ import annotations

import control as ct
import numpy as np

from aseismic.actuators.hydraulic import ClosedLoopActuator, ForceLaw, HydraulicActuator
from aseismic.actuators.mechanism import Mechanism
from aseismic.errors import InputTypeError
from aseismic.linear_systems import matrices
from aseismic.signals import COMMAND, FORCE, indices
from aseismic.signals import GROUND_ACCELERATION as GROUND_INPUT

MODELS = (1, 2, 3)
Actuator = HydraulicActuator | ClosedLoopActuator


def _parts(mechanism: Mechanism):
    if not isinstance(mechanism, Mechanism):
        raise InputTypeError(f"must be a Mechanism, got {type(mechanism).__name__}", field="mechanism")
    system = mechanism.state_space()
    a, b, c, d = matrices(system)
    rows = system.output_labels
    stroke, rate = c[indices([mechanism.stroke, mechanism.stroke_rate], rows, "mechanism")]
    return system, a, b[:, [0]], b[:, [1]], c, d[:, [0]], d[:, [1]], stroke, rate


def _law_row(law: ForceLaw, stroke: np.ndarray, rate: np.ndarray) -> np.ndarray:
    return law.displacement * stroke + law.velocity * rate


def _named(system: ct.StateSpace, a, b, c, d, model: int, states) -> ct.StateSpace:
    return ct.ss(a, b, c, d, inputs=[GROUND_INPUT, COMMAND], outputs=system.output_labels + [FORCE],
                 states=states, name=f"{system.name}-model-{model}")


def model_1(mechanism: Mechanism, actuator: Actuator) -> ct.StateSpace:
    """Full actuator dynamics and CSI; states: the mechanism's, then the actuator's
    (:meth:`~aseismic.actuators.hydraulic.HydraulicActuator.close_around`: the force ``f``, and the
    spool and differentiator states where the actuator has them)."""
    system, a, b_g, b_f, c, d_g, d_f, stroke, rate = _parts(mechanism)
    a1, command, added = _check(actuator).close_around(a, b_f[:, 0], stroke, rate)
    n, size = a.shape[0], a1.shape[0]
    force = np.eye(size)[n + added.index(FORCE)]
    b1 = np.column_stack([np.r_[b_g[:, 0], np.zeros(size - n)], command])
    c1 = np.vstack([np.hstack([c, np.zeros((c.shape[0], size - n))]) + d_f @ force[None, :], force])
    d1 = np.vstack([np.hstack([d_g, np.zeros_like(d_g)]), [0.0, 0.0]])
    return _named(system, a1, b1, c1, d1, 1, system.state_labels + added)


def model_2(mechanism: Mechanism, actuator: Actuator) -> ct.StateSpace:
    """Incompressible fluid: ``f = d_u u + d_x x + d_v ẋ`` (eq. 3.28) substituted into the mechanism."""
    system, a, b_g, b_f, c, d_g, d_f, stroke, rate = _parts(mechanism)
    law = _check(actuator).incompressible_force()
    row = _law_row(law, stroke, rate)[None, :]
    a2 = a + b_f @ row
    b2 = np.hstack([b_g, b_f * law.command])
    c2 = np.vstack([c + d_f @ row, row])
    d2 = np.vstack([np.hstack([d_g, d_f * law.command]), [[0.0, law.command]]])
    return _named(system, a2, b2, c2, d2, 2, system.state_labels)


def model_3(mechanism: Mechanism, actuator: Actuator, force_gain: float | None = None) -> ct.StateSpace:
    """Constant ``G_fu``: ``f = K0 u``, K0 = ``force_gain`` or else Model 1's DC gain from u to f."""
    system, a, b_g, b_f, c, d_g, d_f, _, _ = _parts(mechanism)
    k0 = dc_force_gain(model_1(mechanism, actuator)) if force_gain is None else float(force_gain)
    b3 = np.hstack([b_g, b_f * k0])
    c3 = np.vstack([c, np.zeros((1, a.shape[0]))])
    d3 = np.vstack([np.hstack([d_g, d_f * k0]), [[0.0, k0]]])
    return _named(system, a, b3, c3, d3, 3, system.state_labels)


def csi_models(mechanism: Mechanism, actuator: Actuator) -> dict[int, ct.StateSpace]:
    """Models 1, 2 and 3 of one configuration, by number (the module says what each keeps).

    Parameters
    ----------
    mechanism : Mechanism
        The structure the actuator pushes, with its stroke and stroke-rate outputs.
    actuator : HydraulicActuator or ClosedLoopActuator
        The actuator.

    Returns
    -------
    dict of int to control.StateSpace
        ``{1: model_1, 2: model_2, 3: model_3}``, each with inputs ``xg_dd`` (m/s²) and ``u`` (V, or
        m for a ClosedLoopActuator) and the mechanism's outputs plus ``f`` (N).

    Raises
    ------
    InputError
        On ``mechanism`` or ``actuator`` when of the wrong kind.

    Examples
    --------
    >>> import aseismic as asc
    >>> mechanism = asc.active_bracing(asc.ShearBuilding([1.0], [0.4], [100.0]))  # kg, N·s/m, N/m
    >>> actuator = asc.ClosedLoopActuator(stiffness=1e3, time_constant=0.01, damping=10.0)  # N/m, s, N·s/m
    >>> {number: model.nstates for number, model in asc.csi_models(mechanism, actuator).items()}
    {1: 3, 2: 2, 3: 2}
    """
    return {1: model_1(mechanism, actuator), 2: model_2(mechanism, actuator), 3: model_3(mechanism, actuator)}


def dc_force_gain(model: ct.StateSpace) -> float:
    """K0: the static gain ``G_fu(0)`` from the command ``u`` to the force ``f`` (N/V, or N/m for a
    command in m).

    Parameters
    ----------
    model : control.StateSpace
        A system with input ``u`` and output ``f`` (one of :func:`csi_models`).

    Returns
    -------
    float
        K0, the real part of the DC gain.

    Examples
    --------
    >>> import aseismic as asc
    >>> mechanism = asc.active_bracing(asc.ShearBuilding([1.0], [0.4], [100.0]))
    >>> actuator = asc.ClosedLoopActuator(stiffness=1e3, time_constant=0.01, damping=10.0)
    >>> round(asc.dc_force_gain(asc.csi_models(mechanism, actuator)[1]), 3)  # k_a k / (k_a + k)
    90.909
    """
    return float(np.real(model[FORCE, COMMAND].dcgain()))


def _check(actuator) -> Actuator:
    if not isinstance(actuator, Actuator):
        raise InputTypeError(f"must be a HydraulicActuator or ClosedLoopActuator, got {type(actuator).__name__}",
                         field="actuator")
    return actuator
