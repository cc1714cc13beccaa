"""Numba helpers the compiled loops share (``simulate``, ``digital``), inlined into them.

Numba's on-disk cache does not notice an edit of an inlined function in another file: delete the
``.nbi``/``.nbc`` files under the loops' ``__pycache__`` after editing this one.
"""

from numba import njit


@njit(cache=True, inline="always")
def matvec_add(out, matrix, vector):
    """out += matrix @ vector, as plain loops (no BLAS, no temporary)."""
    for i in range(matrix.shape[0]):
        total = 0.0
        for j in range(matrix.shape[1]):
            total += matrix[i, j] * vector[j]
        out[i] += total
