"""Relative displacements from an identified model that measures only absolute accelerations.

The seed's chapter 5 designs A and B weight the floors' displacements relative to the ground,
which no identified output contains (its outputs are x_a and ẍa1–ẍa3). The physics gives them: an
absolute floor acceleration is the ground's acceleration plus the floor's relative acceleration,
and the model's states carry only the second (the ground passes through the feedthrough). The
relative displacement is the output whose second derivative is that state part,
``y = C A⁻² x`` (with ``ẍ = A x + B w``, ``d²/dt² (C A⁻² x) = C x + C A⁻¹ B w + C A⁻² B ẇ``: the
terms in w and ẇ, which a physical displacement cannot have, vanish for the rig and are dropped
for the model).
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.signals import index

__all__ = ["relative_displacements"]


def relative_displacements(model: ct.StateSpace, accelerations: Mapping[str, tuple[str, float]]) -> ct.StateSpace:
    """``model`` with one more output per entry of ``accelerations`` (new name → (an absolute
    acceleration output of ``model``, its SI value per model unit)): the relative displacement (m)
    ``C A⁻² x / scale`` of that floor."""
    a = np.asarray(model.A, float)
    if np.linalg.matrix_rank(a) < a.shape[0]:
        raise InputError("must have no pole at 0 (A must be invertible)", field="model")
    outputs = list(model.output_labels)
    rows = []
    for name, (source, per_unit) in accelerations.items():
        row = index(source, outputs, f"accelerations.{name}")
        if name in outputs:
            raise InputError("already an output of the model", field=f"accelerations.{name}")
        scale = _validate.positive(per_unit, f"accelerations.{name}.scale")
        rows.append(scale * np.linalg.solve(a.T @ a.T, np.asarray(model.C, float)[row]))
    c = np.vstack([np.asarray(model.C, float), *rows])
    d = np.vstack([np.asarray(model.D, float), np.zeros((len(rows), model.ninputs))])
    return ct.ss(model.A, model.B, c, d, inputs=list(model.input_labels), outputs=outputs + list(accelerations),
                 states=list(model.state_labels), name=model.name)
