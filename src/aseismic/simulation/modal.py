"""The exact response of a linear structure to a ground motion, mode by mode.

Not a time-stepping loop of its own: the state equation ``ẋ = A x + B ẍg`` is diagonalized
(``A = V Λ V⁻¹``, complex modes, so any damping matrix is exact, classical or not), and each modal
coordinate ``z_i`` is a first-order recursion that is exact for a ground acceleration varying
linearly between its samples (first-order hold)::

    z_i[k+1] = e^{λ_i h} z_i[k] + β_i (γ0_i ẍg[k] + γ1_i ẍg[k+1])
    γ1 = (e^{λh} − 1 − λh) / (λ² h),   γ0 = (e^{λh} − 1) / λ − γ1

run as a digital filter (``scipy.signal.lfilter``). A structure of a few hundred DOFs costs a few
milliseconds per record, at the record's own step, with no sub-steps and no truncation.
"""

from __future__ import annotations

import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic.errors import InputError, SimulationError
from aseismic.signals import GROUND_ACCELERATION, indices
from aseismic.simulation.response import Response

__all__ = ["modal_response"]

DIAGONALIZATION_TOLERANCE = 1e-8
"""Largest relative error ``‖V Λ V⁻¹ − A‖ / ‖A‖`` accepted: beyond it the modes are nearly
defective (repeated eigenvalues with too little damping to separate them) and the modal
recursion would not be exact."""


def modal_response(system, excitation, outputs=None) -> Response:
    """The exact response of a linear ``StateSpace`` (a structure) to a ground motion.

    Parameters
    ----------
    system : control.StateSpace
        A continuous linear system with the input ``xg_dd`` (m/s²), e.g.
        ``LinearStructure.state_space()``; its other inputs are held at zero.
    excitation : aseismic.excitation.GroundMotion
        The ground acceleration (m/s²), taken as linear between its samples.
    outputs : sequence of str, optional
        The outputs to compute (default: all).

    Returns
    -------
    Response
        The outputs at the record's samples, from rest (channels named as the outputs).

    Raises
    ------
    InputError
        A system without ``xg_dd``, a discrete system, an unknown output.
    SimulationError
        A state matrix too close to defective to diagonalize (see ``DIAGONALIZATION_TOLERANCE``).

    Examples
    --------
    A 1 Hz oscillator under a constant 1 m/s² settles at ``x = −1/ω²``:

    >>> import control as ct
    >>> from aseismic.excitation import GroundMotion
    >>> w = 2 * np.pi
    >>> oscillator = ct.ss([[0, 1], [-w**2, -2 * 0.5 * w]], [[0], [-1]], [[1, 0]], [[0]],
    ...                    inputs=["xg_dd"], outputs=["x"])
    >>> r = modal_response(oscillator, GroundMotion("step", 0.01, np.ones(1000)))
    >>> round(float(r["x"][-1]) * w**2, 6)
    -1.0
    """
    from scipy.signal import lfilter

    if getattr(system, "dt", 0) not in (0, None):
        raise InputError("must be a continuous-time system", field="system")
    ground = indices([GROUND_ACCELERATION], system.input_labels, "system")[0]
    names = list(outputs) if outputs is not None else list(system.output_labels)
    rows = indices(names, system.output_labels, "outputs")
    a, b = np.asarray(system.A), np.asarray(system.B)[:, ground]
    c, d = np.asarray(system.C)[rows], np.asarray(system.D)[rows, ground]
    eigenvalues, vectors, inverse = _diagonalized(a)
    drive = inverse @ b
    h, record = excitation.dt, np.asarray(excitation.acceleration, dtype=float)
    decay = np.exp(eigenvalues * h)
    gamma1, gamma0 = _hold_weights(eigenvalues, decay, h)
    projected = c @ vectors
    values = np.zeros((len(rows), record.size))
    for mode, lam in enumerate(decay):
        current, previous = drive[mode] * gamma1[mode], drive[mode] * gamma0[mode]
        # from rest at the first sample: z[0] = 0 whatever the record's first value (lfilter's own
        # start would take the record as stepping up from zero one sample before)
        coordinate, _ = lfilter([current, previous], [1.0, -lam], record, zi=[-current * record[0]])
        values += np.real(np.outer(projected[:, mode], coordinate))
    values += np.outer(d, record)
    return Response(h * np.arange(record.size), dict(zip(names, values)), provenance={"method": "modal, exact"})


def _diagonalized(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, eigenvectors ``V`` and ``V⁻¹`` of ``a``, on one BLAS thread (on 2 busy cores
    OpenBLAS's threads made a 400-state eig 30× slower), checked to reproduce ``a``."""
    with single_threaded_blas():
        eigenvalues, vectors = np.linalg.eig(a)
        inverse = np.linalg.inv(vectors)
        scale = max(np.linalg.norm(a), 1e-300)
        error = np.linalg.norm(vectors @ np.diag(eigenvalues) @ inverse - a) / scale
    if not np.isfinite(error) or error > DIAGONALIZATION_TOLERANCE:
        raise SimulationError(f"its state matrix is nearly defective (diagonalization error {error:.1e}); "
                              "add damping or reduce the model", field="system")
    return eigenvalues, vectors, inverse


def _hold_weights(eigenvalues: np.ndarray, decay: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """γ1 and γ0 of the first-order hold; a zero eigenvalue (a rigid-body mode) takes the limits
    h/2 and h/2, and small |λh| the series, where the closed form cancels."""
    lh = eigenvalues * h
    small = np.abs(lh) < 1e-4
    safe = np.where(small, 1.0, eigenvalues)
    gamma1 = np.where(small, h * (0.5 + lh / 6 + lh**2 / 24), (decay - 1 - lh) / (safe**2 * h))
    integral = np.where(small, h * (1 + lh / 2 + lh**2 / 6), (decay - 1) / safe)
    return gamma1, integral - gamma1
