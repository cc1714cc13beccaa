"""Compiled kernels of the damper fit (numba): many parameter sets along several prescribed motions.

``substeps`` chooses the number of RK4 sub-steps of each sample interval from the motion there:
the bound ``devices._kernels.rate_bound`` on the state Jacobian's spectral radius at the largest
sliding velocity the interval can have (``|v| + offset``, see :func:`substeps`), so the sub-step
follows the local velocity instead of the record's peak (on the measured test the mean |v| is a
sixth of the peak: about four times fewer sub-steps than one step for the whole record).

``run_batch`` integrates every (parameter row, test) pair in parallel (``prange``); the tests are
concatenated, test ``k`` holding samples ``bounds[k]:bounds[k + 1]``. All rows use the same
sub-step counts, so the columns of a finite-difference Jacobian see no change of step, and one
residual evaluation of several tests uses every core. An interval with more than ``max_substeps``
sub-steps (a parameter set too stiff to integrate) ends its test as a diverged run does: the
forces from there on are nan. ``forces_along`` evaluates the force of several parameter rows
along one recorded trajectory: the Jacobian's columns of the parameters that enter the force alone
(``identify.damper.FORCE_ONLY``). All release the GIL.
"""

import numpy as np
from numba import njit, prange

from aseismic.devices._kernels import _N_STATES, DEFAULT_MAX_SUBSTEPS, advance_interval, force, rate_bound


@njit(cache=True, nogil=True)
def substeps(kind, p, time, v, offset, u_max, safety):
    """Sub-steps of each interval ``[time[i], time[i+1]]``: ``ceil(dt rho / safety)`` (at least 1)
    with ``rho = rate_bound(kind, p, max(|v[i]|, |v[i+1]|) + offset, u_max)``; ``offset`` bounds
    the internal rate |y'| of the modified models (0 for the others)."""
    n = time.shape[0] - 1
    counts = np.empty(max(n, 0), dtype=np.int64)
    for i in range(n):
        w = max(abs(v[i]), abs(v[i + 1])) + offset
        rho = rate_bound(kind, p, w, u_max)
        counts[i] = max(1, int(np.ceil((time[i + 1] - time[i]) * rho / safety - 1e-9)))
    return counts


@njit(cache=True, nogil=True)
def _run(kind, p, q, time, x, v, command, counts, forces, trajectory, work, lo, hi, max_substeps):
    """Samples ``lo:hi`` of the concatenated arrays (interval ``i`` uses ``counts[i]``); the state
    at each sample into ``trajectory`` unless it has no rows."""
    record = trajectory.shape[0] > 0
    forces[lo] = force(kind, p, q, x[lo], v[lo], command[lo])
    if record:
        trajectory[lo] = q
    for i in range(lo, hi - 1):
        if counts[i] > max_substeps:  # too stiff to integrate: as diverged
            forces[i + 1 : hi] = np.nan
            return
        advance_interval(kind, p, q, x[i], v[i], x[i + 1], v[i + 1], command[i], command[i + 1],
                         time[i + 1] - time[i], counts[i], work)
        forces[i + 1] = force(kind, p, q, x[i + 1], v[i + 1], command[i + 1])
        if record:
            trajectory[i + 1] = q
        if not np.isfinite(forces[i + 1]):  # diverged: the rest of this test is meaningless
            forces[i + 1 : hi] = np.nan
            return


@njit(parallel=True, cache=True, nogil=True)
def run_batch(kind, params, states, bounds, time, x, v, command, counts, forces, trajectories,
              max_substeps=DEFAULT_MAX_SUBSTEPS):
    """Fill ``forces[j, bounds[k]:bounds[k+1]]`` with the force of parameter row ``params[j]`` on
    test ``k``, started from ``states[j, k]``, with ``counts[i]`` equal RK4 sub-steps in sample
    interval ``i`` (the command at each sub-step's midpoint, displacement and velocity linear in
    between, as ``devices._kernels.run_prescribed``). ``counts[bounds[k+1] - 1]`` (the gap between
    two tests) is not used. ``trajectories[j]`` (samples, state width) receives row j's states,
    unless it has no rows (shape (rows, 0, width))."""
    m = _N_STATES[kind]
    n_tests = bounds.shape[0] - 1
    for task in prange(params.shape[0] * n_tests):
        j = task // n_tests
        k = task % n_tests
        q = states[j, k].copy()
        work = np.zeros(5 * max(m, 1))
        _run(kind, params[j], q, time, x, v, command, counts, forces[j], trajectories[j], work, bounds[k],
             bounds[k + 1], max_substeps)


@njit(parallel=True, cache=True, nogil=True)
def forces_along(kind, params, trajectory, x, v, command, forces):
    """``forces[j, i]``: the force of parameter row ``params[j]`` at the recorded state
    ``trajectory[i]`` and sample ``i`` of the motion: a run's force for parameters that enter the
    force alone (the state equations do not read them), without integrating again."""
    for task in prange(params.shape[0] * x.shape[0]):
        j, i = task // x.shape[0], task % x.shape[0]
        forces[j, i] = force(kind, params[j], trajectory[i], x[i], v[i], command[i])
