"""What a Hann-windowed H1 estimate reads of a rational model: its leakage, exactly.

An H1 estimate averages the spectra of Hann-windowed segments of length T. For a stationary input
whose spectrum is flat over a few lines, its expectation is not ``H(jω)`` but the transform of the
impulse response tapered by the window's normalized autocorrelation ρ (zero beyond T):
``Ĥ(jω) = ∫₀ᵀ ρ(τ) h(τ) e^{-jωτ} dτ``. A pole narrower than the line spacing 1/T reads lower and
wider than it is, so a fit of ``H`` to the estimate overstates its damping; a fit of ``Ĥ`` does not.

For the Hann window ``w(t) = sin²(πt/T)``, with ``u = τ/T``,
``ρ(u) = [2(1-u) + (1-u) cos 2πu + (3/2π) sin 2πu] / 3``; a pole term ``1/(s - p)`` (impulse
response ``e^{pτ}``) then reads ``T ∫₀¹ ρ(u) e^{βu} du`` with ``β = (p - s) T``, in closed form.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["hann_pole_basis"]

_TERMS = ((2.0 / 3.0, -2.0 / 3.0, 0), (1.0 / 6.0 - 0.25j / math.pi, -1.0 / 6.0, 1),
          (1.0 / 6.0 + 0.25j / math.pi, -1.0 / 6.0, -1))
"""ρ(u) = Σ (c0 + c1 u) e^{2πi m u} over (c0, c1, m)."""

_SERIES_BELOW = 1.0
_GROWTH_CAP = 600.0
_SERIES_TERMS = 24


def hann_pole_basis(s: np.ndarray, poles: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """For each line ``s`` (rad/s, imaginary) and pole ``p``: what a Hann-windowed H1 estimate with
    segments of ``length`` s reads of ``1/(s - p)``, and its derivative in p (the estimate's
    counterpart of ``1/(s - p)²``); lines x poles."""
    beta0 = (np.asarray(poles)[None, :] - np.asarray(s)[:, None]) * length
    # An unstable trial pole (a least-squares step may try one) grows as e^{Re β}: capped so the
    # basis stays finite and merely huge, which the fit then rejects.
    beta0 = np.minimum(beta0.real, _GROWTH_CAP) + 1j * beta0.imag
    basis = np.zeros(beta0.shape, complex)
    derivative = np.zeros(beta0.shape, complex)
    for c0, c1, m in _TERMS:
        i0, i1, i2 = _moments(beta0 + 2j * math.pi * m)
        basis += c0 * i0 + c1 * i1
        derivative += c0 * i1 + c1 * i2
    return length * basis, length**2 * derivative


def _moments(beta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``∫₀¹ u^k e^{βu} du`` for k = 0, 1, 2: by parts, or by their series where |β| is small (the
    closed forms cancel there)."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        grown = np.exp(beta)
        i0 = (grown - 1.0) / beta
        i1 = (grown - i0) / beta
        i2 = (grown - 2.0 * i1) / beta
    small = np.abs(beta) < _SERIES_BELOW
    if np.any(small):
        b = beta[small]
        power, factorial = np.ones_like(b), 1.0
        sums = [np.zeros_like(b) for _ in range(3)]
        for n in range(_SERIES_TERMS):
            for k in range(3):
                sums[k] += power / (factorial * (n + k + 1))
            power = power * b
            factorial *= n + 1
        for moment, total in zip((i0, i1, i2), sums):
            moment[small] = total
    return i0, i1, i2
