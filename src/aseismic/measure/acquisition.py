"""Data-acquisition effects of the seed's section 2.1.1 and its acquisition chain (2.1.3).

An analog signal is represented by samples at a fine rate ``analog_fs``; :func:`acquire` passes
every channel through the same anti-aliasing low-pass (an elliptic filter like the seed's Syminex
XFM82: 0.001 dB pass-band ripple, 90 dB stop band), samples it at ``fs`` and quantizes it to
``bits`` over each channel's range. Channels are held simultaneously (sample-and-hold, the seed's
choice) unless ``skew`` > 0: a multiplexed converter reads channel k ``k * skew`` seconds after
channel 0, which puts a phase bias of ``360 f skew`` degrees per channel step into every measured
transfer function (:func:`multiplex_phase_bias`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.signal

from aseismic import _validate
from aseismic.errors import InputError

__all__ = ["AntiAliasFilter", "acquire", "dynamic_range_db", "multiplex_phase_bias", "quantize"]


def quantize(signal, full_scale: float, bits: int | None = None, levels: int | None = None) -> np.ndarray:
    """``signal`` rounded to one of ``levels`` (or ``2**bits``) equally spaced values spanning
    ``[-full_scale, full_scale]`` (a mid-rise converter: each value stands for the centre of its
    step ``2 full_scale / levels``); values outside the range are clipped to the end levels:
    ``q(x) = −F + (clip(floor((x + F) / Δ), 0, L − 1) + ½) Δ`` with ``Δ = 2 F / L``.

    Parameters
    ----------
    signal : array_like of float
        The values, in any unit (that of ``full_scale``).
    full_scale : float
        F, the converter's range is ``[-F, F]``, positive.
    bits : int, optional
        The converter's bits, 1 to 32: ``L = 2**bits`` levels.
    levels : int, optional
        L, 2 to 2**32, instead of ``bits``.

    Returns
    -------
    numpy.ndarray
        The quantized values, shaped like ``signal``.

    Raises
    ------
    InputError
        On ``signal`` when not finite, ``full_scale`` when not positive, ``bits`` when neither or
        both of ``bits`` and ``levels`` are given or out of range, ``levels`` when out of range.

    Examples
    --------
    >>> quantize([0.0, 0.26, 0.99, 2.0], 1.0, levels=10).round(3).tolist()
    [0.1, 0.3, 0.9, 0.9]
    """
    x = _validate.finite_array(signal, "signal")
    scale = _validate.positive(full_scale, "full_scale")
    if (bits is None) == (levels is None):
        raise InputError("give exactly one of bits and levels", field="bits")
    count = 2 ** _validate.integer_in(bits, 1, 32, "bits") if bits is not None else \
        _validate.integer_in(levels, 2, 2**32, "levels")
    step = 2.0 * scale / count
    index = np.clip(np.floor((x + scale) / step), 0, count - 1)
    return -scale + (index + 0.5) * step


def dynamic_range_db(bits: int) -> float:
    """A converter's dynamic range ``20 log10(2**bits)`` (dB): 48, 72 and 96 dB for 8, 12 and 16 bits.

    Parameters
    ----------
    bits : int
        The converter's bits, 1 to 64.

    Returns
    -------
    float
        The dynamic range (dB).

    Raises
    ------
    InputError
        On ``bits`` when not an integer from 1 to 64.

    Examples
    --------
    >>> round(dynamic_range_db(12), 2), round(dynamic_range_db(16), 2)
    (72.25, 96.33)
    """
    return 20.0 * math.log10(2.0 ** _validate.integer_in(bits, 1, 64, "bits"))


def multiplex_phase_bias(frequency, delay: float) -> np.ndarray:
    """Phase (degrees) added to a transfer function whose output is converted ``delay`` seconds
    after its input: the output seen is y(t + delay), so the bias is a lead of 360 f delay."""
    f = _validate.finite_array(frequency, "frequency", min_size=1)
    return 360.0 * f * _validate.finite_number(delay, "delay")


@dataclasses.dataclass(frozen=True)
class AntiAliasFilter:
    """An elliptic low-pass with corner ``cutoff`` (Hz): ``order`` poles, ``ripple_db`` pass-band
    ripple and ``attenuation_db`` stop-band attenuation. The defaults follow the XFM82 (0.001 dB,
    90 dB); order 10 falls by about 90 dB within the first octave above the cutoff.

    Parameters
    ----------
    cutoff : float
        The corner frequency (Hz), positive (below half the analog rate it is used at).
    order : int, optional
        The number of poles, 1 to 20.
    ripple_db : float, optional
        The pass-band ripple (dB), positive.
    attenuation_db : float, optional
        The stop-band attenuation (dB), above ``ripple_db``.

    Raises
    ------
    InputError
        On the field out of range; on ``cutoff`` (from :meth:`sos`) at or above half ``analog_fs``.

    Examples
    --------
    >>> import numpy as np
    >>> filt = AntiAliasFilter(20.0)
    >>> np.abs(filt.response([1.0, 40.0], 1000.0)).round(4).tolist()  # at 1 kHz: pass band, stop band
    [0.9999, 0.0]
    """

    cutoff: float
    order: int = 10
    ripple_db: float = 0.001
    attenuation_db: float = 90.0

    def __post_init__(self):
        _validate.positive(self.cutoff, "cutoff")
        _validate.integer_in(self.order, 1, 20, "order")
        _validate.positive(self.ripple_db, "ripple_db")
        if _validate.positive(self.attenuation_db, "attenuation_db") <= self.ripple_db:
            raise InputError("must exceed ripple_db", field="attenuation_db")

    def sos(self, analog_fs: float) -> np.ndarray:
        """Second-order sections of the filter at the fine rate that stands for the analog signal
        (bilinear transform, pre-warped at the cutoff)."""
        fs = _validate.positive(analog_fs, "analog_fs")
        if self.cutoff >= fs / 2:
            raise InputError(f"must be below half the analog rate ({fs / 2:g} Hz)", field="cutoff")
        return scipy.signal.ellip(self.order, self.ripple_db, self.attenuation_db, self.cutoff, fs=fs, output="sos")

    def state_space(self, analog_fs: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The filter at ``analog_fs`` as discrete matrices (A, B, C, D): its second-order sections
        in series (each section's own realization, so no high-order polynomial is formed)."""
        a, b, c, d = np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
        for section in self.sos(analog_fs):
            a2, b2, c2, d2 = scipy.signal.tf2ss(section[:3], section[3:])
            n1, n2 = a.shape[0], a2.shape[0]
            a = np.block([[a, np.zeros((n1, n2))], [b2 @ c, a2]])
            b = np.vstack([b, b2 @ d])
            c = np.hstack([d2 @ c, c2])
            d = d2 @ d
        return a, b, c, d

    def response(self, frequency, analog_fs: float) -> np.ndarray:
        """Complex frequency response at ``frequency`` (Hz)."""
        _, h = scipy.signal.sosfreqz(self.sos(analog_fs), worN=np.asarray(frequency, float), fs=analog_fs)
        return h


def acquire(channels: dict, analog_fs: float, fs: float, antialias: AntiAliasFilter | None = None,
            bits: int | None = 16, full_scale: dict | None = None, skew: float = 0.0) -> dict[str, np.ndarray]:
    """Sample the fine-rate ``channels`` (name → array at ``analog_fs``) at ``fs``.

    ``analog_fs`` must be an integer multiple of ``fs``. Each channel passes through ``antialias``
    (the same filter on every channel: phase matched), is read ``k * skew`` seconds after the
    sampling instant (k the channel's position; 0: simultaneous sample-and-hold), and is quantized
    to ``bits`` over ``full_scale[name]`` (default: 1.1 times the channel's peak, as an input
    amplifier set to fill the converter's range). ``bits=None`` skips quantization.

    Parameters
    ----------
    channels : dict of str to array_like
        Channel name → its signal at ``analog_fs`` (any unit), finite, one-dimensional, at least
        ``analog_fs / fs`` samples.
    analog_fs : float
        The fine rate (Hz) that stands for the analog signal, an integer multiple of ``fs``.
    fs : float
        The sampling rate (Hz), positive.
    antialias : AntiAliasFilter, optional
        The filter before the converter (default: none).
    bits : int or None, optional
        The converter's bits (:func:`quantize`); None: no quantization.
    full_scale : dict of str to float, optional
        Channel name → the converter's range ``[-F, F]`` in the channel's unit.
    skew : float, optional
        The delay (s) between converting consecutive channels, non-negative.

    Returns
    -------
    dict of str to numpy.ndarray
        Each channel sampled at ``fs``.

    Raises
    ------
    InputError
        On ``analog_fs`` when not an integer multiple of ``fs``; on ``fs``, ``skew``,
        ``channels.<name>`` or a filter field when out of range.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(1000) / 1000.0  # s
    >>> sampled = acquire({"a1": np.sin(2 * np.pi * t)}, analog_fs=1000.0, fs=100.0, bits=12)
    >>> sampled["a1"].size, sampled["a1"][:3].round(4).tolist()
    (100, [0.0003, 0.0626, 0.1254])
    """
    fine = _validate.positive(analog_fs, "analog_fs")
    rate = _validate.positive(fs, "fs")
    ratio = fine / rate
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise InputError(f"must be an integer multiple of fs = {rate:g} Hz, got {fine:g} Hz", field="analog_fs")
    ratio = int(round(ratio))
    delay = _validate.non_negative(skew, "skew")
    sos = antialias.sos(fine) if antialias is not None else None
    sampled = {}
    for position, (name, values) in enumerate(channels.items()):
        signal = _validate.finite_array(values, f"channels.{name}", ndim=1, min_size=ratio)
        if sos is not None:
            signal = scipy.signal.sosfilt(sos, signal)
        fine_time = np.arange(signal.size) / fine
        instants = fine_time[::ratio] + position * delay
        held = np.interp(instants, fine_time, signal) if delay else signal[::ratio]
        if bits is not None:
            scale = (full_scale or {}).get(name) or 1.1 * float(np.max(np.abs(signal))) or 1.0
            held = quantize(held, scale, bits=bits)
        sampled[name] = held
    return sampled
