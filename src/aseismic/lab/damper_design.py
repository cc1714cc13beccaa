"""Clipped-optimal designs for an MR damper rig on its identified structure.

:func:`design_model` turns the identified model (volts, inputs ``xg_dd`` and the force ring's
``f``, outputs ``x_p``, ``a1..a3``) into a design model in SI: inputs the ground
acceleration and the damper force ``f`` (positive opposing floor 1, so the ring's force, which
pushes floor 1, is −f), outputs ``x_d`` (= x_p, the LVDT), ``a1..a3``, and two the identified
outputs imply: the damper's velocity ``v_d`` (ẋ_d = C A x, the displacement row having no
feedthrough) and the floors' displacements relative to the ground ``x2``, ``x3`` (C A⁻² x of the
relative accelerations ẍa − ẍg, for a design that weights a displacement).
:func:`integrated_response` closes it with the identified device. :func:`clipped_optimal` designs
the H2/LQG controller on it (measurements ẍa1–3 and x_d, the measured
force fed to the estimator): its output is the desired force ``fc``.
"""

from __future__ import annotations

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.design import lqg_controller
from aseismic.devices.models import DamperModel
from aseismic.digital.controller import DigitalController
from aseismic.errors import InputError, InputTypeError
from aseismic.excitation import GroundMotion
from aseismic.identify.displacements import relative_displacements
from aseismic.identify.linear import LinearIdentification
from aseismic.lab.damper_rig import STEP, DamperRig
from aseismic.semiactive import ClippedOptimal, CommandLaw
from aseismic.signals import FORCE, GROUND_ACCELERATION, indices
from aseismic.simulation.engine import PlacedDevice, simulate
from aseismic.simulation.response import Response

__all__ = ["MEASUREMENTS", "clipped_optimal", "design_model", "integrated_response"]

MEASUREMENTS = ("a1", "a2", "a3", "x_d")
"""The feedback of chapter 9 besides the measured force (L2531)."""


def design_model(found: LinearIdentification, rig: DamperRig) -> ct.StateSpace:
    """The identified structure of ``found`` (from ``rig``'s records) as the SI design model of the
    module docstring."""
    if not isinstance(found, LinearIdentification):
        raise InputTypeError(f"must be a LinearIdentification, got {type(found).__name__}", field="identification")
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    model = found.reduced
    inputs, outputs = list(model.input_labels), list(model.output_labels)
    if sorted(inputs) != sorted([GROUND_ACCELERATION, FORCE]) or not {"x_p", "a1", "a2", "a3"} <= set(outputs):
        raise InputError(f"must map xg_dd and f to x_p, a1..a3 (has {inputs} -> {outputs})", field="identification")
    sensors = rig.rig.sensors
    columns = indices([GROUND_ACCELERATION, FORCE], inputs, "identification")
    into = np.array([sensors[GROUND_ACCELERATION].gain, -sensors[FORCE].gain])  # the ring's force is -f
    rows = indices(["x_p", "a1", "a2", "a3"], outputs, "identification")
    out = np.array([1.0 / sensors[name].gain for name in ("x_p", "a1", "a2", "a3")])[:, None]
    a = np.asarray(model.A, float)
    b = np.asarray(model.B, float)[:, columns] * into
    c = np.asarray(model.C, float)[rows] * out
    d = np.asarray(model.D, float)[np.ix_(rows, columns)] * into * out
    c = np.vstack([c, c[0] @ a])  # v_d
    d = np.vstack([d, np.zeros((1, 2))])
    model = ct.ss(a, b, c, d, inputs=[GROUND_ACCELERATION, FORCE], outputs=["x_d", "a1", "a2", "a3", "v_d"],
                  name="chapter-9-design-model")
    return relative_displacements(model, {"x2": ("a2", 1.0), "x3": ("a3", 1.0)})


def integrated_response(model: ct.StateSpace, device: DamperModel, control: DigitalController, table_acceleration,
                        fs: float, v_max: float, law: CommandLaw | None = None) -> Response:
    """The integrated model (seed Fig. 9.9): the design ``model`` with the identified ``device``
    between the ground and floor 1 under ``control``'s design and ``law`` (clipped-optimal at
    ``v_max`` by default), driven by a measured ``table_acceleration`` (m/s², at ``fs`` Hz), from
    rest; the closed-loop engine (:func:`aseismic.simulation.simulate`) at 10 kHz, histories at ``fs``.
    A continuous design is sampled by zero-order hold at the controller's rate, as the design
    side always sampled it (the rig's DSP runs ``control`` as given, Tustin's by default)."""
    if not isinstance(control, DigitalController):
        raise InputTypeError(f"must be a DigitalController, got {type(control).__name__}", field="control")
    if control.continuous is not None:
        control = DigitalController(control.continuous, fs=control.fs, method="zoh")
    rate = _validate.positive(fs, "fs")
    motion = GroundMotion("table", 1.0 / rate, _validate.finite_array(table_acceleration, "table_acceleration",
                                                                     ndim=1, min_size=2))
    law = law or ClippedOptimal(_validate.positive(v_max, "v_max"))
    return simulate(model, motion, devices=[PlacedDevice(device, FORCE, "x_d", "v_d", law)],
                    controller=control, step=STEP, output_rate=rate)


def clipped_optimal(model: ct.StateSpace, weights: dict[str, float], control_weight: float,
                    noise_ratio: float = 50.0) -> ct.StateSpace:
    """The H2/LQG controller of eqs. 8.8–8.13 on ``model`` (:func:`design_model`): ``weights`` on
    its outputs, r = ``control_weight`` (SI), γ = ``noise_ratio``; inputs ẍa1–3, x_d and the
    measured force ``f``, output ``fc`` (N)."""
    if not isinstance(model, ct.StateSpace):
        raise InputTypeError(f"must be a control.StateSpace, got {type(model).__name__}", field="model")
    _validate.positive(control_weight, "control_weight")
    return lqg_controller(model, measurements=list(MEASUREMENTS), control=FORCE, disturbance=GROUND_ACCELERATION,
                          weights=dict(weights), control_weight=control_weight, noise_ratio=noise_ratio).controller
