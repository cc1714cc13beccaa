"""H2/LQG controllers from measured accelerations (seed eqs. 8.8–8.13), as a case of ``h2_design``.

The regulator minimizes ``J = E[(C_w x)' Q (C_w x) + r f_c²]`` where ``C_w`` holds the state rows of
the weighted outputs (eq. 8.8 weights ``Cz``, not the feedthrough of the force: each regulated
output is the weighted output minus its force term). The ground acceleration is white process
noise of intensity ``noise_ratio`` (γ) relative to unit, independent measurement noise on every
measured channel (eq. 8.13): the relative weight is k = √γ. The estimator is driven by the
measurements and by the measured control force, so the controller has inputs
``[measurements..., control_input]`` (eq. 8.9 with B̂ = [L, B − LD]) and one output, the desired
force ``fc = −K ẑ``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from aseismic._validate import positive
from aseismic.design.h2 import H2Problem, h2_design
from aseismic.errors import InputError, InputTypeError
from aseismic.signals import DESIRED_FORCE, indices


@dataclass(frozen=True)
class LQGDesign:
    """A controller designed by :func:`lqg_controller`, with its gains, for inspection.

    Parameters
    ----------
    controller : control.StateSpace
        From ``[measurements…, control]`` to ``fc`` (the desired force, N), named ``"lqg"``.
    state_gain : numpy.ndarray
        K of eq. 8.10.
    estimator_gain : numpy.ndarray
        L of eq. 8.12.
    weights : dict of str to float
        The output weights (diagonal of Q) designed with.
    control_weight : float
        r of eq. 8.8.
    noise_ratio : float
        γ, the ground acceleration's intensity relative to each measurement noise's.
    regulator_poles, estimator_poles : numpy.ndarray
        The eigenvalues of A − B K and of A − L C (rad/s).
    regulator_riccati, estimator_riccati : numpy.ndarray
        P of eq. 8.11 and S of eq. 8.13.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})
    >>> design = asc.lqg_controller(plant, measurements=["a1"], control="f", disturbance="xg_dd",
    ...                             weights={"x1": 1e4}, control_weight=1e-4, noise_ratio=50.0)
    >>> design.state_gain.shape, bool((design.regulator_poles.real < 0).all())
    ((1, 2), True)
    """

    controller: ct.StateSpace
    state_gain: np.ndarray  # K of eq. 8.10
    estimator_gain: np.ndarray  # L of eq. 8.12
    weights: dict
    control_weight: float  # r of eq. 8.8
    noise_ratio: float
    regulator_poles: np.ndarray  # eigenvalues of A − BK
    estimator_poles: np.ndarray  # eigenvalues of A − LC
    regulator_riccati: np.ndarray  # P of eq. 8.11
    estimator_riccati: np.ndarray  # S of eq. 8.13


def _state_rows(plant: ct.StateSpace, weights: dict[str, float], controls: list[str]) -> dict:
    """Each weighted output as the combination √q (y − Σ_j D_yu_j u_j): its state part only."""
    if not weights:
        raise InputError("needs at least one weighted output", field="weights")
    rows = indices(list(weights), plant.output_labels, "weights")
    columns = indices(controls, plant.input_labels, "control")
    regulated = {}
    for (name, value), row in zip(weights.items(), rows):
        scale = math.sqrt(positive(value, f"weights.{name}"))
        regulated[name] = {name: scale, **{control: -scale * float(np.asarray(plant.D)[row, column])
                                           for control, column in zip(controls, columns)}}
    return regulated


def demand_names(controls: list[str]) -> list[str]:
    """The controller's outputs: ``fc`` for one control input, ``fc_<input>`` for each of several.

    >>> demand_names(["f"]), demand_names(["f1", "f2"])
    (['fc'], ['fc_f1', 'fc_f2'])
    """
    return [DESIRED_FORCE] if len(controls) == 1 else [f"{DESIRED_FORCE}_{control}" for control in controls]


def lqg_controller(plant: ct.StateSpace, *, measurements: list[str], control: str | list[str], disturbance: str,
                   weights: dict[str, float], control_weight: float, noise_ratio: float) -> LQGDesign:
    """Design the H2/LQG controller of eqs. 8.8–8.13.

    ``control``, ``disturbance`` and ``measurements`` name plant signals as in :class:`H2Problem`;
    ``control`` is one input or a list of them (several devices; the controller then has one
    desired-force output ``fc_<input>`` per input, :func:`demand_names`, and the control weight r
    weights each alike);
    ``weights`` maps plant output names to diagonal entries of Q, ``control_weight`` is r (it
    weights the control force), ``noise_ratio`` is γ = S_ẍgẍg / S_vv. The regulator minimizes
    ``J = E[(C_w x)ᵀ Q (C_w x) + r f_c²]`` (eq. 8.8), the weighted outputs without their force
    feedthrough; the estimator sees white ground acceleration of relative weight ``k = √γ``.

    Parameters
    ----------
    plant : control.StateSpace
        The structural plant, with named inputs and outputs.
    measurements : list of str
        The measured plant outputs (one name is taken as a list of one).
    control : str
        The force input of the plant (N).
    disturbance : str
        The ground-acceleration input of the plant (m/s²).
    weights : dict of str to float
        Plant output → its weight in Q, positive (in 1/(output unit)²).
    control_weight : float
        r, positive (1/N²).
    noise_ratio : float
        γ, positive.

    Returns
    -------
    LQGDesign
        The controller, from ``[measurements…, control]`` (the estimator is driven by the measured
        force, eq. 8.9) to ``fc = −K x̂``, with its gains and poles.

    Raises
    ------
    InputError
        On ``plant`` when not a ``StateSpace``; on ``weights``, ``weights.<name>``, ``control``,
        ``control_weight``, ``noise_ratio`` or a name of :class:`H2Problem` when unusable.
    DesignError
        As :func:`h2_design`, when the Riccati equations have no stabilizing solution.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> design = asc.lqg_controller(plant, measurements=["a1"], control="f", disturbance="xg_dd",
    ...                             weights={"x1": 1e4}, control_weight=1e-4, noise_ratio=50.0)
    >>> design.controller.input_labels, design.controller.output_labels
    (['a1', 'f'], ['fc'])
    """
    if not isinstance(plant, ct.StateSpace):
        raise InputTypeError("must be a control.StateSpace", field="plant")
    if isinstance(measurements, str):
        measurements = [measurements]
    controls = [control] if isinstance(control, str) else list(control)
    if not controls:
        raise InputError("must name at least one control input", field="control")
    problem = H2Problem(plant, control=controls if len(controls) > 1 else controls[0], disturbance=disturbance,
                        measurements=list(measurements), regulated=_state_rows(plant, weights, controls),
                        control_weight=positive(control_weight, "control_weight"),
                        relative_weight=math.sqrt(positive(noise_ratio, "noise_ratio")))
    design = h2_design(problem)
    controller = design.observer(demand_names(controls), name="lqg")
    return LQGDesign(controller, design.state_gain, design.estimator_gain, dict(weights), control_weight,
                     noise_ratio, design.regulator_poles, design.estimator_poles, design.regulator_riccati,
                     design.estimator_riccati)
