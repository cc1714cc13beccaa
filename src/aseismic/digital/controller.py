"""The controller as a DSP runs it: x ← A x + B y, v = C x + D y with the board around them.

One sample k of :meth:`DigitalController.step`, in this order (the exported C does the same):

1. the measurements y(k) (already through the analog anti-aliasing filters) are converted by the
   A/D converters (:func:`convert_values`; a saturated input is clipped, not a shut-off);
2. the supervisory monitor accounts for them and compares the monitored ones with their limits;
3. the command v = C x + D y is computed; a v that would saturate a D/A converter is a shut-off;
4. if the monitor is tripped (now or before) the command is zero and the latency pipe is cleared;
   otherwise v is quantized by the D/A converters;
5. the command enters the latency pipe: what leaves it is the command issued at sample k − d
   (``d = delay_samples``); the state advances, x ← A x + B y.

Latency: ``latency`` (s) = ``delay_samples`` whole periods + ``delay_fraction`` of one. The whole
periods are the pipe above; the fraction cannot be represented at the loop rate: the D/A updates
``delay_fraction · T`` after the sampling instant and holds (zero-order hold) until its next update.
A closed-loop engine applies it by timing the hold (as :func:`experimental_loop_gain` does at its fine
rate). A board's latency at a rate: :meth:`~aseismic.digital.converters.DspBoard.latency`.

The anti-aliasing filters act on the analog signals, before sampling: :meth:`DigitalController.run`
applies them when given the measurements at a fine ``analog_fs``; samples at the loop rate are taken as
already filtered.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import control as ct
import numpy as np
import scipy.signal

from aseismic import _validate
from aseismic.digital.converters import Converter, ConverterTable, convert_values
from aseismic.digital.emulation import tustin
from aseismic.digital.monitor import Event, SupervisoryMonitor
from aseismic.errors import InputError, InputTypeError
from aseismic.measure import AntiAliasFilter
from aseismic.measured import TestRecord

__all__ = ["ControllerArrays", "ControllerRun", "DigitalController", "matrices_only"]

_FRACTION_TOLERANCE = 1e-9
_METHODS = ("tustin", "zoh")


def _sampled(system: ct.StateSpace, fs, method: str, prewarp_hz) -> ct.StateSpace:
    """The continuous ``system`` sampled at ``fs`` by ``method`` (see :class:`DigitalController`)."""
    if fs is None:
        raise InputError(f"is continuous: give the loop rate fs to sample it ({method})", field="fs")
    if method == "tustin":
        return tustin(system, fs, prewarp_hz)
    if prewarp_hz is not None:
        raise InputError("applies only to Tustin's method", field="prewarp_hz")
    return ct.c2d(system, 1.0 / _validate.positive(fs, "fs"), method="zoh")


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerArrays:
    """Everything a compiled loop (or the C export) needs, as contiguous float64 arrays: the matrices
    of eqs. 2.48–2.49, the period, the whole-sample delay and its fraction, the A/D and D/A tables
    (:class:`ConverterTable`) and the monitor's limits (inf where a channel is not monitored)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    period: float
    delay_samples: int
    delay_fraction: float
    adc: ConverterTable
    dac: ConverterTable
    limits: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class ControllerRun:
    """A run over a record (:meth:`DigitalController.run`): the ``commands`` issued (output name →
    array at the loop rate), the ``measurements`` as converted (input name → array), the monitor's
    ``events``, the sample at which it tripped (None: never) and the rms of each measurement.

    Parameters
    ----------
    fs : float
        The loop rate (Hz): every array holds one value per sample, 1/fs s apart.
    commands : dict of str to numpy.ndarray
        Output name → the commands issued (the output's unit, SI; after the D/A converter and the
        latency pipe, 0 from the trip on).
    measurements : dict of str to numpy.ndarray
        Input name → the measurements as the A/D converters gave them (the input's unit, SI).
    events : tuple of Event
        What tripped the supervisory monitor since the controller's reset (empty: nothing).
    tripped_at : int or None
        The sample (counted from the reset) of the first event; None: never tripped.
    rms : dict of str to float
        Input name → the rms of the converted measurements since the reset (the input's unit).

    Examples
    --------
    >>> import numpy as np
    >>> import control as ct
    >>> dsp = DigitalController(ct.ss([], [], [], [[-2.0]], inputs=["a1"], outputs=["u"]), fs=100.0)
    >>> run = dsp.run({"a1": np.array([0.0, 1.0, 0.5])})  # u = −2 a1, a static gain
    >>> run.fs, run.commands["u"].tolist(), run.tripped_at
    (100.0, [0.0, -2.0, -1.0], None)
    """

    fs: float
    commands: dict[str, np.ndarray]
    measurements: dict[str, np.ndarray]
    events: tuple[Event, ...]
    tripped_at: int | None
    rms: dict[str, float]


class DigitalController:
    """A discrete controller with named inputs and outputs, its sample period and its hardware: the
    one controller type every loop runs.

    It runs eqs. 2.48–2.49, ``x(k+1) = A x(k) + B y(k)``, ``v(k) = C x(k) + D y(k)``, with the board
    of the module docstring around them. A continuous design is sampled at ``fs``: by Tustin
    (``s = (2/T)(z − 1)/(z + 1)``, pre-warped at ``prewarp_hz`` if given) as the DSP emulates it,
    or by zero-order hold (``A = e^{A_c T}``, exact for inputs held over the period).

    Parameters
    ----------
    system : control.StateSpace
        A discrete system (its ``dt`` is the period; ``fs``, if given, must agree) or a continuous
        one (kept as :attr:`continuous`), inputs the measured signals (SI), outputs the commands.
    fs : float, optional
        The loop rate (Hz); required for a continuous ``system``.
    method : {"tustin", "zoh"}
        How a continuous ``system`` is sampled; default ``"tustin"``.
    prewarp_hz : float, optional
        Tustin's pre-warping frequency (Hz).
    adc, dac : mapping, optional
        Input/output name → :class:`Converter` (channels not named have none).
    antialias : AntiAliasFilter or mapping, optional
        One filter for every input, or input name → filter.
    latency : float
        From sampling to the command's update (s, ≥ 0).
    limits : mapping, optional
        Input name → maximum ``|value|`` for the :class:`SupervisoryMonitor`.
    name : str, optional
        Default: the system's.

    Raises
    ------
    InputError
        Naming the argument: a system that is not a ``StateSpace`` or is discrete with ``dt=True``,
        a continuous one without ``fs``, an unknown ``method``, ``prewarp_hz`` with ZOH or a
        discrete system, an ``fs`` that disagrees with the system's period, unknown channels.

    Examples
    --------
    >>> import control as ct
    >>> design = ct.ss([[-10.0]], [[1.0]], [[10.0]], [[0.0]], inputs=["a1"], outputs=["fc"])
    >>> dsp = DigitalController(design, fs=1000.0, method="zoh")
    >>> round(float(dsp.A[0, 0]), 6)  # e^{-10 T}, T = 1 ms
    0.99005
    >>> dsp.step([1.0]), dsp.step([1.0])[0] > 0
    (array([0.]), np.True_)

    The runtime state (controller state, latency pipe, monitor) starts at rest; :meth:`reset`
    returns it there.
    """

    def __init__(self, system: ct.StateSpace, *, fs: float | None = None, method: str = "tustin",
                 prewarp_hz: float | None = None, adc: Mapping[str, Converter] | None = None,
                 dac: Mapping[str, Converter] | None = None, antialias=None, latency: float = 0.0,
                 limits: Mapping[str, float] | None = None, name: str | None = None):
        if not isinstance(system, ct.StateSpace):
            raise InputTypeError(f"must be a control.StateSpace, got {type(system).__name__}", field="system")
        if method not in _METHODS:
            raise InputError(f"must be one of {list(_METHODS)}, got {method!r}", field="method")
        if system.dt in (0, None):
            self.continuous = system
            system = _sampled(system, fs, method, prewarp_hz)
        else:
            if system.dt is True:
                raise InputError("is discrete with an unspecified period (dt=True); give its dt", field="system")
            if prewarp_hz is not None:
                raise InputError("applies only to a continuous system", field="prewarp_hz")
            if fs is not None and abs(_validate.positive(fs, "fs") * system.dt - 1.0) > 1e-9:
                raise InputError(f"is {fs:g} Hz but the discrete system's period is {system.dt:g} s", field="fs")
            self.continuous = None
        self.method = method
        self.system = system
        self.name = str(name or system.name)
        self.period = float(system.dt)
        self.fs = 1.0 / self.period
        self.inputs = tuple(system.input_labels)
        self.outputs = tuple(system.output_labels)
        for field, names in (("system.inputs", self.inputs), ("system.outputs", self.outputs)):
            if len(set(names)) != len(names):
                raise InputError(f"names a signal twice: {list(names)}", field=field)
        self.A, self.B, self.C, self.D = (np.ascontiguousarray(np.asarray(m, dtype=float))
                                          for m in (system.A, system.B, system.C, system.D))
        for key in "ABCD":
            _validate.finite_array(getattr(self, key), f"system.{key}", min_size=0)
        self.adc = self._per_channel(adc, self.inputs, "adc", Converter)
        self.dac = self._per_channel(dac, self.outputs, "dac", Converter)
        if isinstance(antialias, AntiAliasFilter) or antialias is None:
            self.antialias = (antialias,) * len(self.inputs)
        else:
            self.antialias = self._per_channel(antialias, self.inputs, "antialias", AntiAliasFilter)
        self.latency = _validate.non_negative(latency, "latency")
        periods = self.latency / self.period
        whole = math.floor(periods + _FRACTION_TOLERANCE)
        self.delay_samples = int(whole)
        self.delay_fraction = max(0.0, periods - whole) if periods - whole > _FRACTION_TOLERANCE else 0.0
        self.monitor = SupervisoryMonitor(self.inputs, dict(limits or {}), self.period)
        self._adc_table = ConverterTable.of(self.adc)
        self._dac_table = ConverterTable.of(self.dac)
        self.reset()

    @property
    def has_hardware(self) -> bool:
        """Whether anything runs around eqs. 2.48–2.49: a converter, an anti-aliasing filter, a
        latency or a monitored limit (a loop that runs only the matrices refuses such a controller)."""
        return (any(item is not None for item in (*self.adc, *self.dac, *self.antialias)) or self.latency > 0
                or bool(np.isfinite(self.monitor.limit_array).any()))

    @staticmethod
    def _per_channel(given, names, field, kind):
        if given is None:
            return (None,) * len(names)
        if not isinstance(given, Mapping):
            raise InputError(f"must map channel names to {kind.__name__}, got {type(given).__name__}", field=field)
        unknown = [key for key in given if key not in names]
        if unknown:
            raise InputError(f"unknown channel(s) {unknown}; have {list(names)}", field=field)
        for key, value in given.items():
            if value is not None and not isinstance(value, kind):
                raise InputError(f"must be a {kind.__name__}, got {type(value).__name__}", field=f"{field}.{key}")
        return tuple(given.get(name) for name in names)

    # -- the runtime ------------------------------------------------------------------------------

    def reset(self) -> None:
        """Controller state and latency pipe to zero, sample counter to 0, monitor cleared."""
        self.state = np.zeros(self.A.shape[0])
        self._pipe = np.zeros((self.delay_samples, len(self.outputs)))
        self._head = 0
        self.sample = 0
        self.monitor.reset()

    @property
    def tripped(self) -> bool:
        """Whether the supervisory monitor has turned the controller off."""
        return self.monitor.tripped

    def step(self, y) -> np.ndarray:
        """One sample: the measurements ``y`` (in input order, or a mapping name → value) in, the
        commands issued at this sample out (in output order). See the module docstring."""
        if isinstance(y, Mapping):
            missing = [name for name in self.inputs if name not in y]
            if missing:
                raise InputError(f"lacks input(s) {missing}", field="y")
            y = [y[name] for name in self.inputs]
        values = _validate.finite_array(y, "y", ndim=1, min_size=0)
        if values.size != len(self.inputs):
            raise InputError(f"must hold {len(self.inputs)} values ({list(self.inputs)}), got {values.size}", field="y")
        return self.step_values(values)

    def step_values(self, y: np.ndarray) -> np.ndarray:
        """:meth:`step` without its checks, for a loop that already holds a finite float array of
        one value per input (a closed-loop engine calls it every sample)."""
        k = self.sample
        y, _ = convert_values(y, self._adc_table)
        self.monitor.observe(k, y)
        v = self.C @ self.state + self.D @ y
        command, saturated = convert_values(v, self._dac_table)
        self._record_saturations(k, v, saturated)
        if self.monitor.tripped:
            command = np.zeros_like(command)
            self._pipe[:] = 0.0
        if self.delay_samples:
            issued = self._pipe[self._head].copy()
            self._pipe[self._head] = command
            self._head = (self._head + 1) % self.delay_samples
        else:
            issued = command
        self.state = self.A @ self.state + self.B @ y
        self.sample = k + 1
        return issued

    def run(self, measurements, analog_fs: float | None = None, reset: bool = True) -> ControllerRun:
        """Run over a record: ``measurements`` maps every input name to an array (or is a
        :class:`~aseismic.measured.TestRecord`). At the loop rate (``analog_fs`` None) they are the
        samples; at a fine ``analog_fs`` (an integer multiple of ``fs``) they stand for the analog
        signals and pass through the anti-aliasing filters before every ``analog_fs/fs``-th is taken.
        Starts from rest unless ``reset`` is False."""
        if isinstance(measurements, TestRecord):
            if analog_fs is None and abs(measurements.fs * self.period - 1.0) > 1e-9:
                analog_fs = measurements.fs
            measurements = measurements.channels
        if not isinstance(measurements, Mapping):
            raise InputError(f"must map input names to arrays, got {type(measurements).__name__}",
                             field="measurements")
        missing = [name for name in self.inputs if name not in measurements]
        if missing:
            raise InputError(f"lacks input(s) {missing}", field="measurements")
        columns = [_validate.finite_array(measurements[name], f"measurements.{name}", ndim=1)
                   for name in self.inputs]
        if len({column.size for column in columns}) > 1:
            raise InputError("channels have unequal lengths", field="measurements")
        if columns and analog_fs is not None:
            ratio = self.oversampling(analog_fs)
            columns = [(scipy.signal.sosfilt(f.sos(analog_fs), column) if f is not None else column)[::ratio]
                       for f, column in zip(self.antialias, columns)]
        samples = np.column_stack(columns) if columns else np.zeros((0, len(self.inputs)))
        if reset:
            self.reset()
        converted, commands = self._run(samples)
        events = tuple(self.monitor.events)
        tripped = events[0].sample if events else None
        return ControllerRun(self.fs, {name: commands[:, j].copy() for j, name in enumerate(self.outputs)},
                             {name: converted[:, i].copy() for i, name in enumerate(self.inputs)}, events,
                             tripped, self.monitor.rms)

    def _run(self, samples: np.ndarray):
        """:meth:`step_values` over many samples with the same result (tests check it): the conversions and
        the monitor are memoryless, and the state does not depend on the command, so only the state
        recursion is a loop."""
        count = samples.shape[0]
        y, _ = convert_values(samples, self._adc_table)
        v = np.empty((count, len(self.outputs)))
        x, a, b, c, d = self.state, self.A, self.B, self.C, self.D
        for k in range(count):
            v[k] = c @ x + d @ y[k]
            x = a @ x + b @ y[k]
        command, saturated = convert_values(v, self._dac_table)
        already = self.monitor.tripped
        rows = np.flatnonzero(self.monitor.breaches(y).any(axis=1) | saturated.any(axis=1))
        trip = int(rows[0]) if rows.size and not already else None
        # the pipe's commands, then this block's: row k is issued at sample k, the last delay_samples wait
        line = np.vstack([np.roll(self._pipe, -self._head, axis=0), command])
        zero_from = 0 if already and count else trip
        if zero_from is not None:
            line[zero_from:] = 0.0  # the latch: nothing issued from the trip on, the pipe cleared
        self._finish_block(y, v, trip, x, line[count:])
        return y, line[:count]

    def _finish_block(self, converted, computed, trip, state, pipe) -> None:
        """Leave the runtime as :meth:`step_values` would after a block of samples run elsewhere (:meth:`_run`,
        :func:`~aseismic.digital.loop.run_closed_loop`): the monitor accounts for the ``converted``
        inputs (a row per sample) and records the events of row ``trip`` (None: the block did not trip
        it) from them and the ``computed`` commands (v, before the D/A); the state becomes ``state``,
        the latency pipe ``pipe`` (the next command to issue first)."""
        start = self.sample
        self.monitor.accumulate(converted)
        if trip is not None:
            self.monitor.record_breaches(start + trip, converted[trip])
            _, saturated = convert_values(computed[trip], self._dac_table)
            self._record_saturations(start + trip, computed[trip], saturated)
        self.state = state
        self._pipe, self._head = pipe.copy(), 0
        self.sample = start + converted.shape[0]

    def _record_saturations(self, sample: int, computed: np.ndarray, saturated: np.ndarray) -> None:
        """Tell the monitor of each command ``computed`` at ``sample`` that ``saturated`` its D/A."""
        for j in np.flatnonzero(saturated):
            self.monitor.saturated(sample, self.outputs[j], computed[j], self._dac_table.span[j])

    def oversampling(self, analog_fs: float) -> int:
        """``analog_fs / fs`` as an integer (an InputError if it is not one)."""
        fine = _validate.positive(analog_fs, "analog_fs")
        ratio = fine * self.period
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise InputError(f"must be an integer multiple of fs = {self.fs:g} Hz, got {fine:g} Hz", field="analog_fs")
        return int(round(ratio))

    def arrays(self) -> ControllerArrays:
        """The controller as arrays, for a compiled loop (see ``docs/digital.md``)."""
        return ControllerArrays(self.A.copy(), self.B.copy(), self.C.copy(), self.D.copy(), self.period,
                                self.delay_samples, self.delay_fraction, self._adc_table, self._dac_table,
                                self.monitor.limit_array.copy())

    def __repr__(self) -> str:
        return (f"DigitalController({self.name!r}, {self.A.shape[0]} states, inputs {list(self.inputs)}, "
                f"outputs {list(self.outputs)}, fs {self.fs:g} Hz, latency {self.latency:g} s)")


def matrices_only(controller, field: str = "controller") -> DigitalController:
    """``controller``, checked to be a :class:`DigitalController` with no hardware
    (:attr:`DigitalController.has_hardware`), for a loop that runs only its eqs. 2.48–2.49 at its
    period.

    Parameters
    ----------
    controller : DigitalController
    field : str
        The argument named in the error.

    Returns
    -------
    DigitalController
        ``controller``.

    Raises
    ------
    InputError
        On ``field`` for something that is not a DigitalController, or one with hardware.

    Examples
    --------
    >>> import control as ct
    >>> matrices_only(DigitalController(ct.ss([], [], [], [[2.0]]), fs=100.0)).fs
    100.0
    """
    if not isinstance(controller, DigitalController):
        raise InputTypeError(f"must be a DigitalController, got {type(controller).__name__}", field=field)
    if controller.has_hardware:
        raise InputError("has converters, anti-aliasing, latency or limits, which this loop does not run "
                         "(aseismic.digital.run_closed_loop runs them)", field=field)
    return controller
