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
from aseismic.errors import InputError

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


def _state_rows(plant: ct.StateSpace, weights: dict[str, float], control_input: str) -> dict:
    """Each weighted output as the combination √q (y − D_yu u): its state part only."""
    outputs, inputs = list(plant.output_labels), list(plant.input_labels)
    if not weights:
        raise InputError("needs at least one weighted output", field="weights")
    unknown = [name for name in weights if name not in outputs]
    if unknown:
        raise InputError(f"unknown signal(s) {unknown}; the plant has {outputs}", field="weights")
    if control_input not in inputs:
        raise InputError(f"unknown signal(s) {[control_input]}; the plant has {inputs}", field="control_input")
    column = inputs.index(control_input)
    regulated = {}
    for name, value in weights.items():
        scale = math.sqrt(positive(value, f"weights.{name}"))
        feedthrough = float(np.asarray(plant.D)[outputs.index(name), column])
        regulated[name] = {name: scale, control_input: -scale * feedthrough}
    return regulated


def lqg_controller(plant: ct.StateSpace, *, measurements: list[str], control_input: str,
                   disturbance_input: str, weights: dict[str, float], r: float,
                   noise_ratio: float) -> LQGDesign:
    """Design the H2/LQG controller of eqs. 8.8–8.13.

    ``weights`` maps plant output names to diagonal entries of Q, ``r`` weights the control force,
    ``noise_ratio`` is γ = S_ẍgẍg / S_vv.
    """
    if not isinstance(plant, ct.StateSpace):
        raise InputError("must be a control.StateSpace", field="plant")
    if isinstance(measurements, str):
        measurements = [measurements]
    problem = H2Problem(plant, control=control_input, disturbance=disturbance_input, measurements=list(measurements),
                        regulated=_state_rows(plant, weights, control_input), control_weight=positive(r, "r"),
                        relative_weight=math.sqrt(positive(noise_ratio, "noise_ratio")))
    design = h2_design(problem)
    controller = design.observer(DESIRED_FORCE, name="lqg")
    return LQGDesign(controller, design.state_gain, design.estimator_gain, dict(weights), r, noise_ratio,
                     design.regulator_poles, design.estimator_poles, design.regulator_riccati,
                     design.estimator_riccati)
