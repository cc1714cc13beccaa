"""Numba helpers the compiled loops share (``simulate``, ``digital``), inlined into them.

Numba's on-disk cache does not notice an edit of an inlined function in another file: delete the
``.nbi``/``.nbc`` files under the loops' ``__pycache__`` after editing this one.
"""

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
