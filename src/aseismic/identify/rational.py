"""Rational fits of measured transfer functions (the seed's section 2.2.1).

Each transfer function of one input's column is modelled as ``N_i(s) / D(s)``: polynomials in the
Laplace variable with a chosen number of zeros (the degree of N_i) and poles (the degree of the
monic D), fitted by least squares on the jw axis. All outputs of the column share D (the seed's
"common denominator", adjusted there by hand). The fit is the Sanathanan-Koerner iteration: the
nonlinear error ``w_i (H_i - N_i / D)`` is replaced by the linear ``w_i (H_i D - N_i) / |D_prev|``
with D_prev from the previous pass, the numerator coefficients are eliminated per output by QR,
and the common D is solved for; unstable roots are reflected into the left half plane. A last pass
solves the numerators for the final poles, which is then the exact weighted least squares.

Weights: ``w = 1 / |H|`` makes the residual the error of ln H (1 dB = 0.115, 10 deg = 0.175), and
the coherence weighting multiplies it by ``sqrt(gamma^2 / (1 - gamma^2))``, the inverse of the
relative standard deviation of an H1 estimate (Bendat and Piersol), so badly measured lines count
little. ``fixed_zeros`` makes a numerator ``Z(s) N_i(s)`` with the roots of Z given: the CSI
option (:mod:`aseismic.identify.csi`). Powers are of ``s / w0`` with ``w0`` the top of the band,
which keeps the least-squares problems well scaled.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic import _validate
from aseismic.errors import IdentificationError, InputError, InputTypeError
from aseismic.measure.transfer import FrequencyResponse
from aseismic.signals import index

__all__ = ["ColumnFit", "column_error", "fit_column", "fit_lines", "line_weights"]

MAX_COHERENCE = 0.9999
"""Coherence is capped here in the weights, so that a perfect line does not take all the weight."""


@dataclasses.dataclass(frozen=True, eq=False)
class ColumnFit:
    """Fitted transfer functions of one ``input``'s column: ``N_i(s~) / D(s~)`` with ``s~ = s / scale``.

    ``denominator``: monic coefficients of D, highest power first (``numpy.poly`` order);
    ``numerators[i]``: coefficients of N_i, highest first, of degree at most that of D.

    Parameters
    ----------
    input : str
        The column's input.
    outputs : tuple of str
        The outputs, one numerator each.
    denominator : numpy.ndarray
        D's monic coefficients in ``s~``.
    numerators : tuple of numpy.ndarray
        N_i's coefficients in ``s~``.
    scale : float
        The frequency scale (rad/s) of ``s~ = s / scale``.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz) of the lines fitted.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> fit = asc.fit_column(measured, 2)
    >>> fit.outputs, asc.modal_properties(fit.poles).damping_ratio.round(4).tolist()
    (('x1', 'a1'), [0.02])
    """

    input: str
    outputs: tuple[str, ...]
    denominator: np.ndarray
    numerators: tuple[np.ndarray, ...]
    scale: float
    band: tuple[float, float]

    @property
    def poles(self) -> np.ndarray:
        """Poles (rad/s), sorted by magnitude."""
        roots = np.roots(self.denominator) * self.scale
        return roots[np.argsort(np.abs(roots))]

    def zeros(self, output: str) -> np.ndarray:
        """Zeros (rad/s) of the transfer function to ``output``."""
        return np.roots(np.trim_zeros(self.numerators[index(output, self.outputs, "output")], "f")) * self.scale

    def response(self, frequency) -> np.ndarray:
        """Complex response (outputs x frequencies) at ``frequency`` (Hz)."""
        s = 2j * np.pi * np.asarray(frequency, float) / self.scale
        d = np.polyval(self.denominator, s)
        return np.vstack([np.polyval(n, s) / d for n in self.numerators])


def fit_column(measured: FrequencyResponse, n_poles: int, zeros=None, band=None, fixed_zeros=None,
               coherence_weighting: bool = True, iterations: int = 40, tolerance: float = 1e-9) -> ColumnFit:
    """Fit every output of ``measured`` with ``n_poles`` common poles.

    ``zeros``: the numerator degree, one int for all outputs or a dict output → int (default
    ``n_poles - 1``: strictly proper); ``band``: (f_lo, f_hi) Hz of the lines used (default: all but
    0 Hz); ``fixed_zeros``: dict output → zeros (rad/s) that the numerator must contain (counted in
    ``zeros``); ``coherence_weighting``: weight each line by its coherence (see the module).

    Each output is ``H_i(s) ≈ N_i(s~) / D(s~)`` with one monic D of degree ``n_poles``, found by
    the module's Sanathanan–Koerner iteration (at most ``iterations`` passes, until D's coefficients
    change by less than ``tolerance``, relative), unstable roots reflected into the left half plane,
    and the numerators then solved for the final poles.

    Parameters
    ----------
    measured : FrequencyResponse
        The column's measured responses.
    n_poles : int
        The number of common poles, 1 to 200.
    zeros : int or dict of str to int, optional
        The numerator degrees, 0 to ``n_poles`` (default ``n_poles − 1``).
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines fitted.
    fixed_zeros : dict of str to array_like, optional
        Output → zeros (rad/s) its numerator must contain.
    coherence_weighting : bool, optional
        Weight each line by its coherence.
    iterations : int, optional
        The most passes of the iteration.
    tolerance : float, optional
        The relative change of D's coefficients that ends it.

    Returns
    -------
    ColumnFit
        The common denominator and the numerators.

    Raises
    ------
    InputError
        On ``measured`` when not a FrequencyResponse; on ``n_poles`` when out of range or when the
        band holds too few lines for the unknowns; on ``zeros``/``zeros.<output>``, ``fixed_zeros``
        or ``band`` when out of range, or when the band holds no line.
    IdentificationError
        On ``band`` when the response is zero at a line of it or the weights vanish there.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space()  # 1.59 Hz, ζ = 0.02
    >>> f = np.linspace(0.2, 5.0, 49)  # Hz
    >>> h = asc.frequency_response(plant, "xg_dd", f)[[0, 4]]  # to x1 (m per m/s²) and a1
    >>> measured = asc.FrequencyResponse("xg_dd", ("x1", "a1"), f, h, np.ones(h.shape))
    >>> fit = asc.fit_column(measured, 2)  # the oscillator's one pole pair
    >>> asc.modal_properties(fit.poles).frequency_hz.round(4).tolist()
    [1.5915]
    """
    if not isinstance(measured, FrequencyResponse):
        raise InputTypeError(f"must be a FrequencyResponse, got {type(measured).__name__}", field="measured")
    n = _validate.integer_in(n_poles, 1, 200, "n_poles")
    degrees = _numerator_degrees(measured.outputs, zeros, n)
    fixed = _fixed_roots(measured.outputs, fixed_zeros or {}, degrees)
    data, (lo, hi) = fit_lines(measured, band)
    points = data.frequency.size
    unknowns = n + max(degrees[o] - fixed[o].size + 1 for o in data.outputs)
    if 2 * points < unknowns:
        raise InputError(f"{n} poles need at least {(unknowns + 1) // 2} frequency points in the band "
                         f"({lo:g}-{hi:g} Hz); it has {points}", field="n_poles")
    if np.any(data.response == 0):
        raise IdentificationError("the measured response is zero at some line of the band", field="band")
    scale = 2.0 * np.pi * data.frequency[-1]
    s = 2j * np.pi * data.frequency / scale
    weights = line_weights(data, coherence_weighting)
    factors = {o: _polynomial(fixed[o] / scale) for o in data.outputs}
    free = {o: degrees[o] - fixed[o].size for o in data.outputs}
    denominator = _iterate(s, data.response, weights, n, [(factors[o], free[o]) for o in data.outputs],
                           iterations, tolerance)
    numerators = tuple(_numerator(s, h, w, denominator, factors[o], free[o])
                       for o, h, w in zip(data.outputs, data.response, weights))
    return ColumnFit(measured.input, data.outputs, denominator, numerators, scale, (lo, hi))


def _numerator_degrees(outputs, zeros, n_poles: int) -> dict[str, int]:
    if zeros is None:
        zeros = n_poles - 1
    if isinstance(zeros, dict):
        unknown = sorted(set(zeros) - set(outputs))
        if unknown:
            raise InputError(f"names outputs {unknown} that are not measured ({list(outputs)})", field="zeros")
        degrees = {o: zeros.get(o, n_poles - 1) for o in outputs}
    else:
        degrees = dict.fromkeys(outputs, zeros)
    for output, degree in degrees.items():
        _validate.integer_in(degree, 0, n_poles, f"zeros.{output}")
    return degrees


def _fixed_roots(outputs, fixed_zeros: dict, degrees: dict) -> dict[str, np.ndarray]:
    """Per output: the zeros (rad/s) its numerator must contain."""
    unknown = sorted(set(fixed_zeros) - set(outputs))
    if unknown:
        raise InputError(f"names outputs {unknown} that are not measured", field="fixed_zeros")
    roots = {}
    for output in outputs:
        values = np.asarray(fixed_zeros.get(output, []), complex).reshape(-1)
        if not np.all(np.isfinite(values)):
            raise InputError("must be finite", field=f"fixed_zeros.{output}")
        if values.size > degrees[output]:
            raise InputError(f"{values.size} fixed zeros exceed the {degrees[output]} zeros of {output!r}",
                             field="zeros")
        roots[output] = values
    return roots


def _band(band, frequency) -> tuple[float, float]:
    if band is None:
        return float(frequency[1] if frequency.size > 1 else frequency[0]), float(frequency[-1])
    try:
        lo, hi = (_validate.non_negative(v, "band") for v in band)
    except (TypeError, ValueError):
        raise InputError(f"must be a pair (f_lo, f_hi) in Hz, got {band!r}", field="band") from None
    if not lo < hi:
        raise InputError(f"must have f_lo < f_hi, got ({lo:g}, {hi:g})", field="band")
    return lo, hi


def fit_lines(measured: FrequencyResponse, band=None) -> tuple[FrequencyResponse, tuple[float, float]]:
    """The lines of ``measured`` a fit uses, those in ``band`` (Hz; default all but 0 Hz) above 0 Hz,
    and the band as (f_lo, f_hi)."""
    lo, hi = _band(band, measured.frequency)
    low = max(lo, np.nextafter(0.0, 1.0))
    if not np.any((measured.frequency >= low) & (measured.frequency <= hi)):
        raise InputError(f"has no lines of the {measured.input!r} test in {lo:g}-{hi:g} Hz", field="band")
    return measured.select(band=(low, hi)), (lo, hi)


def line_weights(data: FrequencyResponse, coherence_weighting: bool = True) -> np.ndarray:
    """Weights (outputs x lines) of the fit's residual ``w (H - model)``: ``1 / |H|`` times
    ``sqrt(gamma^2 / (1 - gamma^2))`` with coherence weighting (see the module)."""
    weights = 1.0 / np.abs(data.response)
    if coherence_weighting:
        gamma2 = np.minimum(data.coherence, MAX_COHERENCE)
        weights = weights * np.sqrt(gamma2 / (1.0 - gamma2))
    if not np.all(np.isfinite(weights)) or not np.any(weights > 0):
        raise IdentificationError("the weights vanish over the band (coherence zero everywhere?)", field="band")
    return weights


def column_error(fit: ColumnFit, measured: FrequencyResponse, coherence_weighting: bool = True) -> float:
    """The weighted squared error ``sum |w (H - N/D)|^2`` of ``fit`` on the lines of ``fit.band``.

    Parameters
    ----------
    fit : ColumnFit
        A fit of ``measured``'s column (its outputs, in its order).
    measured : FrequencyResponse
        The responses fitted.
    coherence_weighting : bool
        Weigh each line as :func:`line_weights` does (the fit's own weights).

    Returns
    -------
    float
        The error the fit minimizes (dimensionless: ``w`` scales by ``1/|H|``).

    Raises
    ------
    InputError
        ``measured`` is not the column ``fit`` was made from (field ``measured``).

    Examples
    --------
    >>> f = np.linspace(0.5, 10.0, 40)
    >>> h = 1.0 / (1.0 + 2j * np.pi * f / 20.0)
    >>> exact = FrequencyResponse("u", ("y",), f, h[None, :], np.full((1, f.size), 0.99))
    >>> column_error(fit_column(exact, 1, zeros=0), exact) < 1e-20
    True
    """
    if not isinstance(measured, FrequencyResponse) or measured.input != fit.input:
        raise InputError(f"must be the FrequencyResponse of input {fit.input!r} that was fitted", field="measured")
    data, _ = fit_lines(measured.select(outputs=fit.outputs), fit.band)
    residual = line_weights(data, coherence_weighting) * (data.response - fit.response(data.frequency))
    return float(np.sum(np.abs(residual) ** 2))


def _real(matrix: np.ndarray) -> np.ndarray:
    """Stack real and imaginary parts: a complex least-squares problem as a real one."""
    return np.concatenate([matrix.real, matrix.imag], axis=0)


def _polynomial(roots: np.ndarray) -> np.ndarray:
    """Real monic polynomial with ``roots`` (conjugate pairs), highest power first."""
    return np.real(np.poly(roots)) if roots.size else np.ones(1)


def _iterate(s, responses, weights, n, numerator_forms, iterations, tolerance) -> np.ndarray:
    """The common monic denominator (coefficients in s~) by Sanathanan-Koerner passes.

    ``numerator_forms``: per output, (fixed factor Z, number of free zeros)."""
    powers = np.vander(s, n + 1, increasing=True)  # s~^0 .. s~^n
    previous = np.ones(s.size)
    denominator = np.ones(n + 1)
    for _ in range(iterations):
        rows, rhs = [], []
        for (factor, free), h, w in zip(numerator_forms, responses, weights):
            scaled = w / np.abs(previous)
            basis = _real((scaled * np.polyval(factor, s))[:, None] * powers[:, : free + 1])
            q, _ = np.linalg.qr(basis)
            design = _real(-(scaled * h)[:, None] * powers[:, :n])
            target = _real(scaled * h * powers[:, n])
            rows.append(design - q @ (q.T @ design))
            rhs.append(target - q @ (q.T @ target))
        system = np.vstack(rows)
        norms = np.linalg.norm(system, axis=0)
        norms[norms == 0] = 1.0
        solution = np.linalg.lstsq(system / norms, np.concatenate(rhs), rcond=None)[0] / norms
        candidate = _stable(np.concatenate([[1.0], solution[::-1]]))
        change = np.max(np.abs(candidate - denominator)) / max(1.0, np.max(np.abs(candidate)))
        denominator = candidate
        previous = np.polyval(denominator, s)
        if change < tolerance:
            break
    return denominator


def _stable(denominator: np.ndarray) -> np.ndarray:
    """The monic polynomial with the roots of ``denominator`` reflected into the left half plane."""
    roots = np.roots(denominator)
    if roots.size == 0:
        return np.ones(1)
    roots = -np.abs(roots.real) + 1j * roots.imag
    roots[np.abs(roots.real) < 1e-12] -= 1e-9  # a pole on the axis has no finite balanced realization
    return np.real(np.poly(roots))


def _numerator(s, h, w, denominator, factor, free) -> np.ndarray:
    """Weighted least-squares numerator ``Z(s~) P(s~)`` of one output for the fixed denominator,
    highest power first, padded to the denominator's length."""
    basis = (w * np.polyval(factor, s) / np.polyval(denominator, s))[:, None] * np.vander(s, free + 1, increasing=True)
    coefficients = np.linalg.lstsq(_real(basis), _real(w * h), rcond=None)[0]
    full = np.polymul(factor, coefficients[::-1])
    return np.concatenate([np.zeros(len(denominator) - len(full)), full])
