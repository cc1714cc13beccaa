"""A test's simulation half: the identified model "revised" to the frequencies the
structure had during the control tests, run in closed loop with each design's digital controller
under the ground acceleration the tests measured.

- :func:`measured_frequencies`: the structure's frequencies from new data, a ground-column
  identification test on the rig as it is now (the fitted modes nearest the old ones);
- :func:`revised_model`: ``A_rev = V Λ_new V⁻¹``, the model's eigenvectors with the eigenvalues of
  the modes nearest the old frequencies scaled to the new ones (damping ratios kept);
- :func:`model_test`: the model (in its sensors' volts) under a ground acceleration record, with a
  controller sampled at its rate and held (zero-order hold; the DSP's latency left out), the
  outputs in SI.
"""

from __future__ import annotations

import control as ct
import numpy as np
import scipy.linalg

from aseismic import _validate
from aseismic.digital import DigitalController, DiscretePlant, run_closed_loop
from aseismic.errors import InputError
from aseismic.identify.linear import identify_linear
from aseismic.identify.realize import modal_properties
from aseismic.lab.experiment import IdentificationPlan
from aseismic.lab.records import identification_test
from aseismic.linear_systems import matrices
from aseismic.measure.transfer import estimate_transfer
from aseismic.signals import GROUND_ACCELERATION, indices

__all__ = ["measured_frequencies", "model_test", "revised_model"]


def measured_frequencies(rig, plan: IdentificationPlan, near_hz, extra: int = 0, band=None) -> list[float]:
    """The frequencies (Hz) of ``rig``'s modes nearest each of ``near_hz``, from a ground-column
    identification test with ``plan``'s settings fitted over ``band`` (default the plan's fit band)
    with 2 × (their number + ``extra``) poles."""
    near = _validate.finite_array(near_hz, "near_hz", ndim=1, min_size=1)
    count = near.size + _validate.integer_in(extra, 0, 10, "extra")
    record = identification_test(rig, GROUND_ACCELERATION, rms=plan.ground_rms, band=plan.band,
                                 duration=plan.duration, fs=plan.fs, seed=plan.seed + 7)
    outputs = [name for name in record.channels if name != GROUND_ACCELERATION]
    measured = estimate_transfer(record, outputs, averages=plan.averages)
    found = identify_linear({GROUND_ACCELERATION: measured}, {GROUND_ACCELERATION: 2 * count}, 2 * count,
                            band=plan.fit_band if band is None else band)
    frequencies, _ = modal_properties(found.reduced)
    frequencies = np.asarray(frequencies, float)
    return [float(frequencies[np.argmin(np.abs(frequencies - target))]) for target in near]


def revised_model(model: ct.StateSpace, old_hz, new_hz) -> ct.StateSpace:
    """``model`` with the eigenvalue pair nearest each of ``old_hz`` scaled by new/old."""
    old = _validate.finite_array(old_hz, "old_hz", ndim=1, min_size=1)
    new = _validate.finite_array(new_hz, "new_hz", ndim=1, min_size=1)
    if old.size != new.size:
        raise InputError(f"must hold {old.size} values like old_hz, got {new.size}", field="new_hz")
    values, vectors = scipy.linalg.eig(np.asarray(model.A, float))
    moved = values.copy()
    for before, after in zip(old, new):
        pair = np.argsort(np.abs(np.abs(values) / (2 * np.pi) - before))[:2]
        if not np.allclose(values[pair[0]], np.conj(values[pair[1]])):
            raise InputError(f"no complex pair of the model near {before:g} Hz", field="old_hz")
        moved[pair] = values[pair] * (after / before)
    a = np.real_if_close(vectors @ np.diag(moved) @ np.linalg.inv(vectors), tol=1e6)
    if np.iscomplexobj(a):
        raise InputError("the revised system matrix is not real", field="new_hz")
    return ct.ss(a, model.B, model.C, model.D, inputs=list(model.input_labels), outputs=list(model.output_labels),
                 states=list(model.state_labels), name=f"{model.name} (revised)")


def model_test(model: ct.StateSpace, ground: np.ndarray, fs: float, to_si: dict,
               controller: DigitalController | None = None) -> dict[str, np.ndarray]:
    """``model`` under the ground input ``ground`` (the model's units, sampled at ``fs``) with
    ``controller`` (its inputs: model outputs; at ``fs``) or u = 0; each output times ``to_si``'s
    factor (1 where absent), and ``u``. Raises SimulationError if the closed loop diverges."""
    rate = _validate.positive(fs, "fs")
    values = _validate.finite_array(ground, "ground", ndim=1, min_size=2)
    if controller is not None and abs(controller.fs - rate) > 1e-9 * rate:
        raise InputError(f"runs at {controller.fs:g} Hz, the test at {rate:g} Hz", field="controller")
    inputs, outputs = list(model.input_labels), list(model.output_labels)
    discrete = ct.c2d(ct.ss(*matrices(model)), 1.0 / rate, method="zoh")
    a, b, c, d = matrices(discrete)
    g, k = indices([GROUND_ACCELERATION, "u"], inputs, "model")
    rows = [] if controller is None else indices(controller.inputs, outputs, "controller")
    # the command acts at its own sample (no hold from the previous one: bh, dyh, doh are zero)
    sampled = DiscretePlant(a=a, bw=b[:, [g]], bh=np.zeros((a.shape[0], 1)), bu=b[:, [k]], cy=c[rows],
                            dyw=d[rows][:, [g]], dyh=np.zeros((len(rows), 1)), co=c, dow=d[:, [g]],
                            doh=np.zeros((c.shape[0], 1)), dou=d[:, [k]])
    run = run_closed_loop(controller, sampled, values[:, None])
    found = {name: run.outputs[:, i] * to_si.get(name, 1.0) for i, name in enumerate(outputs)}
    return {**found, "u": run.commands[:, 0]}
