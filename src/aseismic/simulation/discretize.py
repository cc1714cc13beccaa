"""Exact discretization of linear systems over one step."""

import numpy as np
from scipy.linalg import expm


def first_order_hold(a: np.ndarray, b: np.ndarray, step: float):
    """Φ, Γ0, Γ1 such that x(t+h) = Φ x(t) + Γ0 u(t) + Γ1 (u(t+h) − u(t)) when u is linear over the step.

    From the exponential of the augmented matrix [[A, B, 0], [0, 0, I/h], [0, 0, 0]]·h.
    """
    n, m = b.shape
    augmented = np.zeros((n + 2 * m, n + 2 * m))
    augmented[:n, :n] = a * step
    augmented[:n, n : n + m] = b * step
    augmented[n : n + m, n + m :] = np.eye(m)
    exponential = expm(augmented)
    blocks = exponential[:n, :n], exponential[:n, n : n + m], exponential[:n, n + m :]
    return tuple(np.ascontiguousarray(block) for block in blocks)
