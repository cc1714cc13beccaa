"""Experimental transfer functions: the H1 estimate of the seed's eqs. 2.1-2.9.

The record is cut into M segments of N samples (optionally overlapping), each is multiplied by a
Hanning window (eq. 2.1) and transformed; the auto- and cross-spectral densities are averaged over
the segments (eqs. 2.7-2.8) and ``H = S_uy / S_uu`` (eq. 2.9), with the ordinary coherence
``|S_uy|^2 / (S_uu S_yy)``. The spectral densities are scipy.signal's ``csd`` and ``welch`` (one
call for all output channels). One input is excited per test, as the seed does.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.signal

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError
from aseismic.measured import TestRecord
from aseismic.signals import index

__all__ = ["HOLDS", "FrequencyResponse", "estimate_transfer", "hold_factor", "segment_length", "without_hold"]

HOLDS = ("none", "zoh")
"""How a test's input reached the structure, as its H1 estimate reads it: ``"none"``, a signal
sampled like the outputs (a transducer's, through the same anti-aliasing filters: the estimate
reads H); ``"zoh"``, a converter's output held between samples (a D/A converter playing the
recorded sequence: the estimate reads H times :func:`hold_factor`)."""


@dataclasses.dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Transfer functions from one ``input`` to several ``outputs`` at ``frequency`` (Hz):
    ``response[i]`` (complex, SI units of output i per unit input) and ``coherence[i]`` in [0, 1].
    ``window``: the segments' window of an estimate (``"hann"`` for :func:`estimate_transfer`'s),
    whose leakage a fit can model (:mod:`aseismic.identify.leakage`); None for responses known
    exactly or measured otherwise. ``fs``: the sample rate (Hz) of the record it was estimated
    from (None for responses known exactly), which an input's hold needs (:func:`without_hold`).
    ``hold``: the hold of the input (one of :data:`HOLDS`) where its record says it (the excited
    channel's ``hold`` attribute in ``TestRecord.calibration``), None where it does not.

    Parameters
    ----------
    input : str
        The input's name.
    outputs : tuple of str
        The outputs' names.
    frequency : numpy.ndarray, shape (frequencies,)
        The frequencies (Hz).
    response : numpy.ndarray of complex, shape (outputs, frequencies)
        H, in SI units of each output per unit input.
    coherence : numpy.ndarray, shape (outputs, frequencies)
        The coherence, in [0, 1].
    averages : int, optional
        The number of segments averaged.
    window : str, optional
        The segments' window (``"hann"``), or None.
    fs : float, optional
        The sample rate (Hz) of the record estimated from, or None.
    hold : str, optional
        The input's hold, one of :data:`HOLDS`, or None.

    Raises
    ------
    InputError
        On ``frequency`` when not finite, ``response`` or ``coherence`` when not (outputs ×
        frequencies), ``hold`` when unknown.

    Examples
    --------
    >>> import numpy as np
    >>> h = FrequencyResponse("u", ("y",), np.array([1.0, 2.0]), np.array([[2.0, 1.0j]]), np.ones((1, 2)))
    >>> h["y"].tolist(), h.select(band=(1.5, 3.0)).frequency.tolist()
    ([(2+0j), 1j], [2.0])
    """

    input: str
    outputs: tuple[str, ...]
    frequency: np.ndarray
    response: np.ndarray
    coherence: np.ndarray
    averages: int = 1
    window: str | None = None
    fs: float | None = None
    hold: str | None = None

    def __post_init__(self):
        f = _validate.finite_array(self.frequency, "frequency", ndim=1)
        shape = (len(self.outputs), f.size)
        for key in ("response", "coherence"):
            value = np.asarray(getattr(self, key))
            if value.shape != shape:
                raise InputError(f"must have shape {shape} (outputs x frequencies), got {value.shape}", field=key)
            object.__setattr__(self, key, value)
        object.__setattr__(self, "outputs", tuple(self.outputs))
        object.__setattr__(self, "frequency", f)
        if self.hold is not None and self.hold not in HOLDS:
            raise InputError(f"must be one of {list(HOLDS)} or None, got {self.hold!r}", field="hold")

    def index(self, output: str) -> int:
        return index(output, self.outputs, "outputs")

    def __getitem__(self, output: str) -> np.ndarray:
        return self.response[self.index(output)]

    def select(self, outputs=None, band=None) -> "FrequencyResponse":
        """The same estimate restricted to ``outputs`` and to frequencies within ``band`` (Hz)."""
        rows = [self.index(name) for name in (outputs or self.outputs)]
        keep = np.ones(self.frequency.size, bool)
        if band is not None:
            keep = (self.frequency >= band[0]) & (self.frequency <= band[1])
        return FrequencyResponse(self.input, tuple(self.outputs[r] for r in rows), self.frequency[keep],
                                 self.response[np.ix_(rows, keep)], self.coherence[np.ix_(rows, keep)],
                                 self.averages, self.window, self.fs, self.hold)


def segment_length(samples: int, averages: int, overlap: float = 0.0) -> int:
    """Samples per segment so that ``averages`` segments overlapping by the fraction ``overlap``
    cover ``samples``: ``N = floor(samples / (1 + (M − 1)(1 − overlap)))``.

    Parameters
    ----------
    samples : int
        The record's length (samples).
    averages : int
        M, the number of segments, 1 to 10**6.
    overlap : float, optional
        The fraction of a segment shared by consecutive segments, in [0, 1).

    Returns
    -------
    int
        N, samples per segment.

    Raises
    ------
    InputError
        On ``averages`` or ``overlap`` when out of range.

    Examples
    --------
    >>> segment_length(4096, 8), segment_length(4096, 8, overlap=0.5)
    (512, 910)
    """
    m = _validate.integer_in(averages, 1, 10**6, "averages")
    r = _overlap(overlap)
    return int(samples // (1.0 + (m - 1) * (1.0 - r)))


def estimate_transfer(record: TestRecord, outputs=None, averages: int | None = None, segment: int | None = None,
                      overlap: float = 0.0, exclude=None) -> FrequencyResponse:
    """H1 estimates from ``record.excited`` to each of ``outputs`` (default: every other channel).

    Give ``averages`` (M; the segment length follows from the record length) or ``segment`` (N
    samples per segment; M follows). ``overlap`` is the fraction shared by consecutive segments.
    ``exclude``: boolean mask of samples to leave out (faults, :mod:`aseismic.measure.faults`):
    the segments keep their length, and are laid out anew in each stretch between excluded
    samples, so fewer of them are averaged (the result's ``averages``).

    The estimates are ``H1 = S_uy / S_uu`` and ``γ² = |S_uy|² / (S_uu S_yy)``, from Welch averages of
    Hann-windowed segments (without detrending); lines where the input or an output has no power
    read 0.

    Parameters
    ----------
    record : TestRecord
        The test, with its ``excited`` input channel.
    outputs : sequence of str, optional
        The output channels (default: every channel but the excited one).
    averages : int, optional
        M, the number of segments (give this or ``segment``).
    segment : int, optional
        N, samples per segment, at least 8.
    overlap : float, optional
        The fraction of a segment shared by consecutive segments, in [0, 1).
    exclude : array_like of bool, optional
        The samples to leave out, one per sample of the record.

    Returns
    -------
    FrequencyResponse
        H1 and coherence on the grid ``k fs / N`` (Hz), with the number of segments averaged, the
        window ``"hann"``, the record's ``fs`` and its input's stated hold.

    Raises
    ------
    InputError
        On ``record`` when not a TestRecord; on ``tests.<name>.excited`` when it names no input; on
        ``averages`` or ``segment`` when neither or both are given or the record is shorter than a
        segment; on ``tests.<name>.<channel>`` when the input has no power; on a channel name that
        the record lacks.

    Examples
    --------
    >>> import numpy as np
    >>> u = np.random.default_rng(0).standard_normal(4096)
    >>> record = TestRecord("gain", 100.0, "u", {"u": u, "y": 2.0 * u})  # Hz; y = 2 u
    >>> h = estimate_transfer(record, averages=8)
    >>> h.outputs, h.averages, bool(np.allclose(h["y"][1:], 2.0)), float(h.coherence[0, 1:].min().round(6))
    (('y',), 8, True, 1.0)
    """
    if not isinstance(record, TestRecord):
        raise InputTypeError(f"must be a TestRecord, got {type(record).__name__}", field="record")
    if not record.excited:
        raise InputError("names no excited input", field=f"tests.{record.name}.excited")
    names = tuple(outputs) if outputs is not None else tuple(k for k in record.channels if k != record.excited)
    for name in names:
        record[name]
    r = _overlap(overlap)
    n = len(record)
    if (averages is None) == (segment is None):
        raise InputError("give exactly one of averages and segment", field="averages")
    if segment is None:
        m = _validate.integer_in(averages, 1, 10**6, "averages")
        length = segment_length(n, m, r)
    else:
        length = _validate.integer_in(segment, 8, 2**31, "segment")
    if length < 8 or length > n:
        raise InputError(f"test {record.name!r} has fewer samples than one averaging segment: {n} samples "
                         f"for segments of {max(length, 8)}{f' ({averages} averages)' if segment is None else ''}",
                         field="averages" if segment is None else "segment")
    step = length - int(round(r * length))
    u = record[record.excited]
    y = np.vstack([record[name] for name in names])
    options = dict(fs=record.fs, window="hann", nperseg=length, noverlap=length - step, detrend=False)
    spans = _spans(exclude, n, length, record.name)
    count, s_uu, s_uy, s_yy = 0, 0.0, 0.0, 0.0
    for start, stop in spans:  # each stretch's Welch average, weighted by its number of segments
        segments = 1 + (stop - start - length) // step
        frequency, p_uu = scipy.signal.welch(u[start:stop], **options)
        _, p_uy = scipy.signal.csd(u[start:stop], y[:, start:stop], **options)
        _, p_yy = scipy.signal.welch(y[:, start:stop], **options)
        s_uu, s_uy, s_yy = s_uu + segments * p_uu, s_uy + segments * p_uy, s_yy + segments * p_yy
        count += segments
    s_uu, s_uy, s_yy = s_uu / count, s_uy / count, s_yy / count
    with np.errstate(divide="ignore", invalid="ignore"):
        h = s_uy / s_uu
        coherence = np.abs(s_uy) ** 2 / (s_uu * s_yy)
    valid = (s_uu > 0) & np.all(s_yy > 0, axis=0)
    if not np.any(valid[1:]):
        raise InputError("has no power at any frequency", field=f"tests.{record.name}.{record.excited}")
    h, coherence = np.where(valid, h, 0.0), np.where(valid, np.clip(coherence, 0.0, 1.0), 0.0)
    hold = record.calibration.get(record.excited, {}).get("hold")
    if hold is not None and hold not in HOLDS:
        raise InputError(f"must be one of {list(HOLDS)}, got {hold!r}",
                         field=f"tests.{record.name}.{record.excited}.hold")
    return FrequencyResponse(record.excited, names, frequency, h, coherence, int(count), "hann", record.fs, hold)


def hold_factor(frequency, fs: float) -> np.ndarray:
    """What a zero-order hold at ``fs`` (Hz) multiplies a transfer function by at ``frequency`` (Hz).

    A system driven by a D/A converter that holds each recorded input sample for ``T = 1/fs``, its
    outputs sampled at the same instants, has the discrete transfer function of its zero-order-hold
    equivalent; below the Nyquist frequency, and for a system small at the images ``f ± k fs``, it is

        H_zoh(jw) = H(jw) (1 - exp(-jwT)) / (jwT) = H(jw) exp(-jwT/2) sinc(wT/2),

    a delay of half a sample with a droop of ``sinc`` (-0.03 dB and -10.8° at 60 Hz for 1 kHz).

    Parameters
    ----------
    frequency : array_like
        Frequencies (Hz).
    fs : float
        The converter's sample rate (Hz).

    Returns
    -------
    numpy.ndarray
        The complex factor at each frequency.

    Raises
    ------
    InputError
        A non-positive ``fs`` or non-finite frequencies.

    Examples
    --------
    >>> z = hold_factor([0.0, 60.0], 1000.0)
    >>> round(float(abs(z[0])), 6), round(float(np.angle(z[1], deg=True)), 2)
    (1.0, -10.8)
    """
    f = _validate.finite_array(frequency, "frequency", ndim=1)
    period = 1.0 / _validate.positive(fs, "fs")
    return np.exp(-1j * np.pi * f * period) * np.sinc(f * period)


def without_hold(measured: FrequencyResponse, hold: str) -> FrequencyResponse:
    """``measured`` with its input's ``hold`` (one of :data:`HOLDS`) taken out: the estimate of H.

    Parameters
    ----------
    measured : FrequencyResponse
        An estimate whose ``fs`` is known (``"none"`` needs none).
    hold : str
        ``"none"`` (``measured`` as it is) or ``"zoh"`` (divided by :func:`hold_factor` at
        ``measured.fs``); the coherence is unchanged.

    Returns
    -------
    FrequencyResponse
        The estimate of the transfer functions without the hold.

    Raises
    ------
    InputError
        An unknown ``hold`` (field ``hold``), or ``"zoh"`` on a response without a sample rate.

    Examples
    --------
    >>> f = np.array([1.0, 10.0])
    >>> held = FrequencyResponse("u", ("f",), f, hold_factor(f, 100.0)[None, :], np.ones((1, 2)), fs=100.0)
    >>> np.allclose(without_hold(held, "zoh").response, 1.0)
    True
    """
    if hold not in HOLDS:
        raise InputError(f"must be one of {list(HOLDS)}, got {hold!r}", field="hold")
    if hold == "none":
        return measured
    if measured.fs is None:
        raise InputError(f"needs the sample rate of the {measured.input!r} estimate (FrequencyResponse.fs); "
                         "it has none", field="hold")
    factor = hold_factor(measured.frequency, measured.fs)
    return dataclasses.replace(measured, response=measured.response / factor[None, :])


def _spans(exclude, n: int, length: int, name: str) -> list[tuple[int, int]]:
    """The stretches (start, stop) without excluded samples that hold at least one segment."""
    if exclude is None:
        return [(0, n)]
    mask = np.asarray(exclude, bool).reshape(-1)
    if mask.size != n:
        raise InputError(f"must have one entry per sample ({n}), got {mask.size}", field="exclude")
    spans = []
    keep = ~mask
    index = np.flatnonzero(np.diff(np.concatenate([[False], keep, [False]]).astype(np.int8)))
    for start, stop in zip(index[::2], index[1::2]):
        if stop - start >= length:
            spans.append((int(start), int(stop)))
    if not spans:
        raise InputError(f"test {name!r}: the samples left out (faults) leave no stretch of one averaging "
                         f"segment ({length} samples)", field=f"tests.{name}")
    return spans


def _overlap(overlap) -> float:
    value = _validate.non_negative(overlap, "overlap")
    if value >= 1.0:
        raise InputError(f"must be below 1, got {value:g}", field="overlap")
    return value
