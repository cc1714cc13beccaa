"""The exact response of a linear structure to a ground motion, mode by mode.

Not a time-stepping loop of its own: the state equation ``ẋ = A x + B ẍg`` is diagonalized
(``A = V Λ V⁻¹``, complex modes, so any damping matrix is exact, classical or not), and each modal
coordinate ``z_i`` is a first-order recursion that is exact for a ground acceleration varying
linearly between its samples (first-order hold)::

    z_i[k+1] = e^{λ_i h} z_i[k] + β_i (γ0_i ẍg[k] + γ1_i ẍg[k+1])
    γ1 = (e^{λh} − 1 − λh) / (λ² h),   γ0 = (e^{λh} − 1) / λ − γ1

run as one compiled recursion over every mode, one of each conjugate pair. A structure with
classical damping (its ``Q = M⁻¹C`` commuting with ``P = M⁻¹K``) takes its modes from ``P`` alone
(an eighth of the work of the whole state matrix's); any other from the whole state matrix. At the
record's own step, with no sub-steps and no truncation.
"""

from __future__ import annotations

import numpy as np
from numba import njit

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
    if getattr(system, "dt", 0) not in (0, None):
        raise InputError("must be a continuous-time system", field="system")
    ground = indices([GROUND_ACCELERATION], system.input_labels, "system")[0]
    names = list(outputs) if outputs is not None else list(system.output_labels)
    rows = indices(names, system.output_labels, "outputs")
    a, b = np.asarray(system.A), np.asarray(system.B)[:, ground]
    c, d = np.asarray(system.C)[rows], np.asarray(system.D)[rows, ground]
    eigenvalues, drive, projected, weights = _second_order_modes(a, b, c) or _modes(a, b, c)
    h, record = excitation.dt, np.asarray(excitation.acceleration, dtype=float)
    decay = np.exp(eigenvalues * h)
    gamma1, gamma0 = _hold_weights(eigenvalues, decay, h)
    values = _superposed(decay, drive * gamma1, drive * gamma0, np.ascontiguousarray(projected * weights), record).T
    values += np.outer(d, record)
    return Response(h * np.arange(record.size), dict(zip(names, values)), provenance={"method": "modal, exact"})


@njit(cache=True, nogil=True)
def _superposed(decay, current, previous, projected, record):
    """``Σ_i Re(projected[:, i] z_i[k])`` at every sample k (rows), each modal coordinate from rest
    at the first sample, ``z_i[k+1] = decay_i z_i[k] + current_i ẍg[k+1] + previous_i ẍg[k]``."""
    values = np.zeros((record.shape[0], projected.shape[0]))
    for mode in range(decay.shape[0]):
        lam, now, before, value = decay[mode], current[mode], previous[mode], 0j
        for k in range(1, record.shape[0]):
            value = lam * value + now * record[k] + before * record[k - 1]
            for i in range(projected.shape[0]):
                values[k, i] += (projected[i, mode] * value).real
    return values


def _one_of_each_pair(eigenvalues: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The modes to propagate and their weights: a complex mode of a real system stands for its
    conjugate too (the input is real, so their coordinates are conjugates: twice the real part),
    a real mode for itself."""
    keep = eigenvalues.imag >= 0.0
    return keep, np.where(eigenvalues[keep].imag > 0.0, 2.0, 1.0)


def _modes(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple:
    """Eigenvalues, ``V⁻¹ b``, ``C V`` and weights of the modes of any state matrix (complex
    modes of the whole ``a``), one of each conjugate pair."""
    eigenvalues, vectors, inverse = _diagonalized(a)
    keep, weights = _one_of_each_pair(eigenvalues)
    return eigenvalues[keep], (inverse @ b)[keep], (c @ vectors)[:, keep], weights


def _second_order_modes(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple | None:
    """``_modes`` of a structure's ``ẋ = [[0, I], [−P, −Q]] x + B u`` with classical damping
    (``P = M⁻¹K`` and ``Q = M⁻¹C`` commute, so share the real modes ``P Φ = Φ Ω²``) from the
    eigenvectors of ``P`` alone, an eighth of the work of the whole ``a``'s; None for any other
    system (the general path then takes it).

    Mode i with ``Ψ = Φ⁻¹`` and ``c_i = (Ψ Q Φ)_ii`` has the roots ``λ² + c_i λ + ω_i² = 0`` and
    the state vectors ``[φ_i; λ φ_i]``; for root ``λ_k`` (the other ``λ_o``), the coordinate's
    drive is ``(ψ_i b_v − λ_o ψ_i b_q) / (λ_k − λ_o)`` and its outputs ``C_q φ_i + λ_k C_v φ_i``.
    """
    n = a.shape[0] // 2
    if 2 * n != a.shape[0] or n == 0 or np.any(a[:n, :n]) or not np.array_equal(a[:n, n:], np.eye(n)):
        return None
    stiffness, damping = -a[n:, :n], -a[n:, n:]
    with single_threaded_blas():
        found = _real_modes(stiffness)
        if found is None:
            return None
        squares, shapes, inverse = found
        modal_damping = inverse @ damping @ shapes
    rates = np.diag(modal_damping).copy()
    coupling = np.linalg.norm(modal_damping - np.diag(rates)) / max(np.linalg.norm(damping), 1e-300)
    if not coupling <= DIAGONALIZATION_TOLERANCE:
        return None  # non-classical damping (Q does not commute with P): complex modes of the whole system
    root = np.sqrt(rates.astype(complex) ** 2 - 4.0 * squares)
    first, second = 0.5 * (-rates + root), 0.5 * (-rates - root)
    if np.any(np.abs(first - second) <= 1e-6 * np.maximum(np.abs(first), np.abs(second))):
        return None  # a critically damped (or undamped rigid-body) mode: defective
    up, velocity = inverse @ b[:n], inverse @ b[n:]
    at_q, at_v = c[:, :n] @ shapes, c[:, n:] @ shapes
    eigenvalues = np.concatenate([first, second])
    others = np.concatenate([second, first])
    drive = (np.concatenate([velocity, velocity]) - others * np.concatenate([up, up])) / (eigenvalues - others)
    projected = np.hstack([at_q, at_q]) + eigenvalues * np.hstack([at_v, at_v])
    keep, weights = _one_of_each_pair(eigenvalues)
    return eigenvalues[keep], drive[keep], projected[:, keep], weights


def _real_modes(stiffness: np.ndarray) -> tuple | None:
    """``Ω²``, ``Φ`` and ``Φ⁻¹`` of ``P = M⁻¹K``, checked to reproduce it, or None where its modes
    are not real. A diagonal (lumped) mass, the usual FE export, makes ``D P D⁻¹`` symmetric for
    ``D = M^½``, whose ratios ``m_j / m_0 = P_0j / P_j0`` the first row and column give: then the
    symmetric eigensolver (``Φ = D⁻¹U``, ``Φ⁻¹ = UᵀD``, a third of the general one's time); else
    the general one."""
    scale = max(np.linalg.norm(stiffness), 1e-300)
    for solve in (_symmetrized_modes, _general_real_modes):
        found = solve(stiffness)
        if found is not None:
            squares, shapes, inverse = found
            if np.linalg.norm((shapes * squares) @ inverse - stiffness) <= DIAGONALIZATION_TOLERANCE * scale:
                return found
    return None


def _symmetrized_modes(stiffness: np.ndarray) -> tuple | None:
    row, column = stiffness[0, 1:], stiffness[1:, 0]
    if not (np.all(row * column > 0.0) and stiffness[0, 0] != 0.0):
        return None  # no mass ratio from the first row and column (or not a lumped mass)
    root_mass = np.sqrt(np.concatenate([[1.0], row / column]))
    symmetric = root_mass[:, None] * stiffness / root_mass[None, :]
    squares, orthonormal = np.linalg.eigh(0.5 * (symmetric + symmetric.T))
    return squares, orthonormal / root_mass[:, None], orthonormal.T * root_mass[None, :]


def _general_real_modes(stiffness: np.ndarray) -> tuple | None:
    squares, shapes = np.linalg.eig(stiffness)
    if np.iscomplexobj(squares):
        return None
    return squares, shapes, np.linalg.inv(shapes)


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
