"""Faults in measured records: saturated channels, dropouts, spikes, records that stop early.

Real laboratory records carry stretches that no model should be fitted to. :func:`find_faults`
looks at each channel of one test (raw samples, NaN allowed) and returns one :class:`Fault` per
stretch it finds:

- ``saturated``: at least ``min_run`` consecutive samples at exactly the same value, that value
  being the channel's largest or smallest (a sensor or converter at its rail: the load cell of
  the second prototype damper test sits at 4545.45 N for 229 samples);
- ``dropout``: at least ``min_run`` consecutive exact zeros, or any run of NaN samples;
- ``spike``: samples beyond the range of their context (the ``SPIKE_CONTEXT`` samples on each
  side past the ``SPIKE_GAP`` nearest ones) by more than ``spike`` times the robust spread of the
  channel's sample-to-sample steps (1.4826 times their median absolute deviation) and by more
  than ``SPIKE_RANGE`` of the channel's range: a short
  excursion that leaves and comes back, which a step or a steep but smooth rise is not; samples
  within ``SPIKE_GAP`` of each other make one spike;
- ``stops early``: every channel ends in a flat run (the same value repeated to the end, the
  acquisition having stopped), reported once for the test, or a channel shorter than the others
  (see :func:`equal_lengths`).

A fault often begins before anything saturates (the second prototype damper test: the velocity
jumps to many times its running rms and the displacement steps by more than a centimeter, then the
displacement stays flat while the force swings by ±2 kN, and only then does the load cell sit at its
rail). The onset classes are flagged from their first sample, widened by ``GUARD`` s on each side:

- ``burst``: a channel far outside its running level within a few samples: more than ``BURST``
  running standard deviations (over the ``BURST_WINDOW`` s ending ``RISE`` s before; at least
  ``BURST_FLOOR`` of the channel's robust spread) from the running mean, reached within ``RISE`` s;
- with ``motion`` (the displacement, velocity and force channels of a prescribed-motion test), the
  channels' consistency: ``step``, the displacement changing by more than ``STEP_RANGE`` of its
  range within ``RISE`` s; ``inconsistent``, a displacement that does not move (``FLAT`` of its
  range over ``FLAT_WINDOW`` s) while its force swings by ``SWING`` of its range or its velocity by
  ``SWING`` of its own, or a velocity whose mean over ``DERIVATIVE_WINDOW`` s differs from the
  displacement's change over that window by more than ``DERIVATIVE`` of the velocity's range.

Ranges here are the 10 % to 90 % quantile spans (:func:`_range`), which a fault of a few percent of
the record does not move; the measured record ``ranran_50.csv`` stays clean with the burst and step
thresholds halved and the flat and derivative ones a third as strict
(``tests/measure/test_fault_onsets.py``).

Channels that are piecewise constant by design (a step command, the velocity of a triangular
motion: exact repeats cover more than half of the channel) are only checked for NaN.

:func:`fault_mask` marks the samples a list of faults covers, :func:`clean_spans` the stretches
between them. This module looks at signals only; what a workflow leaves out is its own decision.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.ndimage

from aseismic import _validate
from aseismic.errors import InputError

__all__ = ["KINDS", "ONSETS", "Fault", "Screen", "clean_spans", "equal_lengths", "fault_mask", "find_faults"]

MIN_RUN = 10
"""Shortest run of identical samples taken as a saturation or a dropout (the prototype damper
record's own channels repeat a value at most 7 times)."""
SPIKE = 12.0
"""Spike threshold, in robust standard deviations of the sample-to-sample steps."""
SPIKE_CONTEXT = 9
"""Samples on each side a sample is compared with (beyond the ``SPIKE_GAP`` nearest)."""
SPIKE_RANGE = 0.25
"""... and in fractions of the channel's range (its 0.1 % to 99.9 % quantiles): an excursion must
exceed both. Short physical bursts (the MR damper's force at a velocity reversal, a few hundred N
within +-1.9 kN) stay below it."""
SPIKE_GAP = 3
"""Flagged samples at most this far apart belong to one spike (a spike may last this long and
still be compared with clean context)."""
PIECEWISE_CONSTANT = 0.5
"""A channel whose runs of at least ``MIN_RUN`` repeats cover more than this fraction is
piecewise constant by design (a step command): it is checked for NaN only."""
BURST = 10.0
"""Burst threshold, in running standard deviations (the clean measured velocity reaches 4.4)."""
BURST_WINDOW = 0.25
"""Seconds of the running level (mean and standard deviation) a sample is compared with."""
BURST_FLOOR = 0.5
"""The running standard deviation taken is at least this fraction of the channel's robust spread
(1.4826 times its median absolute deviation): a motion that resumes after a quiet stretch is no burst."""
RISE = 0.005
"""Seconds within which a burst or a step is reached ("within a few samples")."""
GUARD = 0.005
"""Seconds added on each side of a flagged onset stretch."""
STEP_RANGE = 1.5
"""A step: the displacement changes by this fraction of its range within ``RISE`` s."""
FLAT, FLAT_WINDOW, SWING = 0.003, 0.03, 0.5
"""Inconsistent: over ``FLAT_WINDOW`` s the displacement moves less than ``FLAT`` of its range while
the force (or the velocity) swings by more than ``SWING`` of its range."""
DERIVATIVE, DERIVATIVE_WINDOW = 0.25, 0.01
"""Inconsistent: the velocity's mean over ``DERIVATIVE_WINDOW`` s differs from the displacement's
change over it, divided by its length, by more than ``DERIVATIVE`` of the velocity's range."""
KINDS = ("saturated", "dropout", "spike", "stops early", "burst", "step", "inconsistent")
ONSETS = ("burst", "step", "inconsistent")
"""The kinds that mark a fault's onset (flagged with the guard band)."""
_SKIP = -1  # a piecewise-constant channel's tail: not evidence that the record stopped


@dataclasses.dataclass(frozen=True)
class Fault:
    """One faulty stretch: samples ``start`` to ``stop`` (exclusive) of ``channel`` (``"*"``: all
    channels) in test ``test``, sampled at ``fs`` (Hz); ``value`` is the constant of a saturation."""

    test: str
    channel: str
    kind: str
    start: int
    stop: int
    fs: float
    value: float | None = None

    @property
    def samples(self) -> int:
        return self.stop - self.start

    @property
    def span(self) -> tuple[float, float]:
        """Start and end time (s from the first sample) of the stretch."""
        return self.start / self.fs, self.stop / self.fs

    def message(self) -> str:
        """The warning line: test, channel, what, where and how many samples."""
        where = "all channels" if self.channel == "*" else f"channel {self.channel!r}"
        what = self.kind
        if self.kind == "saturated" and self.value is not None:
            what = f"saturated at {self.value:.6g}"
        t0, t1 = self.span
        return (f"test {self.test!r}, {where}: {what} from {t0:.3f} s to {t1:.3f} s "
                f"({self.samples} sample{'s' if self.samples != 1 else ''})")

    def to_dict(self) -> dict:
        t0, t1 = self.span
        out = {"test": self.test, "channel": self.channel, "kind": self.kind, "start_s": t0, "stop_s": t1,
               "samples": self.samples, "message": self.message()}
        if self.value is not None:
            out["value"] = self.value
        return out


def _runs(values: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of every maximal run of equal consecutive samples (NaN never equal)."""
    if values.size == 0:
        return []
    change = np.flatnonzero(values[1:] != values[:-1]) + 1
    edges = np.concatenate([[0], change, [values.size]])
    return list(zip(edges[:-1].tolist(), edges[1:].tolist()))


def _true_runs(mask: np.ndarray, gap: int = 0) -> list[tuple[int, int]]:
    """(start, stop) of the runs of True in ``mask``, runs closer than ``gap`` samples merged."""
    index = np.flatnonzero(mask)
    if index.size == 0:
        return []
    breaks = np.flatnonzero(np.diff(index) > gap + 1)
    starts = np.concatenate([[index[0]], index[breaks + 1]])
    stops = np.concatenate([index[breaks], [index[-1]]]) + 1
    return list(zip(starts.tolist(), stops.tolist()))


def find_faults(channels: dict, fs: float, test: str = "", min_run: int = MIN_RUN,
                spike: float = SPIKE, commands=(), motion=None) -> list[Fault]:
    """The faults in ``channels`` (name → 1-D array, NaN allowed) of test ``test`` sampled at
    ``fs`` (Hz), by channel and time (see the module for the kinds and the thresholds).
    ``commands``: channels that are commands, not sensors (a damper's voltage, clipped at 0 V and
    at its maximum by design): they are checked for NaN only. ``motion``: the names of the
    displacement, velocity and force channels of a prescribed-motion test (each may be None or
    absent from ``channels``), whose consistency is checked (``step``, ``inconsistent``)."""
    rate = _validate.positive(fs, "fs")
    run = _validate.integer_in(min_run, 2, 10**9, "min_run")
    threshold = _validate.positive(spike, "spike")
    if not isinstance(channels, dict) or not channels:
        raise InputError("must be a non-empty mapping of channel name to samples", field="channels")
    faults, tails, usable = [], {}, {}
    for name, raw in channels.items():
        values = np.asarray(raw, float)
        if values.ndim != 1:
            raise InputError(f"must be 1-D, got shape {values.shape}", field=f"tests.{test}.{name}")
        if name in commands:
            found, tail = [Fault(test, name, "dropout", a, b, rate) for a, b in _true_runs(np.isnan(values))], _SKIP
        else:
            found, tail = _channel_faults(values, rate, test, name, run, threshold)
            usable[name] = _filled(values, [f for f in found if f.kind not in ONSETS])  # a step stays a step
        faults += found
        tails[name] = tail
    faults += _motion_faults(usable, _motion_names(motion, usable), rate, test)
    tails = {name: start for name, start in tails.items() if start != _SKIP}
    if tails and len(channels) > 1 and all(start is not None for start in tails.values()):
        start = max(tails.values())
        length = max(np.asarray(v).size for v in channels.values())
        faults = [f for f in faults if not (f.stop == length and f.kind != "spike" and f.start >= start)]
        faults.append(Fault(test, "*", "stops early", start, length, rate))
    return sorted(faults, key=lambda f: (f.start, f.channel))


def _channel_faults(values, rate, test, name, run, threshold) -> tuple[list[Fault], int | None]:
    """One channel's faults, and where its flat tail (a run of repeats to the end) starts (None)."""
    faults = [Fault(test, name, "dropout", a, b, rate) for a, b in _true_runs(np.isnan(values))]
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return faults, None
    runs = [(a, b) for a, b in _runs(values) if b - a >= run and np.isfinite(values[a])]
    if sum(b - a for a, b in runs) > PIECEWISE_CONSTANT * values.size:
        return faults, _SKIP
    top, bottom = float(finite.max()), float(finite.min())
    flagged = np.isnan(values)
    tail = None
    for a, b in runs:
        value = float(values[a])
        if value == 0.0:
            faults.append(Fault(test, name, "dropout", a, b, rate))
        elif value in (top, bottom):
            faults.append(Fault(test, name, "saturated", a, b, rate, value))
        else:
            if b == values.size:
                tail = a
            continue
        flagged[a:b] = True
        if b == values.size:
            tail = a
    faults += _spikes(values, flagged, rate, test, name, threshold)
    faults += _bursts(_filled(values, faults), rate, test, name)
    return faults, tail


def _filled(values: np.ndarray, faults) -> np.ndarray | None:
    """``values`` with the samples of ``faults`` (and NaN) interpolated from the rest; None where
    too little is left to judge a channel by."""
    bad = np.isnan(values)
    for fault in faults:
        bad[fault.start:fault.stop] = True
    good = np.flatnonzero(~bad)
    if good.size < 2:
        return None
    return np.interp(np.arange(values.size), good, values[good])


def _range(values: np.ndarray) -> float:
    """The span of the 10 % to 90 % quantiles: a channel's range, unmoved by a fault that lasts a
    few percent of the record (the onset, the swing and the saturation of a 3 s test: 5 %)."""
    low, high = np.quantile(values, [0.1, 0.9])
    return float(high - low)


def _onset(test, name, kind, mask, rate) -> list[Fault]:
    """One fault of ``kind`` per run of ``mask``, widened by ``GUARD`` s on each side (runs that
    the widening joins are one)."""
    guard = int(np.ceil(GUARD * rate))
    return [Fault(test, name, kind, max(a - guard, 0), min(b + guard, mask.size), rate)
            for a, b in _true_runs(mask, 2 * guard)]


def _running(values: np.ndarray, window: int, lag: int) -> tuple[np.ndarray, np.ndarray]:
    """Mean and standard deviation of the ``window`` samples ending ``lag`` before each sample
    (NaN where there are not that many)."""
    mean, deviation = np.full(values.size, np.nan), np.full(values.size, np.nan)
    if values.size <= window + lag:
        return mean, deviation
    centred = values - np.median(values)  # sums of small numbers: the variance does not cancel
    sums = np.concatenate([[0.0], np.cumsum(centred)])
    squares = np.concatenate([[0.0], np.cumsum(centred**2)])
    end = np.arange(window + lag, values.size) - lag
    m = (sums[end] - sums[end - window]) / window
    mean[window + lag:] = m + np.median(values)
    deviation[window + lag:] = np.sqrt(np.maximum((squares[end] - squares[end - window]) / window - m**2, 0.0))
    return mean, deviation


def _bursts(x, rate, test, name) -> list[Fault]:
    """``burst`` faults of one channel (``x``: its samples with the faults found interpolated)."""
    if x is None:
        return []
    rise = max(1, int(round(RISE * rate)))
    mean, deviation = _running(x, max(2, int(round(BURST_WINDOW * rate))), rise)
    spread = 1.4826 * float(np.median(np.abs(x - np.median(x))))
    scale = np.maximum(deviation, BURST_FLOOR * spread)
    with np.errstate(invalid="ignore", divide="ignore"):
        outside = np.abs(x - mean) > BURST * scale
        jumped = np.zeros(x.size, bool)
        jumped[rise:] = np.abs(x[rise:] - x[:-rise]) > BURST * scale[rise:]
    mask = np.zeros(x.size, bool)
    for a, b in _true_runs(outside):
        if jumped[a:b].any():
            mask[a:b] = True
    return _onset(test, name, "burst", mask, rate)


def _motion_names(motion, usable: dict) -> tuple:
    """(displacement, velocity, force) names of ``motion`` that are usable channels, else None."""
    if motion is None:
        return (None, None, None)
    names = tuple(motion)
    if len(names) != 3:
        raise InputError(f"must name the displacement, velocity and force channels, got {motion!r}", field="motion")
    return tuple(name if name is not None and usable.get(name) is not None else None for name in names)


def _motion_faults(usable: dict, names: tuple, rate: float, test: str) -> list[Fault]:
    """The ``step`` and ``inconsistent`` faults of a prescribed-motion test's channels."""
    displacement, velocity, force = names
    if displacement is None:
        return []
    x = usable[displacement]
    span = _range(x)
    rise = max(1, int(round(RISE * rate)))
    step = np.zeros(x.size, bool)
    step[rise:] = np.abs(x[rise:] - x[:-rise]) > STEP_RANGE * span
    faults = _onset(test, displacement, "step", step, rate)
    width = max(2, int(round(FLAT_WINDOW * rate)))
    flat = _ptp(x, width) < FLAT * span
    for other in (force, velocity):
        if other is not None:
            swings = _ptp(usable[other], width) > SWING * _range(usable[other])
            inconsistent = _window_samples(flat & swings, FLAT_WINDOW, rate)
            if other == velocity:
                inconsistent |= _not_derivative(x, usable[velocity], rate)
            faults += _onset(test, other, "inconsistent", inconsistent, rate)
    return faults


def _ptp(x: np.ndarray, window: int) -> np.ndarray:
    """Peak-to-peak of the ``window`` samples centred on each sample."""
    return scipy.ndimage.maximum_filter1d(x, window, mode="nearest") - \
        scipy.ndimage.minimum_filter1d(x, window, mode="nearest")


def _window_samples(centres: np.ndarray, seconds: float, rate: float) -> np.ndarray:
    """Every sample of the windows of ``seconds`` centred on the True samples of ``centres``."""
    width = max(2, int(round(seconds * rate)))
    return scipy.ndimage.maximum_filter1d(centres.astype(np.uint8), width, mode="constant").astype(bool)


def _not_derivative(x: np.ndarray, v: np.ndarray, rate: float) -> np.ndarray:
    """Samples of the windows of ``DERIVATIVE_WINDOW`` s over which the mean velocity and the
    displacement's change per second differ by more than ``DERIVATIVE`` of the velocity's range."""
    width = max(2, int(round(DERIVATIVE_WINDOW * rate)))
    mask = np.zeros(x.size, bool)
    if x.size <= width:
        return mask
    sums = np.concatenate([[0.0], np.cumsum(v)])
    mean = (sums[width:] - sums[:-width]) / width  # window [i, i + width)
    change = (x[width - 1:] - x[: x.size - width + 1]) * rate / (width - 1)
    miss = np.abs(mean - change) > DERIVATIVE * _range(v)
    centres = np.zeros(x.size, bool)
    centres[width // 2: width // 2 + miss.size] = miss
    return _window_samples(centres, DERIVATIVE_WINDOW, rate)


def _spikes(values, flagged, rate, test, name, threshold) -> list[Fault]:
    usable = ~flagged
    reach = SPIKE_GAP + SPIKE_CONTEXT
    if usable.sum() < 4 * reach:
        return []
    x = np.where(usable, values, np.interp(np.arange(values.size), np.flatnonzero(usable), values[usable]))
    steps = np.diff(x)
    spread = 1.4826 * float(np.median(np.abs(steps - np.median(steps))))
    if spread == 0.0:
        spread = float(np.sqrt(np.mean(steps**2)))
    low, high = np.quantile(x[usable], [0.001, 0.999])
    limit = max(threshold * spread, SPIKE_RANGE * float(high - low))
    if limit == 0.0:
        return []
    # the context of sample i: the SPIKE_CONTEXT samples ending SPIKE_GAP + 1 before it and those
    # starting SPIKE_GAP + 1 after it, as running extremes centred SPIKE_GAP + 1 + SPIKE_CONTEXT // 2 away
    top = scipy.ndimage.maximum_filter1d(x, SPIKE_CONTEXT, mode="nearest")
    bottom = scipy.ndimage.minimum_filter1d(x, SPIKE_CONTEXT, mode="nearest")
    shift = SPIKE_GAP + 1 + SPIKE_CONTEXT // 2
    excess = np.zeros(x.size)
    inner = slice(shift, x.size - shift)
    upper = np.maximum(top[: x.size - 2 * shift], top[2 * shift:])
    lower = np.minimum(bottom[: x.size - 2 * shift], bottom[2 * shift:])
    excess[inner] = np.maximum(x[inner] - upper, lower - x[inner])
    outliers = usable & (excess > limit)
    return [Fault(test, name, "spike", a, b, rate) for a, b in _true_runs(outliers, SPIKE_GAP)]


def equal_lengths(channels: dict, fs: float, test: str = "") -> tuple[dict, list[Fault]]:
    """``channels`` cut to the shortest channel's length, and one ``stops early`` fault per channel
    that is shorter than the longest (its span: the samples it lacks)."""
    rate = _validate.positive(fs, "fs")
    arrays = {name: np.asarray(values).reshape(-1) for name, values in channels.items()}
    if not arrays:
        return arrays, []
    longest = max(a.size for a in arrays.values())
    shortest = min(a.size for a in arrays.values())
    faults = [Fault(test, name, "stops early", a.size, longest, rate) for name, a in arrays.items() if a.size < longest]
    return {name: a[:shortest] for name, a in arrays.items()}, faults


def fault_mask(faults, size: int, channels=None, margin: int = 0) -> np.ndarray:
    """Boolean mask (``size`` samples) of what ``faults`` cover, those of ``channels`` only (default
    all; a fault of all channels, ``"*"``, always counts), widened by ``margin`` samples."""
    n = _validate.integer_in(size, 0, 2**62, "size")
    pad = _validate.integer_in(margin, 0, 2**62, "margin")
    mask = np.zeros(n, bool)
    names = None if channels is None else set(channels)
    for fault in faults:
        if not isinstance(fault, Fault):
            raise InputError(f"must be Fault objects, got {type(fault).__name__}", field="faults")
        if names is None or fault.channel == "*" or fault.channel in names:
            mask[max(fault.start - pad, 0):min(fault.stop + pad, n)] = True
    return mask


def clean_spans(mask, min_length: int = 1) -> list[tuple[int, int]]:
    """(start, stop) of the stretches of at least ``min_length`` samples where ``mask`` is False."""
    keep = ~np.asarray(mask, bool)
    shortest = _validate.integer_in(min_length, 1, 2**62, "min_length")
    return [(a, b) for a, b in _true_runs(keep) if b - a >= shortest]


class Screen:
    """A ``screen`` for :func:`aseismic.io.read_tests`: finds each test's faults
    (:func:`find_faults`, ``commands`` and ``options`` passed on), cuts its channels to the
    shortest (:func:`equal_lengths`) and sets NaN samples to 0 so that the record can be built
    (the dropout faults cover them). ``faults`` maps each test read to its faults."""

    def __init__(self, commands=(), **options):
        self.commands = tuple(commands)
        self.options = options
        self.faults: dict[str, list[Fault]] = {}

    def __call__(self, name: str, fs: float, channels: dict) -> dict:
        if any(np.ndim(values) > 1 for values in channels.values()):
            return channels  # not a record: the record's own validation names the channel
        try:
            arrays = {key: np.asarray(values, float).reshape(-1) for key, values in channels.items()}
            rate = float(fs)
        except (TypeError, ValueError):
            return channels  # not numeric: the record's own validation names the channel
        if not arrays or not np.isfinite(rate) or rate <= 0:
            return channels
        arrays, short = equal_lengths(arrays, rate, name)
        found = find_faults(arrays, rate, name, commands=self.commands, **self.options)
        self.faults[name] = short + found
        return {key: np.where(np.isnan(values), 0.0, values) for key, values in arrays.items()}
