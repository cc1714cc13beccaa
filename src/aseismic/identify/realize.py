"""State-space models from rational fits (the seed's eqs. 2.11-2.15).

- :func:`controller_canonical`: one input's column ``N_i / D`` as a single-input system in
  controller canonical form (eqs. 2.11-2.12). The companion form is built in the scaled variable
  ``s~ = s / w0`` of the fit and mapped back by ``A = w0 A~``, ``B = w0 B~``, which keeps its
  entries of order one.
- :func:`stack`: the columns side by side with their states stacked (eqs. 2.13-2.14). The result
  is not minimal: every column carries its own copy of the building's modes.
- :func:`balanced_reduction`: a balanced realization truncated to ``order`` states (Moore 1981,
  square-root method of SLICOT AB09AD through python-control), with per-input weights: the B
  column of each input is multiplied by its weight before balancing and divided after, so a
  heavier input's transfer functions survive the truncation more closely. The weights act on
  columns first normalized to a unit Hankel norm: inputs in different units (a ground
  acceleration in m/s², a command in m) then count alike at weight 1, where the raw units would
  let the larger column decide alone what is kept.
- :func:`frequency_response`: a model's response from one named input (by
  :func:`aseismic.linear_systems.resolvent_response`); :func:`modal_properties` (natural
  frequencies and damping ratios of a model's poles) is :func:`aseismic.linear_systems.modal_properties`.
"""

from __future__ import annotations

import control as ct
import numpy as np
import scipy.linalg

from aseismic import _validate
from aseismic.errors import IdentificationError, InputError
from aseismic.identify.rational import ColumnFit
from aseismic.linear_systems import matrices, modal_properties, resolvent_response
from aseismic.signals import index

__all__ = ["balanced_reduction", "controller_canonical", "frequency_response", "modal_properties", "stack"]


def controller_canonical(fit: ColumnFit) -> ct.StateSpace:
    """The column ``fit`` as a named single-input ``StateSpace`` in controller canonical form.

    With ``D(s~) = s~ⁿ + a_(n−1) s~ⁿ⁻¹ + … + a_0``, A has ones on its superdiagonal and
    ``−a_0 … −a_(n−1)`` in its last row, ``B = e_n``; C holds each numerator's remainder modulo D and
    D its quotient; A and B are scaled by ``fit.scale`` to act in s.

    Parameters
    ----------
    fit : ColumnFit
        A column's rational fit.

    Returns
    -------
    control.StateSpace
        Input ``fit.input``, outputs ``fit.outputs``, states ``<input>.q1 …``.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> column = asc.controller_canonical(asc.fit_column(measured, 2))
    >>> column.input_labels, column.output_labels, column.state_labels
    (['xg_dd'], ['x1', 'a1'], ['xg_dd.q1', 'xg_dd.q2'])
    """
    denominator = np.asarray(fit.denominator, float)
    n = denominator.size - 1
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = -denominator[:0:-1]  # -a_0 .. -a_{n-1}
    b = np.zeros((n, 1))
    b[-1, 0] = 1.0
    c = np.zeros((len(fit.outputs), n))
    d = np.zeros((len(fit.outputs), 1))
    for row, numerator in enumerate(fit.numerators):
        quotient, remainder = np.polydiv(numerator, denominator)
        d[row, 0] = quotient[-1] if quotient.size else 0.0
        remainder = np.concatenate([np.zeros(n - remainder.size), remainder])[-n:]
        c[row] = remainder[::-1]
    states = [f"{fit.input}.q{k + 1}" for k in range(n)]
    return ct.ss(fit.scale * a, fit.scale * b, c, d, inputs=[fit.input], outputs=list(fit.outputs), states=states)


def stack(columns) -> ct.StateSpace:
    """Stack single-input column models with the same outputs into one MIMO model (eqs. 2.13-2.14):
    ``A = diag(A_j)``, ``B = diag(B_j)``, ``C = [C_1 … C_m]``, ``D = [D_1 … D_m]``.

    Parameters
    ----------
    columns : iterable of control.StateSpace
        The column models, each with its own inputs and all with the same outputs.

    Returns
    -------
    control.StateSpace
        The inputs of every column, in order; the common outputs; the columns' states.

    Raises
    ------
    InputError
        On ``columns`` when empty, when the outputs differ or an input repeats.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> model = asc.stack([asc.controller_canonical(asc.fit_column(measured, 2))])
    >>> model.input_labels, model.nstates
    (['xg_dd'], 2)
    """
    columns = list(columns)
    if not columns:
        raise InputError("needs at least one column", field="columns")
    outputs = list(columns[0].output_labels)
    inputs = []
    for column in columns:
        if list(column.output_labels) != outputs:
            raise InputError(f"outputs {list(column.output_labels)} differ from {outputs}", field="columns")
        inputs += list(column.input_labels)
    if len(set(inputs)) != len(inputs):
        raise InputError(f"inputs repeat: {inputs}", field="columns")
    a = _block_diagonal([np.asarray(c.A, float) for c in columns])
    b = _block_diagonal([np.asarray(c.B, float) for c in columns])
    c = np.hstack([np.asarray(col.C, float) for col in columns])
    d = np.hstack([np.asarray(col.D, float) for col in columns])
    states = [label for column in columns for label in column.state_labels]
    return ct.ss(a, b, c, d, inputs=inputs, outputs=outputs, states=states)


def _block_diagonal(blocks) -> np.ndarray:
    rows = sum(m.shape[0] for m in blocks)
    cols = sum(m.shape[1] for m in blocks)
    out = np.zeros((rows, cols))
    r = c = 0
    for m in blocks:
        out[r : r + m.shape[0], c : c + m.shape[1]] = m
        r, c = r + m.shape[0], c + m.shape[1]
    return out


def balanced_reduction(system: ct.StateSpace, order: int, weights: dict | None = None) -> ct.StateSpace:
    """Balanced truncation of the stable ``system`` to ``order`` states, with ``weights`` (input name
    → weight > 0, default 1) on the columns normalized to unit Hankel norm. Returns a named
    ``StateSpace`` (states ``q1..``).

    Each column of B is scaled by its weight over its Hankel norm, the scaled system truncated in
    balanced coordinates (``control.balred``), and the scaling undone on the reduced B.

    Parameters
    ----------
    system : control.StateSpace
        A stable model.
    order : int
        The reduced model's number of states, 1 to ``system.nstates``.
    weights : dict of str to float, optional
        Input → its weight, positive.

    Returns
    -------
    control.StateSpace
        The reduced model, with the system's input and output names.

    Raises
    ------
    InputError
        On ``order`` when out of range; on ``weights`` or ``weights.<name>`` for an unknown input or
        a weight that is not positive.
    IdentificationError
        On ``poles`` when the system is not stable.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> model = asc.stack([asc.controller_canonical(asc.fit_column(measured, 2))])
    >>> asc.balanced_reduction(model, 2).state_labels
    ['q1', 'q2']
    """
    n = system.nstates
    k = _validate.integer_in(order, 1, 10**6, "order")
    if k > n:
        raise InputError(f"must not exceed the stacked order {n}, got {k}", field="order")
    inputs = list(system.input_labels)
    scale = np.ones(len(inputs))
    for name, value in (weights or {}).items():
        scale[index(name, inputs, "weights")] = _validate.positive(value, f"weights.{name}")
    if np.max(np.linalg.eigvals(np.asarray(system.A, float)).real) >= 0:
        raise IdentificationError("the stacked model is not stable; balanced reduction needs a stable model",
                                  field="poles")
    scale = scale / _hankel_norms(system)
    weighted = ct.ss(system.A, np.asarray(system.B) * scale, system.C, system.D)
    reduced = ct.balred(weighted, k, method="truncate")
    return ct.ss(reduced.A, np.asarray(reduced.B) / scale, reduced.C, reduced.D, inputs=inputs,
                 outputs=list(system.output_labels), states=[f"q{i + 1}" for i in range(reduced.nstates)])


def _hankel_norms(system: ct.StateSpace) -> np.ndarray:
    """The Hankel norm (largest Hankel singular value) of each input's column."""
    a, b, c = (np.asarray(m, float) for m in (system.A, system.B, system.C))
    observability = scipy.linalg.solve_continuous_lyapunov(a.T, -c.T @ c)
    norms = []
    for j in range(system.ninputs):
        controllability = scipy.linalg.solve_continuous_lyapunov(a, -np.outer(b[:, j], b[:, j]))
        # The largest eigenvalue of Wc Wo is the squared norm; rounding leaves the zero ones (a column
        # that does not reach every state) slightly negative or complex, which the max ignores.
        largest = float(np.max(np.linalg.eigvals(controllability @ observability).real))
        norms.append(np.sqrt(largest) if largest > 0 else 1.0)
    return np.array(norms)


def frequency_response(system: ct.StateSpace, input: str, frequency) -> np.ndarray:
    """Complex responses (outputs x frequencies) of ``system`` from ``input`` at ``frequency`` (Hz):
    ``H(j 2π f) = C (j 2π f I − A)⁻¹ b + d``.

    Parameters
    ----------
    system : control.StateSpace
        A continuous system.
    input : str
        The input.
    frequency : array_like of float
        The frequencies (Hz).

    Returns
    -------
    numpy.ndarray of complex, shape (outputs, frequencies)
        The responses, in each output's unit per unit input.

    Raises
    ------
    InputError
        On ``input`` when not an input of the system.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()
    >>> round(float(abs(asc.frequency_response(plant, "xg_dd", [0.0])[0, 0])), 6)  # x1 / ẍg at 0 Hz: m / k (s²)
    0.01
    """
    j = index(input, system.input_labels, "input")
    a, b, c, d = matrices(system)
    return resolvent_response(a, b[:, j], c, d[:, j], 2j * np.pi * np.asarray(frequency, float))
