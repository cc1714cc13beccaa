"""The supervisory functions a DSP runs beside the control law.

At every sample the monitored measurements are compared with user maxima (``|y| > limit``); a breach,
or a computed command that would saturate its D/A converter, turns the controller off: the command is
set to zero and stays zero (latched) until the operator re-arms it. Each breach on the sample that
trips the latch is recorded as an :class:`Event` (time, sample, channel, value, limit, reason); while
latched nothing more is recorded. The running rms and standard deviation of every measurement are
kept for display.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError

__all__ = ["LIMIT", "SATURATION", "Event", "SupervisoryMonitor"]

LIMIT = "limit"
SATURATION = "saturation"


@dataclasses.dataclass(frozen=True)
class Event:
    """One shut-off cause: at ``sample`` (``time`` = sample · T), ``channel`` read or computed
    ``value``; ``reason`` is ``"limit"`` (a measurement beyond its ``limit``) or ``"saturation"``
    (a command beyond what its D/A converter represents; ``limit`` is the converter's span).

    Parameters
    ----------
    time : float
        ``sample · T`` (s).
    sample : int
        The sample number, from 0.
    channel : str
        The measurement or command.
    value : float
        What it read or computed (the channel's unit).
    limit : float
        The limit it went beyond (the channel's unit).
    reason : {"limit", "saturation"}
        Why the controller was turned off.

    Examples
    --------
    >>> Event(0.001, 1, "a1", 6.0, 5.0, "limit").reason
    'limit'
    """

    time: float
    sample: int
    channel: str
    value: float
    limit: float
    reason: str


class SupervisoryMonitor:
    """Limits on named ``channels`` (the controller's inputs), a latch, the events and running rms.

    ``limits`` maps channel names to positive maxima of ``|value|``; ``period`` (s) turns samples
    into times.

    Parameters
    ----------
    channels : sequence of str
        The monitored channels, in the order their values come.
    limits : dict of str to float, optional
        Channel → the largest ``|value|`` allowed (the channel's unit), positive; the others have
        none.
    period : float, optional
        The sample period T (s), positive.

    Raises
    ------
    InputError
        On ``limits`` when not a dict or naming a channel not monitored; on ``limits.<name>`` when
        not positive; on ``period`` when not positive.

    Examples
    --------
    >>> monitor = SupervisoryMonitor(["a1", "a2"], limits={"a1": 5.0}, period=0.001)  # m/s², s
    >>> monitor.observe(0, [1.0, 9.0]), monitor.observe(1, [6.0, 0.0]), monitor.tripped
    (False, True, True)
    >>> monitor.events
    [Event(time=0.001, sample=1, channel='a1', value=6.0, limit=5.0, reason='limit')]
    """

    def __init__(self, channels, limits: dict[str, float] | None = None, period: float = 1.0):
        self.channels = tuple(str(name) for name in channels)
        self.period = _validate.positive(period, "period")
        limits = {} if limits is None else limits
        if not isinstance(limits, dict):
            raise InputError(f"must map channel names to maxima, got {type(limits).__name__}", field="limits")
        unknown = [name for name in limits if name not in self.channels]
        if unknown:
            raise InputError(f"unknown channel(s) {unknown}; the controller reads {list(self.channels)}",
                             field="limits")
        self.limits = {name: _validate.positive(value, f"limits.{name}") for name, value in limits.items()}
        self.limit_array = np.array([self.limits.get(name, math.inf) for name in self.channels], dtype=float)
        self.events: list[Event] = []
        self.reset()

    def reset(self) -> None:
        """Forget the latch, the events and the statistics (a new run)."""
        self.events.clear()
        self.tripped = False
        self.count = 0
        self._sum_squares = np.zeros(len(self.channels))
        self._mean = np.zeros(len(self.channels))
        self._m2 = np.zeros(len(self.channels))

    def rearm(self) -> None:
        """The operator turns the controller back on; the events and statistics are kept."""
        self.tripped = False

    def observe(self, sample: int, values) -> bool:
        """Account for the measurements read at ``sample``; True if one breaches its limit (the latch
        is then set and the breaches recorded, unless it was set already)."""
        y = np.asarray(values, dtype=float)
        self.accumulate(y[None, :])
        return self.record_breaches(sample, y)

    def record_breaches(self, sample: int, values) -> bool:
        """Record each of ``values`` (one per channel, read at ``sample``) beyond its limit (unless the
        latch was set before); True if one is."""
        y = np.asarray(values, dtype=float)
        breach = self.breaches(y)
        for k in np.flatnonzero(breach):
            self.exceeded(sample, k, y[k])
        return bool(breach.any())

    def breaches(self, values) -> np.ndarray:
        """Where ``values`` (one row per sample, a column per channel) exceed their limits."""
        return np.abs(np.asarray(values, dtype=float)) > self.limit_array

    def accumulate(self, values) -> None:
        """Add a block of samples (rows) to the running statistics (Chan's update of mean and M2)."""
        y = np.asarray(values, dtype=float).reshape(-1, len(self.channels))
        n_b = y.shape[0]
        if n_b == 0:
            return
        n_a, n = self.count, self.count + n_b
        mean_b = y.mean(axis=0)
        m2_b = ((y - mean_b) ** 2).sum(axis=0)
        delta = mean_b - self._mean
        self._mean = self._mean + delta * (n_b / n)
        self._m2 = self._m2 + m2_b + delta**2 * (n_a * n_b / n)
        self._sum_squares = self._sum_squares + (y * y).sum(axis=0)
        self.count = n

    def exceeded(self, sample: int, channel: int, value: float) -> None:
        """Channel number ``channel`` read ``value`` beyond its limit at ``sample``."""
        self._record(sample, self.channels[channel], float(value), float(self.limit_array[channel]), LIMIT)

    def saturated(self, sample: int, channel: str, value: float, span: float) -> None:
        """A command computed at ``sample`` would saturate ``channel``'s D/A converter."""
        self._record(sample, channel, float(value), float(span), SATURATION)

    def _record(self, sample: int, channel: str, value: float, limit: float, reason: str) -> None:
        if self.tripped and (not self.events or self.events[-1].sample != sample):
            return
        self.tripped = True
        self.events.append(Event(sample * self.period, int(sample), channel, value, limit, reason))

    @property
    def rms(self) -> dict[str, float]:
        """Root mean square of each channel over the samples seen (NaN before the first)."""
        n = self.count or math.nan
        return {name: float(math.sqrt(s / n)) for name, s in zip(self.channels, self._sum_squares)}

    @property
    def std(self) -> dict[str, float]:
        """Standard deviation (population) of each channel over the samples seen (Welford's update)."""
        n = self.count or math.nan
        return {name: float(math.sqrt(max(m2, 0.0) / n)) for name, m2 in zip(self.channels, self._m2)}
