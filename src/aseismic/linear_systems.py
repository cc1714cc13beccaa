"""Modal properties and resolvent frequency response of linear state-space models.

One definition of each, low enough for ``structures``, ``measure``, ``identify`` and ``design`` to
use (it needs numpy only; a system is anything with arrays ``A, B, C, D``, e.g. a
``control.StateSpace``):

- :func:`modal_properties`: natural frequencies ``|λ| / 2π`` (Hz) and damping ratios ``−Re λ / |λ|``
  of the complex pole pairs, by ascending frequency, as :class:`Modes` (a named tuple, so
  ``frequencies, damping = modal_properties(system)`` also works);
- :func:`resolvent`: ``(sI − A)⁻¹ B`` at complex frequencies ``s``, by one batched solve per chunk
  of frequencies;
- :func:`resolvent_response`: ``C (sI − A)⁻¹ b + d`` of one input column at ``s``;
- :func:`matrices`: a system's ``A, B, C, D`` as float arrays (the one place they are unpacked).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.linalg

from aseismic.errors import InputError

__all__ = ["Modes", "matrices", "modal_properties", "resolvent", "resolvent_response"]

CHUNK = 16384
"""Frequencies per batched solve: bounds the memory of the (frequencies, n, n) stack."""


def matrices(system) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C, D)`` of a state-space system as float arrays (views where the system's already are).

    >>> import control as ct
    >>> a, b, c, d = matrices(ct.ss([[-1.0]], [[1.0]], [[2.0]], [[0.0]]))
    >>> a.dtype.name, float(c[0, 0])
    ('float64', 2.0)
    """
    return tuple(np.asarray(m, dtype=float) for m in (system.A, system.B, system.C, system.D))


class Modes(NamedTuple):
    """Oscillatory modes (complex pole pairs), by ascending natural frequency.

    Parameters
    ----------
    frequency_hz : numpy.ndarray
        The natural frequencies ``|λ| / 2π`` (Hz).
    damping_ratio : numpy.ndarray
        The damping ratios ``−Re λ / |λ|``.

    Examples
    --------
    >>> frequencies, damping = Modes([1.5], [0.02])
    >>> frequencies, damping
    ([1.5], [0.02])
    """

    frequency_hz: np.ndarray
    damping_ratio: np.ndarray


def modal_properties(system_or_poles) -> Modes:
    """Natural frequencies ``|λ| / 2π`` (Hz) and damping ratios ``−Re λ / |λ|`` of the complex pole
    pairs of a system (the eigenvalues of its ``A``) or of given poles, by ascending frequency.

    A pole counts as one of a pair when its imaginary part exceeds ``1e-9 max(|λ|, 1)``: the upper
    member of each pair is kept, and real poles (also those rounding leaves with a tiny imaginary
    part) are left out.

    Parameters
    ----------
    system_or_poles : control.StateSpace or array_like of complex
        A system (anything with an array ``A``), or its poles λ (rad/s), one-dimensional.

    Returns
    -------
    Modes
        ``(frequency_hz, damping_ratio)``, one entry per pole pair.

    Raises
    ------
    InputError
        On ``system`` when ``system_or_poles`` is neither a system nor a one-dimensional array of
        numbers.

    Examples
    --------
    >>> modes = modal_properties([-0.2 + 9.998j, -0.2 - 9.998j, -5.0])  # rad/s
    >>> modes.frequency_hz.round(4).tolist(), modes.damping_ratio.round(4).tolist()
    ([1.5915], [0.02])
    """
    if hasattr(system_or_poles, "A"):
        poles = np.linalg.eigvals(np.asarray(system_or_poles.A, float))
    else:
        try:
            poles = np.asarray(system_or_poles, complex)
        except (TypeError, ValueError):
            raise InputError(f"must be a state-space system or poles, got {type(system_or_poles).__name__}",
                             field="system") from None
        if poles.ndim != 1:
            raise InputError(f"poles must be one-dimensional, got shape {poles.shape}", field="system")
    pairs = poles[poles.imag > 1e-9 * np.maximum(np.abs(poles), 1.0)]
    pairs = pairs[np.argsort(np.abs(pairs))]
    return Modes(np.abs(pairs) / (2 * np.pi), -pairs.real / np.abs(pairs))


def resolvent(a, b, s) -> np.ndarray:
    """``(s_k I − A)⁻¹ B`` for each complex frequency ``s_k`` (rad/s, e.g. ``2j π f``).

    ``b``: one column (n,), giving (frequencies, n), or a matrix (n, m), giving (frequencies, n, m).
    A is balanced (``D⁻¹ A D``, D diagonal) and brought to complex Schur form ``T = Zᴴ (D⁻¹ A D) Z``
    once; each line is then a triangular back-substitution ``(s_k I − T) y = Zᴴ D⁻¹ B``,
    ``x = D Z y``, O(n²) a line where a solve of ``s_k I − A`` is O(n³), and one step of iterative
    refinement on the residual ``B − (s_k I − A) x``. Without the refinement, outputs that cancel a
    large feedthrough (a 4-state mass-driver plant) were 300× less accurate than a general solve's
    (2.8e-7 against 9.2e-10 of |H| at worst, against an extended-precision reference); with it they
    are as accurate (9.2e-10; a 6-state bracing plant 4.1e-13 against 2.8e-10), and on a 15-state
    rig with one column it is 3–5× faster (``docs/performance.md``). A line at an eigenvalue of T
    (computed) raises ``numpy.linalg.LinAlgError``.
    """
    a = np.asarray(a, float)
    b = np.asarray(b)
    s = np.asarray(s, complex).reshape(-1)
    column = b.ndim == 1
    rhs = b[:, None] if column else b
    out = np.empty((s.size, a.shape[0], rhs.shape[1]), complex)
    if a.shape[0]:
        schur = _BalancedSchur(a)
        for start in range(0, s.size, CHUNK):
            part = s[start:start + CHUNK]
            x = schur.solve(part, rhs)
            residual = rhs - (part[:, None, None] * x - _times(a, x))
            out[start:start + CHUNK] = x + schur.solve(part, residual)
    return out[..., 0] if column else out


class _BalancedSchur:
    """``A = D Z T Zᴴ D⁻¹``: D diagonal (balancing), Z unitary, T upper triangular."""

    def __init__(self, a: np.ndarray):
        balanced, (self.scale, _) = scipy.linalg.matrix_balance(a, permute=False, separate=True)
        self.triangle, self.vectors = scipy.linalg.schur(balanced, output="complex")

    def solve(self, s: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """``(s_k I − A)⁻¹ rhs_k`` for lines ``s`` (L,) and right-hand sides ``rhs``: (L, n, m), or
        (n, m) for one right-hand side on every line."""
        shifts = s[:, None] - np.diag(self.triangle)[None, :]
        if np.any(shifts == 0):
            raise np.linalg.LinAlgError("Singular matrix: a frequency is an eigenvalue of A")
        unscaled = rhs / self.scale[:, None]
        back = self.vectors.conj().T
        projected = (back @ unscaled)[None] if rhs.ndim == 2 else _times(back, unscaled)
        n = self.triangle.shape[0]
        y = np.empty((s.size, n, rhs.shape[-1]), complex)
        for k in range(n - 1, -1, -1):
            coupled = np.tensordot(y[:, k + 1:], self.triangle[k, k + 1:], axes=([1], [0]))
            y[:, k] = (projected[:, k] + coupled) / shifts[:, k, None]
        return self.scale[:, None] * _times(self.vectors, y)


def _times(matrix: np.ndarray, stacked: np.ndarray) -> np.ndarray:
    """``matrix @ stacked[k]`` for each k of ``stacked`` (L, n, m), as one matrix product."""
    return np.tensordot(stacked, matrix, axes=([1], [1])).transpose(0, 2, 1)


def resolvent_response(a, b, c, d, s) -> np.ndarray:
    """``C (s_k I − A)⁻¹ b + d`` of one input column (``b``: (n,), ``d``: (outputs,)) at each
    complex frequency ``s_k`` (rad/s): complex, (outputs, frequencies)."""
    c = np.asarray(c, float)
    d = np.asarray(d, float).reshape(-1)
    s = np.asarray(s, complex).reshape(-1)
    out = np.empty((c.shape[0], s.size), complex)
    for start in range(0, s.size, CHUNK):
        part = s[start:start + CHUNK]
        out[:, start:start + CHUNK] = c @ resolvent(a, b, part).T + d[:, None]
    return out
