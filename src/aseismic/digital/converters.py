"""The DSP board's converters as small pure functions, and a board as its channels and delay.

A converter has a ``span`` (full scale ±span, in the physical units of its channel: the volts of the
board times the sensor's or the actuator's gain) and ``bits``. It is a bipolar two's-complement
converter: codes −2^(b−1) … 2^(b−1) − 1, step q = 2 span / 2^b, value = code · q, so zero is a level
(mid-tread) and the range is [−span, span − q]. A value is converted by ``code = floor(x/q + ½)``
(computed as ``floor(x · (1/q) + ½)``, the same operations as the exported C); a code outside the
range *saturates*: the converter clips it. ``bits=None`` is an ideal converter that only clips at
±span. :func:`convert_values` is the one function the runtime, the C export and a compiled loop
share (see ``docs/digital.md``). A :class:`DspBoard` says which converter each channel gets and
the board's delay.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError

__all__ = ["Converter", "ConverterTable", "DspBoard", "convert_values"]


@dataclasses.dataclass(frozen=True)
class Converter:
    """One A/D or D/A channel: full scale ±``span`` (channel units) and ``bits`` (None: ideal).

    Its step is ``q = 2 span / 2**bits``; the module gives the conversion.

    Parameters
    ----------
    span : float
        The full scale (the channel's unit, e.g. m/s² for an accelerometer's A/D), positive.
    bits : int, optional
        The converter's bits, 2 to 32; None: an ideal converter that only clips at ±span.

    Raises
    ------
    InputError
        On ``span`` when not positive, ``bits`` when out of range.

    Examples
    --------
    >>> Converter(10.0, bits=12).step  # 2 · 10 / 4096
    0.0048828125
    """

    span: float
    bits: int | None = None

    def __post_init__(self):
        _validate.positive(self.span, "span")
        if self.bits is not None:
            _validate.integer_in(self.bits, 2, 32, "bits")

    @property
    def step(self) -> float:
        """The value of one code, 2 span / 2^bits (0 for an ideal converter)."""
        return 0.0 if self.bits is None else 2.0 * self.span / 2.0**self.bits


@dataclasses.dataclass(frozen=True, eq=False)
class ConverterTable:
    """Converters of several channels as arrays, what :func:`convert_values` takes: ``step`` (0 for
    an ideal or absent converter), ``inverse`` (1/step, 0 where step is 0), ``low``/``high`` (the
    code range, as floats), ``span`` (inf where no converter). :meth:`of` builds it.

    Parameters
    ----------
    step : numpy.ndarray
        The value of one code per channel (channel units).
    inverse : numpy.ndarray
        ``1 / step``, 0 where the step is 0.
    low, high : numpy.ndarray
        The lowest and highest code per channel.
    span : numpy.ndarray
        The full scale per channel (channel units), inf for none.

    Examples
    --------
    >>> table = ConverterTable.of([Converter(10.0, 12), None, Converter(1.0)])
    >>> table.span.tolist(), table.high.tolist()
    ([10.0, inf, 1.0], [2047.0, 0.0, 0.0])
    """

    step: np.ndarray
    inverse: np.ndarray
    low: np.ndarray
    high: np.ndarray
    span: np.ndarray

    @classmethod
    def of(cls, converters) -> "ConverterTable":
        """The table of a sequence of :class:`Converter` (None: no converter on that channel)."""
        rows = []
        for k, converter in enumerate(converters):
            if converter is None:
                rows.append((0.0, 0.0, 0.0, 0.0, math.inf))
            elif not isinstance(converter, Converter):
                raise InputTypeError(f"must be a Converter or None, got {type(converter).__name__}",
                                 field=f"converters[{k}]")
            elif converter.bits is None:
                rows.append((0.0, 0.0, 0.0, 0.0, float(converter.span)))
            else:
                half = 2.0 ** (converter.bits - 1)
                rows.append((converter.step, 1.0 / converter.step, -half, half - 1.0, float(converter.span)))
        columns = np.array(rows, dtype=float).reshape(-1, 5).T
        return cls(*(np.ascontiguousarray(column) for column in columns))


def convert_values(values, table: ConverterTable) -> tuple[np.ndarray, np.ndarray]:
    """``values`` (one per channel of ``table``) as the converters give them, and which of them
    saturated: quantized channels by code (``floor(x · inverse + ½)`` clipped to [low, high]),
    ideal ones clipped at ±span.

    Parameters
    ----------
    values : array_like of float
        One value per channel of ``table``, in the channels' units.
    table : ConverterTable
        The channels' converters.

    Returns
    -------
    converted : numpy.ndarray
        The values the converters give (``code · step``, or clipped).
    saturated : numpy.ndarray of bool
        Which channels saturated.

    Examples
    --------
    >>> table = ConverterTable.of([Converter(10.0, 12), None, Converter(1.0)])
    >>> converted, saturated = convert_values([1.0, 50.0, 2.0], table)
    >>> converted.round(6).tolist(), saturated.tolist()
    ([1.000977, 50.0, 1.0], [False, False, True])
    """
    x = np.asarray(values, dtype=float)
    quantized = table.step > 0
    code = np.floor(x * table.inverse + 0.5)
    clipped_code = np.clip(code, table.low, table.high)
    saturated = np.where(quantized, code != clipped_code, np.abs(x) > table.span)
    out = np.where(quantized, clipped_code * table.step, np.clip(x, -table.span, table.span))
    return out, saturated


@dataclasses.dataclass(frozen=True)
class DspBoard:
    """A DSP board: the bits of its A/D and D/A channels, in the order channels are assigned to
    them, and its total delay from sampling to the held command's centre (computation latency plus
    the zero-order hold's T/2).

    ``input_bits``/``output_bits`` None: as many ideal converters (clipping only) as the channels;
    a tuple: one converter per channel, in order (an entry None is ideal), and no more channels.

    Parameters
    ----------
    input_bits, output_bits : tuple of (int or None), optional
        The A/D and D/A converters' bits, channel by channel; None (default): ideal, any number.
    total_delay : float, optional
        s, the latency plus T/2 (default 0: no latency beyond the hold's).

    Raises
    ------
    InputError
        On a bits entry out of 2–32 or a negative ``total_delay``.

    Examples
    --------
    >>> board = DspBoard(input_bits=(16, 12), output_bits=(16,), total_delay=700e-6)
    >>> adc, dac = board.converters({"a1": 20.0, "a2": 20.0}, {"u": 10.0})
    >>> adc["a2"], round(board.latency(1000.0), 9)
    (Converter(span=20.0, bits=12), 0.0002)
    """

    input_bits: tuple[int | None, ...] | None = None
    output_bits: tuple[int | None, ...] | None = None
    total_delay: float = 0.0

    def __post_init__(self):
        for field in ("input_bits", "output_bits"):
            if getattr(self, field) is None:
                continue
            bits = tuple(getattr(self, field))
            object.__setattr__(self, field, bits)
            for k, b in enumerate(bits):
                if b is not None:
                    _validate.integer_in(b, 2, 32, f"{field}[{k}]")
        _validate.non_negative(self.total_delay, "total_delay")

    def converters(self, inputs: dict[str, float], outputs: dict[str, float]) -> tuple[dict, dict]:
        """Converters for ``inputs`` and ``outputs`` (name → span, channel units), assigned to the
        board's channels in order.

        Parameters
        ----------
        inputs, outputs : dict of str to float
            The measured and the commanded channels' full scales, positive.

        Returns
        -------
        adc, dac : dict of str to Converter
            The A/D and the D/A converters by channel name.

        Raises
        ------
        InputError
            A span not positive (``inputs.<name>``), more channels than the board has, or not a dict.

        Examples
        --------
        >>> DspBoard().converters({"a1": 20.0}, {})
        ({'a1': Converter(span=20.0, bits=None)}, {})
        """
        return (_assign(inputs, self.input_bits, "inputs"), _assign(outputs, self.output_bits, "outputs"))

    def latency(self, fs: float) -> float:
        """The computation latency (s) that with the zero-order hold's T/2 at ``fs`` (Hz) makes the
        board's total delay; 0 where T/2 alone exceeds it.

        Parameters
        ----------
        fs : float
            The loop rate, Hz.

        Returns
        -------
        float
            ``max(0, total_delay − 1/(2 fs))``, s.

        Raises
        ------
        InputError
            On ``fs`` not positive.

        Examples
        --------
        >>> DspBoard(total_delay=700e-6).latency(500.0)
        0.0
        """
        return max(0.0, self.total_delay - 0.5 / _validate.positive(fs, "fs"))


def _assign(spans, bits, field: str) -> dict:
    if not isinstance(spans, dict):
        raise InputError(f"must map channel names to spans, got {type(spans).__name__}", field=field)
    if bits is not None and len(spans) > len(bits):
        raise InputError(f"the board has {len(bits)} channels, got {len(spans)}", field=field)
    return {name: Converter(_validate.positive(span, f"{field}.{name}"), None if bits is None else bits[k])
            for k, (name, span) in enumerate(spans.items())}
