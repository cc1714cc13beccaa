"""The frequency-domain identification of the seed's section 2.2.1, end to end.

Measured transfer functions, one :class:`~aseismic.measure.transfer.FrequencyResponse` per excited
input, are fitted column by column with common poles (:mod:`aseismic.identify.rational`), with the
CSI zeros on the force output of each command column when asked (:mod:`aseismic.identify.csi`),
realized in controller canonical form, stacked, and reduced by weighted balanced truncation
(:mod:`aseismic.identify.realize`); the reduced model is then refitted to the measurements
(:mod:`aseismic.identify.refit`: B and C with the poles held, then poles, B and C together),
unless ``refit=False``. :func:`response_errors` compares a model with measured (or
true) transfer functions wherever the coherence is high.
"""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np

from aseismic import _validate
from aseismic._blas import single_threaded_blas
from aseismic.errors import InputError
from aseismic.identify.csi import structure_poles
from aseismic.identify.rational import ColumnFit, column_error, fit_column
from aseismic.identify.realize import (
    balanced_reduction,
    controller_canonical,
    frequency_response,
    modal_properties,
    stack,
)
from aseismic.identify.refit import refit as refit_reduced
from aseismic.identify.refit import weighted_error
from aseismic.measure.transfer import HOLDS, FrequencyResponse, without_hold

__all__ = ["HOLD_EVIDENCE", "HOLD_OPTIONS", "CsiOption", "LinearIdentification", "identify_linear", "response_errors"]

HOLD_OPTIONS = ("auto", *HOLDS)
"""Per input: ``"none"`` or ``"zoh"`` say which it is; ``"auto"`` takes the hold the record states
(``FrequencyResponse.hold``), or where it states none lets the data decide (see
:data:`HOLD_EVIDENCE`; ``"none"`` for a response without a sample rate)."""

HOLD_EVIDENCE = 2.0
"""``hold="auto"`` on a record that does not state its hold: a column's data decide it where one
hold's column fit error is at most 1/HOLD_EVIDENCE times the other's. Where CSI fixes the force
zeros they did on every test measured (zoh/none error ratio 0.004-0.03 on zero-order-held tests,
8.5-3100 on analog-sampled ones); where the numerators are free (a ground column) a rational fit
absorbs much of half a sample into its zeros (0.80-0.99 on held 4-story tests, 0.99-7.7 on
analog ones): such a column takes the hold that the deciding columns agree on (one acquisition
records every test alike), or none. A rig richer than its model can pass its own lag for a hold
(chapter 4's analog records read 0.21 and 0.077), which is why a stated hold comes first
(docs/identification.md)."""


@dataclasses.dataclass(frozen=True)
class CsiOption:
    """Fix the zeros of command -> ``force`` at the structure's poles, for each input in
    ``inputs``; the structure has ``n_poles`` poles (default: the command column's poles minus one,
    the single actuator state of eq. 3.7).

    Parameters
    ----------
    force : str
        The measured force output (N).
    inputs : tuple of str
        The command inputs whose columns get the constraint.
    n_poles : int, optional
        The structure's number of poles (default: the command column's minus one).

    Examples
    --------
    >>> import aseismic as asc
    >>> asc.CsiOption("f", ("u",)).n_poles is None
    True
    """

    force: str
    inputs: tuple[str, ...]
    n_poles: int | None = None


@dataclasses.dataclass(frozen=True, eq=False)
class LinearIdentification:
    """What :func:`identify_linear` found: the measured responses and fits by input, the stacked
    (full) and reduced models, the structure poles used for CSI (rad/s; empty without it), and the
    balanced truncation before the refit (``truncated``; the same model as ``reduced`` without
    the refit). ``holds``: by input, the hold taken out of its measurement
    (:func:`~aseismic.measure.transfer.without_hold`); ``measured`` holds the responses without it,
    the estimates of H that the models were fitted to.

    Parameters
    ----------
    measured : dict of str to FrequencyResponse
        By input, the responses fitted (without their hold).
    fits : dict of str to ColumnFit
        By input, its column's rational fit.
    full : control.StateSpace
        The stacked model of every column.
    reduced : control.StateSpace
        The reduced (and refitted) model.
    structure_poles : numpy.ndarray
        The structure poles (rad/s) fixed as CSI zeros; empty without CSI.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz) of the fit.
    truncated : control.StateSpace, optional
        The balanced truncation before the refit.
    refit : bool, optional
        Whether ``reduced`` was refitted.
    holds : dict of str to str, optional
        By input, the hold taken out of its measurement.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> found = asc.identify_linear([measured], {"xg_dd": 2}, 2)
    >>> found.reduced.nstates, found.holds, round(found.modes()[0]["damping_ratio"], 4)
    (2, {'xg_dd': 'none'}, 0.02)
    """

    measured: dict[str, FrequencyResponse]
    fits: dict[str, ColumnFit]
    full: ct.StateSpace
    reduced: ct.StateSpace
    structure_poles: np.ndarray
    band: tuple[float, float]
    truncated: ct.StateSpace | None = None
    refit: bool = False
    holds: dict = dataclasses.field(default_factory=dict)

    def modes(self) -> list[dict]:
        """Natural frequency (Hz) and damping ratio of each mode of the reduced model."""
        frequencies, damping = modal_properties(self.reduced)
        return [{"frequency_hz": float(f), "damping_ratio": float(z)} for f, z in zip(frequencies, damping)]


def identify_linear(measured, n_poles: dict, order: int, zeros=None, weights: dict | None = None,
                    band=None, csi: CsiOption | None = None, refit: bool = True,
                    hold="auto") -> LinearIdentification:
    """Identify one MIMO model from ``measured`` responses (a list, or a dict by input).

    ``n_poles``: input → number of poles of its column; ``zeros``: input → numerator degree (an int,
    or a dict output → int; default n_poles - 1), or one int for all; ``order``: states of the reduced model;
    ``weights``: input → reduction weight; ``band``: (f_lo, f_hi) Hz of the fit; ``csi``: see
    :class:`CsiOption`; ``refit``: fit the truncated model to the measured responses over the band
    with the rational fits' weights, times ``weights`` per input (default; see
    :func:`~aseismic.identify.refit.refit`; the result is then in real modal form), or keep the
    plain balanced truncation; ``hold``: how each input reached the structure (one of
    :data:`HOLD_OPTIONS`, or a dict input → option; default ``"auto"``): a D/A converter's
    zero-order hold makes an H1 estimate read ``H`` delayed by half a sample, which a rational fit
    cannot represent and absorbs into its poles and zeros, most visibly at the deep command → force
    notches of CSI (see ``docs/identification.md``). BLAS runs on one thread throughout (its
    threads make these small least-squares problems several times slower on a few cores).

    The steps are the seed's: a rational fit per input column (:func:`fit_column`), the columns'
    controller canonical forms stacked (:func:`stack`), balanced truncation to ``order`` states
    (:func:`balanced_reduction`) and the refit (:func:`refit`).

    Parameters
    ----------
    measured : list or dict of FrequencyResponse
        One response per excited input (a dict by input, or a list).
    n_poles : dict of str to int
        Input → the number of poles of its column, 1 to 200.
    order : int
        The reduced model's number of states.
    zeros : int or dict, optional
        The numerator degrees: one int, or input → an int or a dict output → int.
    weights : dict of str to float, optional
        Input → its weight in the reduction and the refit, positive.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the fit.
    csi : CsiOption, optional
        The control–structure interaction constraint.
    refit : bool, optional
        Refit the truncated model to the measurements.
    hold : str or dict of str to str, optional
        One of :data:`HOLD_OPTIONS`, or input → option.

    Returns
    -------
    LinearIdentification
        The fits, the full, truncated and reduced models and the holds taken out.

    Raises
    ------
    InputError
        On ``n_poles``, ``order``, ``zeros``, ``weights``, ``band``, ``hold`` or ``csi.n_poles``
        (with the input's name appended where one input's value is at fault) when unusable or
        naming an input no test excites; on ``tests.<input>`` when the inputs' outputs differ.
    IdentificationError
        When a column cannot be fitted or the stacked model is not stable.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> found = asc.identify_linear([measured], {"xg_dd": 2}, order=2)
    >>> asc.modal_properties(found.reduced).frequency_hz.round(4).tolist()
    [1.5915]
    """
    with single_threaded_blas():
        return _identify(measured, n_poles, order, zeros, weights, band, csi, refit, hold)


def _identify(measured, n_poles, order, zeros, weights, band, csi, refit, hold) -> LinearIdentification:
    responses = _by_input(measured)
    holds = _hold_options(hold, responses)
    holds = {name: responses[name].hold if option == "auto" and responses[name].hold else option
             for name, option in holds.items()}  # a record's stated hold stands for "auto"
    outputs = next(iter(responses.values())).outputs
    for name, response in responses.items():
        if response.outputs != outputs:
            raise InputError(f"outputs {list(response.outputs)} differ from {list(outputs)}", field=f"tests.{name}")
    zeros = zeros if isinstance(zeros, dict) else dict.fromkeys(responses, zeros)
    _check_inputs(n_poles, responses, "n_poles")
    _check_inputs(zeros, responses, "zeros")
    candidates, fixed = {}, np.zeros(0, complex)
    for name, response in responses.items():
        fixed_zeros = None
        if csi is not None and name in csi.inputs:
            count = csi.n_poles if csi.n_poles is not None else n_poles[name] - 1
            fixed = structure_poles(response, csi.force, count, band)
            fixed_zeros = {csi.force: fixed}
        try:
            candidates[name] = _candidate_fits(response, holds[name], n_poles[name], zeros.get(name), band, fixed_zeros)
        except InputError as exc:
            if fixed_zeros is not None and exc.field == "zeros" and "fixed zeros" in exc.message:
                raise InputError(f"the {count} structure poles fixed as zeros of {name} -> {csi.force} exceed its "
                                 f"zeros ({exc.message}); lower the structure's poles or raise the zeros of {name}",
                                 field="csi.n_poles") from None
            raise exc.with_field(f"{exc.field}.{name}") from None
    holds = _choose_holds(holds, candidates)
    responses = {name: candidates[name][hold][0] for name, hold in holds.items()}
    fits = {name: candidates[name][hold][1] for name, hold in holds.items()}
    full = stack([controller_canonical(fit) for fit in fits.values()])
    if order > full.nstates:
        raise InputError(f"must not exceed the stacked order {full.nstates}, got {order}", field="order")
    truncated = balanced_reduction(full, order, weights)
    first = next(iter(fits.values()))
    if not refit:
        return LinearIdentification(responses, fits, full, truncated, fixed, first.band, truncated, False, holds)
    # The refit weighs the measurements by their own statistics only: the reduction weights say
    # which states the truncation keeps, and the data then say what those states are. Where the
    # weights are unequal, the truncation with equal weights is refitted too, and the model that
    # fits the measurements better is kept (unequal weights can make the truncation keep a
    # compromise of the stacked duplicates, or a spurious mode, that the refit cannot move back).
    reduced = refit_reduced(truncated, responses, first.band, candidates=full)
    if weights and any(float(w) != 1.0 for w in weights.values()):
        plain = balanced_reduction(full, order)
        other = refit_reduced(plain, responses, first.band, candidates=full)
        if weighted_error(other, responses, first.band) < weighted_error(reduced, responses, first.band):
            truncated, reduced = plain, other
    return LinearIdentification(responses, fits, full, reduced, fixed, first.band, truncated, True, holds)


def _hold_options(hold, responses: dict) -> dict[str, str]:
    """One of :data:`HOLD_OPTIONS` per input, from one option or a dict input → option."""
    options = hold if isinstance(hold, dict) else dict.fromkeys(responses, hold)
    _check_inputs(options, responses, "hold")
    resolved = {}
    for name in responses:
        value = options.get(name, "auto")
        field = f"hold.{name}" if isinstance(hold, dict) else "hold"
        if value not in HOLD_OPTIONS:
            raise InputError(f"must be one of {list(HOLD_OPTIONS)}, got {value!r}", field=field)
        if value == "zoh" and responses[name].fs is None:
            raise InputError(f"needs the sample rate of the {name!r} estimate (FrequencyResponse.fs); it has none",
                             field=field)
        resolved[name] = value
    return resolved


def _candidate_fits(response: FrequencyResponse, option: str, n_poles: int, zeros, band,
                    fixed_zeros) -> dict[str, tuple[FrequencyResponse, ColumnFit, float]]:
    """By hold (``option``'s, or with ``"auto"`` each of
    :data:`~aseismic.measure.transfer.HOLDS` where the response has a sample rate): the response
    without it, its column fit and the fit's error."""
    holds = (option,) if option != "auto" else HOLDS if response.fs is not None else ("none",)
    found = {}
    for hold in holds:
        data = without_hold(response, hold)
        column = fit_column(data, n_poles, zeros, band, fixed_zeros)
        found[hold] = (data, column, column_error(column, data))
    return found


def _choose_holds(options: dict[str, str], candidates: dict) -> dict[str, str]:
    """The hold of each input: as given, or with ``"auto"`` as its data decide it, or as the
    deciding columns (and the given holds) agree, or none (see :data:`HOLD_EVIDENCE`)."""
    evidence = {name: fits["zoh"][2] / fits["none"][2] for name, fits in candidates.items() if len(fits) == 2}
    decided = {name: "zoh" if ratio < 1.0 else "none" for name, ratio in evidence.items()
               if max(ratio, 1.0 / ratio) >= HOLD_EVIDENCE}
    known = {*decided.values(), *(option for option in options.values() if option != "auto")}
    agreed = known.pop() if len(known) == 1 else "none"
    return {name: option if option != "auto" else decided.get(name, agreed if name in evidence else "none")
            for name, option in options.items()}


def _by_input(measured) -> dict[str, FrequencyResponse]:
    items = list(measured.values()) if isinstance(measured, dict) else list(measured)
    if not items or not all(isinstance(item, FrequencyResponse) for item in items):
        raise InputError("must be FrequencyResponse objects, one per excited input", field="measured")
    responses = {item.input: item for item in items}
    if len(responses) != len(items):
        raise InputError("two tests excite the same input", field="measured")
    return responses


def _check_inputs(table: dict, responses: dict, field: str) -> None:
    unknown = sorted(set(table) - set(responses))
    if unknown:
        raise InputError(f"names inputs {unknown} that no test excites ({sorted(responses)})", field=field)
    if field == "n_poles":
        missing = sorted(set(responses) - set(table))
        if missing:
            raise InputError(f"gives no number of poles for input(s) {missing}", field=field)


def response_errors(model: ct.StateSpace, reference: FrequencyResponse, band=None, threshold: float = 0.9,
                    truth: ct.StateSpace | None = None) -> dict[str, dict]:
    """Per output: the largest magnitude (dB) and phase (degrees) differences between ``model`` and
    the measured ``reference`` (or the ``truth`` model's responses, on the same lines) over
    ``band``, on the lines whose measured coherence exceeds ``threshold``, and how many lines.

    Parameters
    ----------
    model : control.StateSpace
        The identified model.
    reference : FrequencyResponse
        The measured responses of one input.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines compared (default: all).
    threshold : float, optional
        The coherence a line must exceed.
    truth : control.StateSpace, optional
        A model to compare with instead of the measurements.

    Returns
    -------
    dict of str to dict
        Output → ``{"max_magnitude_db", "max_phase_deg", "lines"}``.

    Raises
    ------
    InputError
        On ``threshold`` when not finite; on a name the model lacks.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> found = asc.identify_linear([measured], {"xg_dd": 2}, 2)
    >>> errors = asc.response_errors(found.reduced, measured)
    >>> errors["a1"]["lines"], errors["a1"]["max_magnitude_db"] < 1e-6
    (49, True)
    """
    limit = _validate.finite_number(threshold, "threshold")
    data = reference.select(band=band) if band is not None else reference
    outputs = list(data.outputs)
    predicted = frequency_response(model[outputs, :], data.input, data.frequency)
    target = data.response if truth is None else frequency_response(truth[outputs, :], data.input, data.frequency)
    errors = {}
    for i, output in enumerate(outputs):
        lines = data.coherence[i] > limit
        ratio = predicted[i, lines] / target[i, lines]
        errors[output] = {
            "max_magnitude_db": float(np.max(np.abs(20 * np.log10(np.abs(ratio))), initial=0.0)),
            "max_phase_deg": float(np.max(np.abs(np.angle(ratio, deg=True)), initial=0.0)),
            "lines": int(lines.sum()),
        }
    return errors
