"""Numba helpers the compiled loops share (``simulate``, ``digital``), inlined into them, and the
plain state recursion of a discrete system (``state_recursion``).

Numba's on-disk cache does not notice an edit of an inlined function in another file: delete the
``.nbi``/``.nbc`` files under the loops' ``__pycache__`` after editing this one.
"""

import numpy as np
from numba import njit

from aseismic._validate import DIVERGENCE_LIMIT


@njit(cache=True, inline="always")
def matvec_add(out, matrix, vector):
    """out += matrix @ vector, as plain loops (no BLAS, no temporary)."""
    for i in range(matrix.shape[0]):
        total = 0.0
        for j in range(matrix.shape[1]):
            total += matrix[i, j] * vector[j]
        out[i] += total


@njit(cache=True, inline="always")
def is_diverged(value):
    """Whether ``value`` is not finite or beyond ``DIVERGENCE_LIMIT`` in magnitude (``not |x| <=
    limit`` is true for nan too)."""
    return not abs(value) <= DIVERGENCE_LIMIT


@njit(cache=True, inline="always")
def first_diverged(values, start):
    """The first index ``i >= start`` of ``values`` that :func:`is_diverged`, -1 for none."""
    for i in range(start, values.shape[0]):
        if is_diverged(values[i]):
            return i
    return -1


@njit(cache=True, nogil=True)
def state_recursion(phi, gamma, c, d, w, out):
    """``out[:, k] = c x(k) + d w(k)`` of ``x(k + 1) = phi x(k) + gamma w(k)`` from ``x(0) = 0``,
    one input ``w``: the plain recursion, for a ``phi`` whose modes are too ill-conditioned to
    split (``scipy.signal.dlsim`` without its Python loop)."""
    n = phi.shape[0]
    x, following = np.zeros(n), np.empty(n)
    for k in range(w.shape[0]):
        for row in range(c.shape[0]):
            total = d[row] * w[k]
            for i in range(n):
                total += c[row, i] * x[i]
            out[row, k] = total
        for i in range(n):
            total = gamma[i] * w[k]
            for j in range(n):
                total += phi[i, j] * x[j]
            following[i] = total
        for i in range(n):
            x[i] = following[i]
