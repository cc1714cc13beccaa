"""Compiled kernels of the damper fit (numba): many parameter sets along several prescribed motions.

``substeps`` chooses the number of RK4 sub-steps of each sample interval from the motion there:
the bound ``devices._kernels.rate_bound`` on the state Jacobian's spectral radius at the largest
sliding velocity the interval can have (``|v| + offset``, see :func:`substeps`), so the sub-step
follows the local velocity instead of the record's peak (on the measured test the mean |v| is a
sixth of the peak: about four times fewer sub-steps than one step for the whole record).

``run_batch`` integrates every (parameter row, test) pair in parallel (``prange``); the tests are
concatenated, test ``k`` holding samples ``bounds[k]:bounds[k + 1]``. All rows use the same
sub-step counts, and one residual evaluation of several tests uses every core. An interval with more than ``max_substeps``
sub-steps (a parameter set too stiff to integrate) ends its test as a diverged run does: the
forces from there on are nan. Both release the GIL.

``run_sensitivities`` is ``run_batch`` for one parameter row with the forward sensitivities
``S = dq/dp`` of the chosen parameters integrated alongside the state: each RK4 stage's ``dS/dt
= (dq'/dq) S + dq'/dp`` (``devices._kernels.linearization``) at the stage's state, combined as
the stages themselves are, so ``dF/dp = (dF/dq) S + dF/dp`` at each sample is the exact derivative
of the discrete forces (what a finite difference with the same sub-steps approximates). The state
is advanced by the same arithmetic as ``advance_interval``: the forces equal ``run_batch``'s.
"""

import numpy as np
from numba import njit, prange

from aseismic.devices._kernels import (
    _N_STATES,
    DEFAULT_MAX_SUBSTEPS,
    _derivatives,
    advance_interval,
    force,
    linearization,
    rate_bound,
)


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
def _run(kind, p, q, time, x, v, command, counts, forces, work, lo, hi, max_substeps):
    """Samples ``lo:hi`` of the concatenated arrays (interval ``i`` uses ``counts[i]``)."""
    forces[lo] = force(kind, p, q, x[lo], v[lo], command[lo])
    for i in range(lo, hi - 1):
        if counts[i] > max_substeps:  # too stiff to integrate: as diverged
            forces[i + 1 : hi] = np.nan
            return
        advance_interval(kind, p, q, x[i], v[i], x[i + 1], v[i + 1], command[i], command[i + 1],
                         time[i + 1] - time[i], counts[i], work)
        forces[i + 1] = force(kind, p, q, x[i + 1], v[i + 1], command[i + 1])
        if not np.isfinite(forces[i + 1]):  # diverged: the rest of this test is meaningless
            forces[i + 1 : hi] = np.nan
            return


@njit(parallel=True, cache=True, nogil=True)
def run_batch(kind, params, states, bounds, time, x, v, command, counts, forces, max_substeps=DEFAULT_MAX_SUBSTEPS):
    """Fill ``forces[j, bounds[k]:bounds[k+1]]`` with the force of parameter row ``params[j]`` on
    test ``k``, started from ``states[j, k]``, with ``counts[i]`` equal RK4 sub-steps in sample
    interval ``i`` (the command at each sub-step's midpoint, displacement and velocity linear in
    between, as ``devices._kernels.run_prescribed``). ``counts[bounds[k+1] - 1]`` (the gap between
    two tests) is not used."""
    m = _N_STATES[kind]
    n_tests = bounds.shape[0] - 1
    for task in prange(params.shape[0] * n_tests):
        j = task // n_tests
        k = task % n_tests
        q = states[j, k].copy()
        work = np.zeros(5 * max(m, 1))
        _run(kind, params[j], q, time, x, v, command, counts, forces[j], work, bounds[k], bounds[k + 1],
             max_substeps)


# The sensitivity run keeps, like ``devices._kernels.advance``, flat scratch arrays with offsets (an
# array view per stage costs more than the stage): ``work`` = state (m), trial state (m), the four
# stage rates (4 m); ``sens`` = sensitivities (m c), trial (m c), the four stage slopes (4 m c),
# for c columns, row-major (state i, column j at i c + j).


@njit(cache=True, inline="always")
def _stage(kind, p, columns, work, sens, trial, x, v, command, k, jq, jp, gq, gp):
    """Stage ``k`` at the state (``trial`` false) or the trial state: its rate into ``work`` and
    its slope ``jq s + jp[:, columns]`` into ``sens``."""
    m, n_c = jq.shape[0], columns.shape[0]
    qo, so = (m, m * n_c) if trial else (0, 0)
    _derivatives(kind, p, 0, work, qo, x, v, command, work, (2 + k) * m)
    linearization(kind, p, work, qo, x, v, command, jq, jp, gq, gp)
    out = (2 + k) * m * n_c
    for i in range(m):
        for c in range(n_c):
            total = jp[i, columns[c]]
            for j in range(m):
                total += jq[i, j] * sens[so + j * n_c + c]
            sens[out + i * n_c + c] = total


@njit(cache=True, inline="always")
def _trial(work, sens, m, n_c, k, step):
    """The trial state and sensitivities ``start + step * (rate, slope) of stage k``."""
    for i in range(m):
        work[m + i] = work[i] + step * work[(2 + k) * m + i]
    for i in range(m * n_c):
        sens[m * n_c + i] = sens[i] + step * sens[(2 + k) * m * n_c + i]


@njit(cache=True, inline="always")
def _combine(work, sens, m, n_c, h):
    """The RK4 update of the state and its sensitivities from the four stages."""
    for i in range(m):
        work[i] += h * (work[2 * m + i] + 2.0 * work[3 * m + i] + 2.0 * work[4 * m + i] + work[5 * m + i]) / 6.0
    size = m * n_c
    for i in range(size):
        sens[i] += h * (sens[2 * size + i] + 2.0 * sens[3 * size + i] + 2.0 * sens[4 * size + i]
                        + sens[5 * size + i]) / 6.0


@njit(cache=True, inline="always")
def _sample_gradient(kind, p, columns, work, sens, x, v, command, jq, jp, gq, gp, gradient, row):
    """``gradient[row, c] = dF/dq s[:, c] + dF/dp[columns[c]]`` at one sample."""
    m, n_c = jq.shape[0], columns.shape[0]
    linearization(kind, p, work, 0, x, v, command, jq, jp, gq, gp)
    for c in range(n_c):
        total = gp[columns[c]]
        for j in range(m):
            total += gq[j] * sens[j * n_c + c]
        gradient[row, c] = total


@njit(cache=True, nogil=True)
def _run_sensitivities(kind, p, q, columns, time, x, v, command, counts, forces, gradient, max_substeps):
    """One test with the sensitivities of ``columns`` (from zero: the start state does not depend
    on the parameters); a too stiff interval or a diverged force ends the test with nan."""
    m, n_p, n_c, n = q.shape[0], p.shape[0], columns.shape[0], time.shape[0]
    work, sens = np.zeros(6 * m), np.zeros(6 * m * n_c)
    work[:m] = q
    jq, jp, gq, gp = np.zeros((m, m)), np.zeros((m, n_p)), np.zeros(m), np.zeros(n_p)
    forces[0] = force(kind, p, work, x[0], v[0], command[0])
    _sample_gradient(kind, p, columns, work, sens, x[0], v[0], command[0], jq, jp, gq, gp, gradient, 0)
    for i in range(n - 1):
        n_sub = counts[i]
        if n_sub > max_substeps:
            forces[i + 1 :] = np.nan
            gradient[i + 1 :] = np.nan
            return
        h = (time[i + 1] - time[i]) / n_sub
        dx, dv, dc = x[i + 1] - x[i], v[i + 1] - v[i], command[i + 1] - command[i]
        for step in range(n_sub):  # the sub-steps of advance_interval
            a, b = step / n_sub, (step + 1) / n_sub
            c = command[i] + dc * (step + 0.5) / n_sub if dc != 0.0 else command[i]
            xa, va, xb, vb = x[i] + dx * a, v[i] + dv * a, x[i] + dx * b, v[i] + dv * b
            x_mid, v_mid = 0.5 * (xa + xb), 0.5 * (va + vb)
            _stage(kind, p, columns, work, sens, False, xa, va, c, 0, jq, jp, gq, gp)
            _trial(work, sens, m, n_c, 0, 0.5 * h)
            _stage(kind, p, columns, work, sens, True, x_mid, v_mid, c, 1, jq, jp, gq, gp)
            _trial(work, sens, m, n_c, 1, 0.5 * h)
            _stage(kind, p, columns, work, sens, True, x_mid, v_mid, c, 2, jq, jp, gq, gp)
            _trial(work, sens, m, n_c, 2, h)
            _stage(kind, p, columns, work, sens, True, xb, vb, c, 3, jq, jp, gq, gp)
            _combine(work, sens, m, n_c, h)
        forces[i + 1] = force(kind, p, work, x[i + 1], v[i + 1], command[i + 1])
        _sample_gradient(kind, p, columns, work, sens, x[i + 1], v[i + 1], command[i + 1], jq, jp, gq, gp,
                         gradient, i + 1)
        if not np.isfinite(forces[i + 1]):
            forces[i + 1 :] = np.nan
            gradient[i + 1 :] = np.nan
            return


@njit(parallel=True, cache=True, nogil=True)
def run_sensitivities(kind, p, states, bounds, time, x, v, command, counts, columns, groups, forces, gradient,
                      max_substeps=DEFAULT_MAX_SUBSTEPS):
    """``forces[bounds[k]:bounds[k+1]]`` of the parameter vector ``p`` on test ``k`` (as
    ``run_batch``) and ``gradient[i, c] = dF_i / dp[columns[c]]``. The columns are split into
    ``groups`` parts integrated in parallel, each with its own copy of the state."""
    n_tests, n_c = bounds.shape[0] - 1, columns.shape[0]
    for task in prange(n_tests * groups):
        k, g = task // groups, task % groups
        first, last = g * n_c // groups, (g + 1) * n_c // groups
        if last == first:
            continue
        lo, hi = bounds[k], bounds[k + 1]
        mine = np.empty(hi - lo)
        part = np.empty((hi - lo, last - first))
        _run_sensitivities(kind, p, states[k].copy(), columns[first:last].copy(), time[lo:hi], x[lo:hi], v[lo:hi],
                           command[lo:hi], counts[lo:hi], mine, part, max_substeps)
        gradient[lo:hi, first:last] = part
        if g == 0:
            forces[lo:hi] = mine
