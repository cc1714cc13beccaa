"""The structure identification of a semi-active system on an MR damper rig, and its check against
the rig's own transfer functions.

The configuration is the bracing rig's: the ground column with the
damper detached (f = 0), the force column with a hydraulic actuator in the damper's place, the
table held, the force ring in series; both through :func:`~aseismic.lab.experiment.identification_records`
with ``force_column`` and :func:`~aseismic.lab.experiment.identify_records`. The rig's truth for
the check is what the measurements estimate: the floors' response to the *measured* table
acceleration with the damper detached, and the bare frame's response to a force on floor 1 with
the table held, both in the sensors' volts.
"""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError
from aseismic.identify.linear import LinearIdentification
from aseismic.identify.realize import frequency_response
from aseismic.lab.damper_rig import DamperRig
from aseismic.lab.experiment import IdentificationPlan, identification_records, identify_records
from aseismic.linear_systems import matrices, resolvent_response
from aseismic.signals import GROUND_ACCELERATION, indices

__all__ = ["identify_structure", "structure_errors", "structure_responses"]


def identify_structure(rig: DamperRig, plan: IdentificationPlan) -> LinearIdentification:
    """The identification tests of ``plan`` (which must have ``force_column``) on ``rig``'s frame
    and the model fitted to them."""
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    if not isinstance(plan, IdentificationPlan) or not plan.force_column:
        raise InputError("must be an IdentificationPlan with force_column=True", field="identification")
    return identify_records(identification_records(rig.rig, plan), plan)


def structure_responses(rig: DamperRig, outputs, frequency_hz) -> dict[str, np.ndarray]:
    """The rig's true responses (volts per volt, outputs × lines) of ``outputs`` to the measured
    table acceleration (damper detached) and to the measured force (table held), by input."""
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    names = list(outputs)
    unknown = [name for name in names if name not in rig.rig.sensors]
    if unknown:
        raise InputError(f"are not measured ({sorted(rig.rig.sensors)}): {unknown}", field="outputs")
    frequency = _validate.finite_array(frequency_hz, "frequency_hz", ndim=1)
    frame = rig.rig
    gains = np.array([frame.sensors[name].gain for name in names])[:, None]
    ground = frame.frequency_response([GROUND_ACCELERATION, *names], "drive", frequency, attached=False)
    held = frame.plant(attached=False, table_locked=True, floor_force=True)
    rows = indices(names, held.output_labels, "outputs")
    a, b, c, d = matrices(held)
    force = resolvent_response(a, b[:, -1], c[rows], d[rows, -1], 2j * np.pi * frequency)
    return {GROUND_ACCELERATION: ground[1:] / ground[0] * gains / frame.sensors[GROUND_ACCELERATION].gain,
            "f": force * gains / frame.sensors["f"].gain}


def structure_errors(found: LinearIdentification, rig: DamperRig, band, threshold: float = 0.9) -> dict:
    """Per input and output: the largest magnitude (dB) and phase (°) differences between the
    reduced model and the rig's true responses over ``band`` (Hz), on the lines where the measured
    coherence exceeds ``threshold``, with the line of each and how many lines."""
    low, high = (_validate.finite_number(v, "band") for v in band)
    errors = {}
    for name, measured in found.measured.items():
        data = measured.select(band=(low, high))
        truth = structure_responses(rig, data.outputs, data.frequency)[name]
        ratio = frequency_response(found.reduced[list(data.outputs), :], name, data.frequency) / truth
        errors[name] = {output: _worst(ratio[i], data.frequency, data.coherence[i] > threshold)
                        for i, output in enumerate(data.outputs)}
    return errors


def _worst(ratio: np.ndarray, frequency: np.ndarray, lines: np.ndarray) -> dict:
    magnitude, phase = np.abs(20 * np.log10(np.abs(ratio[lines]))), np.abs(np.angle(ratio[lines], deg=True))
    if not lines.any():
        return {"max_magnitude_db": 0.0, "max_phase_deg": 0.0, "at_hz": None, "lines": 0}
    return {"max_magnitude_db": float(magnitude.max()), "max_phase_deg": float(phase.max()),
            "at_hz": float(frequency[lines][np.argmax(magnitude)]), "lines": int(lines.sum())}
