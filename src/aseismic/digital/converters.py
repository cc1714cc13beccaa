"""The DSP board's converters (seed 2.4.1) as small pure functions.

A converter has a ``span`` (full scale ±span, in the physical units of its channel: the volts of the
board times the sensor's or the actuator's gain) and ``bits``. It is a bipolar two's-complement
converter: codes −2^(b−1) … 2^(b−1) − 1, step q = 2 span / 2^b, value = code · q, so zero is a level
(mid-tread) and the range is [−span, span − q]. A value is converted by ``code = floor(x/q + ½)``
(computed as ``floor(x · (1/q) + ½)``, the same operations as the exported C); a code outside the
range *saturates*: the converter clips it. ``bits=None`` is an ideal converter that only clips at
±span. :func:`convert_values` is the one function the runtime, the C export and a compiled loop
share (see ``docs/digital.md``).

The seed's board: two 16-bit inputs and outputs on the main board, four 12-bit inputs and two
12-bit outputs on the daughter board (L596–598); its spans are not given: :func:`seed_converters`
takes them.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError

__all__ = ["SEED_TOTAL_DELAY_S", "Converter", "ConverterTable", "convert_values", "seed_converters",
           "seed_latency"]

SEED_TOTAL_DELAY_S = 700e-6
"""The seed's delay of latency plus zero-order hold, "on the order of 700 μsec" (L623)."""

_MAIN_BITS, _DAUGHTER_BITS = 16, 12
_MAIN_INPUTS, _DAUGHTER_INPUTS = 2, 4
_MAIN_OUTPUTS, _DAUGHTER_OUTPUTS = 2, 2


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


def seed_converters(inputs: dict[str, float], outputs: dict[str, float]) -> tuple[dict, dict]:
    """Converters of the seed's board for ``inputs`` and ``outputs`` (name → span, in order): the
    first two of each on the 16-bit main board, the next four inputs and two outputs on the 12-bit
    daughter board. Returns (A/D converters, D/A converters), name → :class:`Converter`."""
    def assign(spans, main, daughter, field):
        if not isinstance(spans, dict):
            raise InputError(f"must map channel names to spans, got {type(spans).__name__}", field=field)
        if len(spans) > main + daughter:
            raise InputError(f"the seed's board has {main + daughter} channels, got {len(spans)}", field=field)
        return {name: Converter(_validate.positive(span, f"{field}.{name}"),
                                _MAIN_BITS if k < main else _DAUGHTER_BITS)
                for k, (name, span) in enumerate(spans.items())}

    return (assign(inputs, _MAIN_INPUTS, _DAUGHTER_INPUTS, "inputs"),
            assign(outputs, _MAIN_OUTPUTS, _DAUGHTER_OUTPUTS, "outputs"))


def seed_latency(fs: float) -> float:
    """The computation latency (s) that, with the zero-order hold's T/2, makes the seed's total
    delay of about 700 μs at ``fs`` (an inference: the text does not split the 700 μs); 0 where T/2
    alone exceeds it."""
    rate = _validate.positive(fs, "fs")
    return max(0.0, SEED_TOTAL_DELAY_S - 0.5 / rate)
