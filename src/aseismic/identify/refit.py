"""The reduced model refitted to the measurements, after the balanced truncation.

Balanced truncation of the stack (:func:`~aseismic.identify.realize.balanced_reduction`) keeps
what the stacked model does best, but the stack carries one copy of every mode per input column,
and the copies differ slightly: the truncated model's modes are a compromise between them. Its
transfer functions can then be off the measurements (and the truth) by a dB where ``|H|`` is small
(above the last mode, between modes), and where one column hardly sees a mode (an actuator near a
node of it) the compromise moves the mode itself. Both are repaired by fitting the reduced model
to the measured responses with the weights of the rational fits
(:func:`~aseismic.identify.rational.line_weights`: the error of ln H scaled by the inverse standard
deviation of the H1 estimate, on the lines of the band), in two stages:

1. :func:`refit_residues`: the poles held, B and C (and the free entries of D) by alternating
   least squares. With A fixed the response ``C (sI - A)^-1 B + D`` is linear in C and D for fixed
   B and linear in B for fixed C; each step solves its linear problem exactly, so the weighted
   error falls at every step. The first passes take most of the error out; the rest (alternating
   least squares converges slowly at the end) is left to stage 2.
2. :func:`refine_modes`: poles, B, C and the free D together, by nonlinear least squares
   (Levenberg-Marquardt, scipy's ``least_squares``, with the analytic Jacobian) in modal coordinates,
   ``H(s) = sum_k c_k b_k^T / (s - p_k) + D`` over conjugate pairs and real poles, started from
   stage 1. The result is kept only if it is stable and lowers the weighted error. The modal form
   keeps the number of complex pairs and real poles of its start. Where the measurement is a
   Hann-windowed H1 estimate (``FrequencyResponse.window``), the model is compared with what such
   an estimate reads of it (:mod:`~aseismic.identify.leakage`): a mode narrower than the lines
   keeps its damping instead of taking on the window's.

Neither stage changes the number of modes, so a truncation that kept two copies of one mode and
left another out cannot be repaired by them: :func:`reseat_unresolved_modes` merges the modes the
lines cannot tell apart and gives the freed pairs to modes of the stack the model lacks.
:func:`refit` runs both stages, and with ``candidates`` gives stage 2 the better of the two
starts; :func:`weighted_error` is their objective. Stage 2's model comes in real
modal form: one 2x2 block ``[[sigma, -omega], [omega, sigma]]`` per complex pair and one state per
real pole, ordered by the poles' magnitude (where stage 2 is not kept, stage 1's model keeps the
coordinates of its start).
"""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np
import scipy.linalg
import scipy.optimize

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.identify.leakage import hann_pole_basis
from aseismic.identify.rational import fit_lines, line_weights
from aseismic.linear_systems import matrices, resolvent
from aseismic.measure.transfer import FrequencyResponse
from aseismic.signals import index, indices

__all__ = ["refine_modes", "refit", "refit_residues", "reseat_unresolved_modes", "weighted_error"]

MAX_EIGENVECTOR_CONDITION = 1e8
"""Above this condition number of A's eigenvectors, :func:`refine_modes` keeps its input: the
modal coordinates would be ill defined (nearly repeated, defective poles)."""


@dataclasses.dataclass(frozen=True, eq=False)
class _Lines:
    """The measured lines of one input: its column ``j`` of the model, the model rows of the
    measured outputs, ``s = jw`` (rad/s), the responses, the residual weights (rows x lines) and,
    for a Hann-windowed estimate, its segments' ``length`` (s), whose leakage the model is given."""

    column: int
    rows: list[int]
    s: np.ndarray
    response: np.ndarray
    weights: np.ndarray
    length: float | None = None

    def basis(self, poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """What these lines read of ``1/(s - p)`` and of its derivative in p (lines x poles)."""
        if self.length is None:
            g = 1.0 / (self.s[:, None] - poles[None, :])
            return g, g**2
        return hann_pole_basis(self.s, poles, self.length)


def _lines(system: ct.StateSpace, measured, band, weights, coherence_weighting: bool) -> list[_Lines]:
    inputs, outputs = list(system.input_labels), list(system.output_labels)
    items = list(measured.values()) if isinstance(measured, dict) else list(measured)
    if not items or not all(isinstance(item, FrequencyResponse) for item in items):
        raise InputError("must be FrequencyResponse objects, one per excited input", field="measured")
    scale = dict.fromkeys(inputs, 1.0)
    for name, value in (weights or {}).items():
        if name not in inputs:
            raise InputError(f"{name!r} is not an input ({inputs})", field="weights")
        scale[name] = _validate.positive(value, f"weights.{name}")
    lines, seen = [], set()
    for item in items:
        if item.input not in inputs:
            raise InputError(f"{item.input!r} is not an input of the model ({inputs})", field="measured")
        if item.input in seen:
            raise InputError(f"two responses excite {item.input!r}", field="measured")
        seen.add(item.input)
        unknown = [o for o in item.outputs if o not in outputs]
        if unknown:
            raise InputError(f"outputs {unknown} are not outputs of the model ({outputs})", field="measured")
        data, _ = fit_lines(item, band)
        length = 1.0 / float(np.min(np.diff(item.frequency))) if item.window == "hann" else None
        lines.append(_Lines(index(item.input, inputs, "measured"), indices(data.outputs, outputs, "measured"),
                            2j * np.pi * data.frequency, data.response,
                            scale[item.input] * line_weights(data, coherence_weighting), length))
    return lines


def _feedthrough(system: ct.StateSpace, feedthrough) -> np.ndarray:
    d = np.asarray(system.D, float)
    free = (d != 0) if feedthrough is None else np.asarray(feedthrough, bool)
    if free.shape != d.shape:
        raise InputError(f"must have shape {d.shape} (outputs x inputs), got {free.shape}", field="feedthrough")
    return free


def _states(a: np.ndarray, b: np.ndarray, line: _Lines) -> np.ndarray:
    """``(sI - A)^-1 b_j`` on the lines (lines x states)."""
    return resolvent(a, b[:, line.column], line.s)


def _error(a, b, c, d, lines: list[_Lines]) -> float:
    total = 0.0
    for line in lines:
        model = c[line.rows] @ _states(a, b, line).T + d[line.rows, line.column][:, None]
        total += float(np.sum(np.abs(line.weights * (model - line.response)) ** 2))
    return total


def weighted_error(system: ct.StateSpace, measured, band=None, weights: dict | None = None,
                   coherence_weighting: bool = True) -> float:
    """The objective of the refit: the sum over the measured lines in ``band`` of
    ``|w (H_model - H)|^2``, ``w`` the weights of the rational fits times the input's ``weights``,
    with ``H_model`` as a Hann-windowed estimate reads the model where the measurement is one.

    Parameters
    ----------
    system : control.StateSpace
        The model, with named inputs and outputs.
    measured : list or dict of FrequencyResponse
        One response per excited input, on outputs of the model.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines (default: all but 0 Hz).
    weights : dict of str to float, optional
        Input → factor on its residuals, positive.
    coherence_weighting : bool, optional
        Weight each line by its coherence.

    Returns
    -------
    float
        The weighted squared error (dimensionless).

    Raises
    ------
    InputError
        On ``measured`` when not responses of the model's inputs and outputs (one per input); on
        ``weights`` or ``weights.<name>`` for an unknown input or a weight that is not positive.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> model = asc.stack([asc.controller_canonical(asc.fit_column(measured, 2))])
    >>> asc.weighted_error(model, [measured]) < 1e-12
    True
    """
    lines = _lines(system, measured, band, weights, coherence_weighting)
    modal = _Modal.of(system) if any(line.length is not None for line in lines) else None
    if modal is not None:
        return float(np.sum(modal.residuals(lines, np.ones(np.shape(system.D), bool)) ** 2))
    return _error(*matrices(system), lines)


def refit_residues(system: ct.StateSpace, measured, band=None, weights: dict | None = None, feedthrough=None,
                   coherence_weighting: bool = True, iterations: int = 20, tolerance: float = 1e-4) -> ct.StateSpace:
    """``system`` with its poles (A) held and B, C refitted to ``measured`` (stage 1 of the module).

    ``measured``: :class:`~aseismic.measure.transfer.FrequencyResponse` objects (a list, or a dict
    by input), one per input they excite, on outputs of ``system``; an input not measured keeps its
    column of B, an output not measured its row of C. ``band``: (f_lo, f_hi) Hz of the lines used
    (default: all but 0 Hz); ``weights``: input → factor on its residuals (default 1).
    ``feedthrough``: boolean (outputs x inputs) mask of the D entries refitted with C (default: the
    nonzero entries of ``system.D``, where a fit was not strictly proper); the others are kept.
    Alternates the problems for C (with the free D) and for B until the weighted error falls by
    less than the fraction ``tolerance`` in one pass, or ``iterations`` passes.
    """
    a, b, c, d = (m.copy() for m in matrices(system))
    lines = _lines(system, measured, band, weights, coherence_weighting)
    free = _feedthrough(system, feedthrough)
    passes = _validate.integer_in(iterations, 1, 10**4, "iterations")
    tol = _validate.non_negative(tolerance, "tolerance")
    n = a.shape[0]
    measured_rows = sorted({row for line in lines for row in line.rows})
    previous, kept = _error(a, b, c, d, lines), (b.copy(), c.copy(), d.copy())
    for _ in range(passes):
        states = [_states(a, b, line) for line in lines]
        for i in measured_rows:  # C (and the free D) for B held, over every test that measures output i
            extra = list(np.flatnonzero(free[i]))
            blocks, targets = [], []
            for line, x in zip(lines, states):
                if i not in line.rows:
                    continue
                k = line.rows.index(i)
                feed = np.zeros((line.s.size, len(extra)))
                target = line.response[k]
                if line.column in extra:
                    feed[:, extra.index(line.column)] = 1.0
                else:
                    target = target - d[i, line.column]
                blocks.append(line.weights[k][:, None] * np.hstack([x, feed]))
                targets.append(line.weights[k] * target)
            solution = _least_squares(np.vstack(blocks), np.concatenate(targets))
            c[i], d[i, extra] = solution[:n], solution[n:]
        for line in lines:  # B for C and D held, over the outputs of the test that excites input j
            left = resolvent(a.T, c[line.rows].T, line.s)  # (sI - A)^-T C^T
            blocks = [line.weights[k][:, None] * left[:, :, k] for k in range(len(line.rows))]
            targets = [line.weights[k] * (line.response[k] - d[i, line.column]) for k, i in enumerate(line.rows)]
            b[:, line.column] = _least_squares(np.vstack(blocks), np.concatenate(targets))
        current = _error(a, b, c, d, lines)
        if current > previous:  # only by rounding: each step is an exact minimization
            b, c, d = kept
            break
        done = previous - current <= tol * previous
        previous, kept = current, (b.copy(), c.copy(), d.copy())
        if done:
            break
    return ct.ss(a, b, c, d, inputs=list(system.input_labels), outputs=list(system.output_labels),
                 states=list(system.state_labels))


def _least_squares(matrix: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Real least-squares solution of the complex ``matrix x = target``, with scaled columns."""
    real = np.concatenate([matrix.real, matrix.imag])
    norms = np.linalg.norm(real, axis=0)
    norms[norms == 0] = 1.0
    return np.linalg.lstsq(real / norms, np.concatenate([target.real, target.imag]), rcond=None)[0] / norms


@dataclasses.dataclass(frozen=True)
class _Modal:
    """``H(s) = sum_k c_k b_k^T / (s - p_k) + conj. + sum_r c_r b_r^T / (s - q_r) + D``: complex
    pairs ``pair_poles`` (Im > 0) with ``cp`` (outputs x pairs) and ``bp`` (pairs x inputs), real
    poles ``real_poles`` with ``cr``, ``br``."""

    pair_poles: np.ndarray
    cp: np.ndarray
    bp: np.ndarray
    real_poles: np.ndarray
    cr: np.ndarray
    br: np.ndarray
    d: np.ndarray

    @classmethod
    def of(cls, system: ct.StateSpace) -> "_Modal | None":
        a, b, c, d = matrices(system)
        poles, vectors = np.linalg.eig(a)
        if np.linalg.cond(vectors) > MAX_EIGENVECTOR_CONDITION:
            return None
        left, right = np.linalg.solve(vectors, b), c @ vectors
        pairs, reals = np.flatnonzero(poles.imag > 0), np.flatnonzero(poles.imag == 0)
        if 2 * pairs.size + reals.size != poles.size:
            return None
        return cls(poles[pairs], right[:, pairs], left[pairs], poles[reals].real, right[:, reals].real,
                   left[reals].real, d)

    def vector(self, free: np.ndarray) -> np.ndarray:
        return np.concatenate([self.pair_poles.real, self.pair_poles.imag, self.cp.real.ravel(), self.cp.imag.ravel(),
                               self.bp.real.ravel(), self.bp.imag.ravel(), self.real_poles, self.cr.ravel(),
                               self.br.ravel(), self.d[free]])

    def layout(self) -> dict[str, slice]:
        """Where each parameter block sits in :meth:`vector`."""
        (outputs, inputs), pairs, reals = self.d.shape, self.pair_poles.size, self.real_poles.size
        sizes = [("p_re", pairs), ("p_im", pairs), ("cp_re", outputs * pairs), ("cp_im", outputs * pairs),
                 ("bp_re", pairs * inputs), ("bp_im", pairs * inputs), ("real", reals), ("cr", outputs * reals),
                 ("br", reals * inputs)]
        out, start = {}, 0
        for name, size in sizes:
            out[name] = slice(start, start + size)
            start += size
        out["d"] = slice(start, None)
        return out

    def with_vector(self, x: np.ndarray, free: np.ndarray) -> "_Modal":
        at = self.layout()
        (outputs, inputs), pairs, reals = self.d.shape, self.pair_poles.size, self.real_poles.size
        d = self.d.copy()
        d[free] = x[at["d"]]
        return _Modal(x[at["p_re"]] + 1j * x[at["p_im"]],
                      (x[at["cp_re"]] + 1j * x[at["cp_im"]]).reshape(outputs, pairs),
                      (x[at["bp_re"]] + 1j * x[at["bp_im"]]).reshape(pairs, inputs),
                      x[at["real"]].copy(), x[at["cr"]].reshape(outputs, reals), x[at["br"]].reshape(reals, inputs), d)

    def groups_within(self, distance: float) -> list[list[int]]:
        """The complex poles in chains closer than ``distance`` (rad/s), by increasing Im: lists
        of indices into ``pair_poles``."""
        groups: list[list[int]] = []
        for k in np.argsort(self.pair_poles.imag):
            if groups and abs(self.pair_poles[k] - self.pair_poles[groups[-1][-1]]) < distance:
                groups[-1].append(int(k))
            else:
                groups.append([int(k)])
        return groups

    def merged(self, groups: list[list[int]], keep: list[int]) -> "_Modal":
        """One pair per group: the pole ``keep[g]`` with the rank-one part (SVD) of the group's
        summed residues ``Σ c_k b_kᵀ``, split evenly between c and b."""
        poles, cp, bp = [], [], []
        for group, kept in zip(groups, keep):
            u, sv, vh = np.linalg.svd(sum(np.outer(self.cp[:, k], self.bp[k]) for k in group))
            poles.append(self.pair_poles[kept])
            cp.append(u[:, 0] * np.sqrt(sv[0]))
            bp.append(vh[0] * np.sqrt(sv[0]))
        return dataclasses.replace(self, pair_poles=np.array(poles), cp=np.array(cp).T, bp=np.array(bp))

    def with_pair(self, pole: complex) -> "_Modal":
        """The model with one more complex pair at ``pole`` (Im > 0), its b ones and its c zero."""
        outputs, inputs = self.d.shape
        return dataclasses.replace(self, pair_poles=np.append(self.pair_poles, pole),
                                   cp=np.hstack([self.cp, np.zeros((outputs, 1), complex)]),
                                   bp=np.vstack([self.bp, np.ones((1, inputs), complex)]))

    def stable(self) -> bool:
        return bool(np.all(self.pair_poles.real < 0) and np.all(self.real_poles < 0))

    def residuals(self, lines: list[_Lines], free: np.ndarray, jacobian: bool = False) -> np.ndarray:
        """The weighted residuals ``w (H_model - H)`` (real and imaginary parts), or their Jacobian."""
        at = self.layout()
        inputs, pairs, reals = self.d.shape[1], self.pair_poles.size, self.real_poles.size
        size = at["d"].start + int(free.sum())
        feed = -np.ones(free.shape, int)
        feed[free] = np.arange(int(free.sum()))
        parts = []
        for line in lines:
            j, rows = line.column, line.rows
            g, g2 = line.basis(self.pair_poles)  # lines x pairs
            gc, gc2 = line.basis(self.pair_poles.conj())
            gr, gr2 = line.basis(self.real_poles)
            cb = self.cp[rows] * self.bp[:, j]  # rows x pairs
            cbr = self.cr[rows] * self.br[:, j]
            if not jacobian:
                model = cb @ g.T + cb.conj() @ gc.T + cbr @ gr.T + self.d[rows, j][:, None]
                parts.append((line.weights * (model - line.response)).ravel())
                continue
            jac = np.zeros((len(rows), line.s.size, size), complex)
            jac[..., at["p_re"]] = cb[:, None, :] * g2 + cb.conj()[:, None, :] * gc2
            jac[..., at["p_im"]] = 1j * (cb[:, None, :] * g2 - cb.conj()[:, None, :] * gc2)
            b_term, b_conj = self.bp[:, j] * g, self.bp[:, j].conj() * gc
            c_term = self.cp[rows][:, None, :] * g[None]
            c_conj = self.cp[rows].conj()[:, None, :] * gc[None]
            pair_inputs = np.arange(pairs) * inputs + j
            jac[..., at["bp_re"].start + pair_inputs] = c_term + c_conj
            jac[..., at["bp_im"].start + pair_inputs] = 1j * (c_term - c_conj)
            jac[..., at["real"]] = cbr[:, None, :] * gr2
            jac[..., at["br"].start + np.arange(reals) * inputs + j] = self.cr[rows][:, None, :] * gr[None]
            for k, i in enumerate(rows):
                row = jac[k]  # lines x parameters: output i's entries of C and D
                row[:, at["cp_re"].start + i * pairs + np.arange(pairs)] = b_term + b_conj
                row[:, at["cp_im"].start + i * pairs + np.arange(pairs)] = 1j * (b_term - b_conj)
                row[:, at["cr"].start + i * reals + np.arange(reals)] = self.br[:, j] * gr
                if free[i, j]:
                    row[:, at["d"].start + feed[i, j]] = 1.0
            parts.append((line.weights[..., None] * jac).reshape(-1, size))
        stacked = np.concatenate(parts)
        return np.concatenate([stacked.real, stacked.imag])

    def state_space(self, inputs, outputs) -> ct.StateSpace:
        """A real modal realization, modes ordered by the poles' magnitude, each mode's ``b`` and
        ``c`` scaled to equal norms with the largest entry of ``b`` real and positive."""
        blocks = []
        for k in range(self.pair_poles.size):
            b, c = self.bp[k], self.cp[:, k]
            b, c = _normalized(b, c)
            sigma, omega = self.pair_poles[k].real, self.pair_poles[k].imag
            blocks.append((abs(self.pair_poles[k]), np.array([[sigma, -omega], [omega, sigma]]),
                           np.vstack([b.real, b.imag]), np.column_stack([2 * c.real, -2 * c.imag])))
        for k in range(self.real_poles.size):
            b, c = _normalized(self.br[k].astype(complex), self.cr[:, k].astype(complex))
            blocks.append((abs(self.real_poles[k]), np.array([[self.real_poles[k]]]), b.real[None, :], c.real[:, None]))
        blocks.sort(key=lambda block: block[0])
        a = scipy.linalg.block_diag(*(block[1] for block in blocks))
        b = np.vstack([block[2] for block in blocks])
        c = np.hstack([block[3] for block in blocks])
        return ct.ss(a, b, c, self.d, inputs=list(inputs), outputs=list(outputs),
                     states=[f"q{i + 1}" for i in range(a.shape[0])])


def _normalized(b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(b / alpha, c alpha)`` (the same ``c b^T``) with ``|b| = |c|`` and b's largest entry real > 0."""
    nb, nc = np.linalg.norm(b), np.linalg.norm(c)
    if nb == 0 or nc == 0:
        return b, c
    phase = b[np.argmax(np.abs(b))] / abs(b[np.argmax(np.abs(b))])
    alpha = np.sqrt(nb / nc) * phase
    return b / alpha, c * alpha


def refine_modes(system: ct.StateSpace, measured, band=None, weights: dict | None = None, feedthrough=None,
                 coherence_weighting: bool = True, max_evaluations: int = 100) -> ct.StateSpace:
    """``system``'s poles, B, C and free D refitted together to ``measured`` (stage 2 of the module),
    in real modal form; the arguments as in :func:`refit_residues`. ``max_evaluations`` bounds the
    residual evaluations of the nonlinear least squares. Returns ``system`` itself when its modal
    coordinates are ill defined (nearly defective A), or when the refinement would make the model
    unstable or not lower the weighted error, or when there are fewer residuals than parameters."""
    lines = _lines(system, measured, band, weights, coherence_weighting)
    free = _feedthrough(system, feedthrough)
    evaluations = _validate.integer_in(max_evaluations, 1, 10**5, "max_evaluations")
    start = _Modal.of(system)
    if start is None:
        return system
    x0 = start.vector(free)
    if 2 * sum(line.response.size for line in lines) < x0.size:
        return system
    solution = scipy.optimize.least_squares(
        lambda x: start.with_vector(x, free).residuals(lines, free), x0,
        jac=lambda x: start.with_vector(x, free).residuals(lines, free, jacobian=True),
        method="lm", x_scale="jac", max_nfev=evaluations)
    found = start.with_vector(solution.x, free)
    initial = float(np.sum(start.residuals(lines, free) ** 2))
    if not found.stable() or not 2.0 * solution.cost < initial:
        return system
    return found.state_space(system.input_labels, system.output_labels)


def reseat_unresolved_modes(system: ct.StateSpace, measured, candidates: ct.StateSpace, band=None,
                            weights: dict | None = None, coherence_weighting: bool = True) -> ct.StateSpace:
    """``system`` with each group of complex modes the measured lines cannot tell apart merged into
    one, and each pair so freed given to a mode of ``candidates`` that it lacks.

    A stack of column fits carries one copy of every mode per input column; where the copies differ
    the balanced truncation can keep two copies of one mode and leave out a mode that only one
    column saw clearly. Two poles closer than the frequency resolution of the lines,
    ``|p_1 - p_2| < 2π Δf`` (Δf the coarsest line spacing), are one mode to these data: each group
    is replaced by one of its poles with the rank-one part (SVD) of the group's summed residues
    ``Σ c_k b_kᵀ``. Each freed pair then goes, one at a time, to the pole of ``candidates`` (the
    stack) farther than 2π Δf from the model's poles that, with B and C from :func:`refit_residues`,
    leaves the least :func:`weighted_error`; a group keeps the member that does. The order is
    unchanged unless ``candidates`` runs out of such poles (or the model's modal coordinates become
    ill defined), when the pairs still free are left out.

    Parameters
    ----------
    system : control.StateSpace
        The model (the balanced truncation), stable.
    measured : list or dict of FrequencyResponse
        One response per excited input, on outputs of the model.
    candidates : control.StateSpace
        The model whose poles may take the freed pairs (the stacked column fits).
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines (default: all but 0 Hz).
    weights : dict of str to float, optional
        Input → factor on its residuals, positive.
    coherence_weighting : bool, optional
        Weight each line by its coherence.

    Returns
    -------
    control.StateSpace
        ``system`` itself where no two poles are within 2π Δf of each other (or its modal
        coordinates are ill defined); otherwise the re-seated model after :func:`refit_residues`.

    Raises
    ------
    InputError
        As :func:`weighted_error`; on ``candidates`` when not a ``control.StateSpace``.

    Examples
    --------
    A model holding the first mode of a two-story building twice, and the building's poles to
    choose from:

    >>> import control as ct, numpy as np, aseismic as asc
    >>> stiffness = asc.story_stiffness([100.0, 100.0])  # N/m; modes 0.984 and 2.575 Hz
    >>> plant = asc.ShearBuilding([1.0, 1.0], 0.004 * stiffness, stiffness).state_space()
    >>> f = np.linspace(0.2, 5.0, 97)  # Hz, 0.05 Hz apart
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 1]]
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "x2"), f, h, np.ones(h.shape))
    >>> poles = np.linalg.eigvals(plant.A)
    >>> first = poles[poles.imag > 0][np.argmin(np.abs(poles[poles.imag > 0]))]
    >>> block = [[first.real, -first.imag], [first.imag, first.real]]
    >>> twice = ct.ss(np.kron(np.eye(2), block), np.ones((4, 1)), np.ones((2, 4)), np.zeros((2, 1)),
    ...                inputs=["xg_dd"], outputs=["x1", "x2"])
    >>> from aseismic.identify.refit import reseat_unresolved_modes
    >>> reseated = reseat_unresolved_modes(twice, [measured], plant)
    >>> asc.modal_properties(reseated).frequency_hz.round(3).tolist()  # Hz: the building's two modes
    [0.984, 2.575]
    """
    if not isinstance(candidates, ct.StateSpace):
        raise InputError(f"must be a control.StateSpace, got {type(candidates).__name__}", field="candidates")
    lines = _lines(system, measured, band, weights, coherence_weighting)
    distance = 2 * np.pi * max((float(np.min(np.diff(line.s.imag))) for line in lines if line.s.size > 1),
                               default=0.0)
    modal = _Modal.of(system)
    if modal is None:
        return system
    groups = modal.groups_within(distance)
    if len(groups) == modal.pair_poles.size:
        return system
    inputs, outputs = system.input_labels, system.output_labels

    def fitted(model: _Modal) -> tuple[float, ct.StateSpace]:
        held = refit_residues(model.state_space(inputs, outputs), measured, band, weights, None, coherence_weighting)
        return weighted_error(held, measured, band, weights, coherence_weighting), held

    keep = [group[0] for group in groups]
    for g, group in enumerate(groups):
        if len(group) > 1:
            keep[g] = min(group, key=lambda k: fitted(modal.merged(groups, keep[:g] + [k] + keep[g + 1:]))[0])
    model = modal.merged(groups, keep)
    pool = np.linalg.eigvals(matrices(candidates)[0])
    pool = pool[pool.imag > 0]
    best = fitted(model)
    for _ in range(modal.pair_poles.size - len(groups)):
        free = [p for p in pool if np.min(np.abs(p - model.pair_poles)) >= distance]
        if not free:
            break
        best = min((fitted(model.with_pair(p)) for p in free), key=lambda trial: trial[0])
        model = _Modal.of(best[1])
        if model is None:
            break
    return best[1]


def refit(system: ct.StateSpace, measured, band=None, weights: dict | None = None, feedthrough=None,
          coherence_weighting: bool = True, candidates: ct.StateSpace | None = None) -> ct.StateSpace:
    """Both stages of the module: :func:`refit_residues`, then :func:`refine_modes` from its result
    (with ``candidates``, from the better of that and the re-seated start of
    :func:`reseat_unresolved_modes`).

    Parameters
    ----------
    system : control.StateSpace
        The model to refit (the balanced truncation), stable.
    measured : list or dict of FrequencyResponse
        One response per excited input, on outputs of the model.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines (default: all but 0 Hz).
    weights : dict of str to float, optional
        Input → factor on its residuals, positive.
    feedthrough : array_like of bool, optional
        The (outputs × inputs) entries of D refitted (default: the nonzero ones).
    coherence_weighting : bool, optional
        Weight each line by its coherence.
    candidates : control.StateSpace, optional
        The model whose poles may replace modes the lines cannot resolve (the stacked column
        fits): stage 2 then starts from whichever of stage 1's result and
        :func:`reseat_unresolved_modes`'s (after stage 1) has the smaller :func:`weighted_error`.

    Returns
    -------
    control.StateSpace
        The refitted model, in real modal form where stage 2 is kept.

    Raises
    ------
    InputError
        As :func:`weighted_error`; on ``feedthrough`` when not of D's shape; on ``candidates`` when
        not a ``control.StateSpace``.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> model = asc.stack([asc.controller_canonical(asc.fit_column(measured, 2))])
    >>> refitted = asc.refit(model, [measured])
    >>> refitted.nstates, asc.weighted_error(refitted, [measured]) < 1e-12
    (2, True)
    """
    held = refit_residues(system, measured, band, weights, feedthrough, coherence_weighting)
    if candidates is not None:
        reseated = reseat_unresolved_modes(system, measured, candidates, band, weights, coherence_weighting)
        if reseated is not system:
            reseated = refit_residues(reseated, measured, band, weights, feedthrough, coherence_weighting)
            held = min((held, reseated),
                       key=lambda model: weighted_error(model, measured, band, weights, coherence_weighting))
    return refine_modes(held, measured, band, weights, feedthrough, coherence_weighting)
