"""Compiled kernel of the damper fit (numba): many parameter sets along one prescribed motion.

``run_batch`` runs ``devices._kernels.run_prescribed`` for each row of ``params`` in parallel
(``prange``): the columns of a finite-difference Jacobian cost one parallel batch.
"""

import numpy as np
from numba import njit, prange

from aseismic.devices._kernels import run_prescribed


@njit(parallel=True, cache=True)
def run_batch(kind, params, states, time, x, v, command, steps, forces):
    """Fill ``forces[j]`` with the force of parameter row ``params[j]`` started from ``states[j]``,
    with RK4 sub-steps of at most ``steps[j]`` seconds."""
    m = states.shape[1]
    for j in prange(params.shape[0]):
        q = states[j].copy()
        history = np.empty((time.shape[0], m))
        run_prescribed(kind, params[j], q, time, x, v, command, steps[j], forces[j], history)
