"""A test on the rig, with the digital controller in the loop or without one.

The table is driven by a periodic displacement command; the rig is linear, so its response is the
sum of two parts:

- the **drive part**, the exact periodic steady state of the rig to the drive with u = 0
  (:func:`~aseismic.lab.testbed.periodic_response` on the fine grid), with each sensor's noise
  floor, through the DSP's anti-aliasing filters (run over two periods so they are in steady state
  too);
- the **control part**, the response to the command from rest: the rig and the anti-aliasing
  filters discretized exactly on the fine grid (zero-order hold), the command updated a latency
  after each sampling instant and held; the recursion lifted to the DSP's period is the plant the
  controller is closed around (:func:`~aseismic.digital.run_closed_loop`, compiled: the DSP's
  sample as :meth:`DigitalController.step` runs it, with its A/D and D/A converters and supervisory
  monitor).

At each sampling instant the controller reads the two parts' sum, as the DSP's A/D converters
would. With no controller (uncontrolled, zeroed control) only the drive part exists. The run lasts
``settle`` seconds plus one drive period; rms values are taken over the last period. A transient
(an earthquake) is run as the first ``duration`` seconds of a drive padded with zeros to a period
long enough for the rig to come to rest (``settle=0``): from rest, the peaks over the run.

Why this is not the closed-loop engine (:mod:`aseismic.simulation`): neither part is time stepping.
The rig is linear, so its drive part is its exact periodic steady state (one FFT, no transient to
wait out) and its control part the exact lifted recursion of :func:`~aseismic.digital.run_closed_loop`
(the rig discretized under the held, delayed command); the engine's fixed-step integration, built
for nonlinear devices, would only approximate both.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg
import scipy.signal

from aseismic import _validate
from aseismic.digital import DigitalController, DiscretePlant, run_closed_loop
from aseismic.errors import InputError, InputTypeError
from aseismic.lab.rig import Rig
from aseismic.lab.testbed import periodic_response, with_sensor_noise
from aseismic.linear_systems import matrices
from aseismic.measure.acquisition import AntiAliasFilter
from aseismic.measured import TestRecord

__all__ = ["RigRun", "logged_run", "rig_test"]


@dataclasses.dataclass(frozen=True, eq=False)
class RigRun:
    """A test: at the controller's rate ``fs``, the ``measured`` channels (SI, as the sensors and the
    anti-aliasing filters give them, noise included), the ``truth`` (SI, the rig's own state, for
    what no sensor measures: x1–x3, d1–d3), the command ``u`` (V), the monitor's events and rms
    values over the last drive period (``rms``: measured where a sensor exists, else truth) and, with
    a controller, the spectral radius of the sampled closed loop without its converters (below 1:
    stable on the rig, with every mode and the latency)."""

    fs: float
    measured: dict[str, np.ndarray]
    truth: dict[str, np.ndarray]
    u: np.ndarray
    events: tuple
    rms: dict[str, float]
    peak: dict[str, float]
    period_samples: int
    spectral_radius: float | None = None

    def band_rms(self, channel: str, band) -> float:
        """The rms of ``channel`` (measured where a sensor exists, else truth; ``"u"`` the command)
        over the last drive period, counting only its spectral lines in ``band`` = (low, high] Hz
        (exact for a periodic drive: the lines of one period are the drive's)."""
        signals = {**self.truth, **self.measured, "u": self.u}
        if channel not in signals:
            raise InputError(f"unknown channel {channel!r}; the run has {sorted(signals)}", field="channel")
        low, high = (_validate.non_negative(v, "band") for v in band)
        if high <= low:
            raise InputError(f"must be (low, high) with high > low, got {band!r}", field="band")
        period = np.asarray(signals[channel][-self.period_samples:], dtype=float)
        lines = np.fft.rfft(period) / period.size
        frequency = np.fft.rfftfreq(period.size, 1.0 / self.fs)
        inside = (frequency > low) & (frequency <= high)  # low ≥ 0: the mean line is never counted
        power = 2.0 * np.abs(lines[inside]) ** 2
        power[frequency[inside] == self.fs / 2] /= 2.0  # the Nyquist line has no mirror
        return float(np.sqrt(np.sum(power)))


def rig_test(rig: Rig, drive: np.ndarray, analog_fs: float, *, fs: float, attached: bool,
             controller: DigitalController | None = None, settle: float = 10.0, duration: float | None = None,
             antialias: AntiAliasFilter | None = None, seed: int = 0) -> RigRun:
    """Run ``rig`` under the periodic table ``drive`` (m, at ``analog_fs``) for ``settle`` s plus one
    period (or only the first ``duration`` s), sampled at ``fs`` (an integer divisor of
    ``analog_fs``), with ``controller`` (its inputs name measured channels, in volts; its one output
    is the command u) or none (u = 0). ``antialias``: the DSP's input filters (default: elliptic,
    order 4, at 0.3 fs); ``seed``: the sensor noise."""
    fine = _validate.positive(analog_fs, "analog_fs")
    rate = _validate.positive(fs, "fs")
    ratio = fine / rate
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 2:
        raise InputError(f"must be an integer multiple (≥ 2) of fs = {rate:g} Hz, got {fine:g} Hz",
                         field="analog_fs")
    ratio = int(round(ratio))
    values = _validate.finite_array(drive, "drive", ndim=1, min_size=2 * ratio)
    values = values[: values.size - values.size % ratio]
    if controller is not None:
        if not attached:
            raise InputError("needs the actuator attached", field="controller")
        if abs(controller.fs - rate) > 1e-9 * rate:
            raise InputError(f"runs at {controller.fs:g} Hz, the test at {rate:g} Hz", field="controller")
        if list(controller.outputs) != ["u"]:
            raise InputError(f"must have the one output 'u', has {list(controller.outputs)}", field="controller")
        unknown = [name for name in controller.inputs if name not in rig.sensors]
        if unknown:
            raise InputError(f"reads {unknown}, which the rig does not measure ({sorted(rig.sensors)})",
                             field="controller")
    filt = antialias or AntiAliasFilter(0.3 * rate, order=4)
    period = values.size // ratio
    samples = int(np.ceil(_validate.non_negative(settle, "settle") * rate)) + period
    if duration is not None:
        samples = min(samples, int(np.ceil(_validate.positive(duration, "duration") * rate)))
    plant = rig.plant(attached)
    reported = list(plant.output_labels)
    measured_names = [name for name in reported if name in rig.sensors]
    truth_names = [name for name in reported if name not in rig.sensors]
    drive_part = _drive_part(rig, plant, values, fine, ratio, samples, measured_names, truth_names, filt, seed)
    radius = None
    if controller is None:
        control = {name: np.zeros(samples) for name in reported}
        u, events = np.zeros(samples), ()
    else:
        control, u, events, radius = _control_part(rig, plant, controller, drive_part, fine, ratio, samples, filt)
    measured = {name: drive_part[name] + control[name] for name in measured_names}
    truth = {name: drive_part[name] + control[name] for name in truth_names}
    rms, peak = _statistics({**measured, **truth, "u": u}, period)
    return RigRun(rate, measured, truth, u, events, rms, peak, period, radius)


def _statistics(signals: dict[str, np.ndarray], period: int) -> tuple[dict[str, float], dict[str, float]]:
    """Each signal's rms over its last ``period`` samples (all of it when shorter) and its peak."""
    rms = {name: float(np.sqrt(np.mean(series[max(0, series.size - period):] ** 2)))
           for name, series in signals.items()}
    peak = {name: float(np.max(np.abs(series))) for name, series in signals.items()}
    return rms, peak


def logged_run(record: TestRecord, period_samples: int) -> RigRun:
    """A closed-loop test as a laboratory logged it: its measured channels (SI) and the command
    ``u`` (V) at the controller's rate, rms values over the last ``period_samples`` (one drive
    period; the whole log when it is shorter, as for a transient), peaks over the whole log.

    What only a rig knows is absent: no ``truth`` (what no sensor measured), no monitor events, no
    spectral radius.

    Parameters
    ----------
    record : TestRecord
        The log: one channel per sensor in SI and the command ``u``, at ``record.fs`` (Hz).
    period_samples : int
        Samples of one drive period at ``record.fs``, at least 1.

    Returns
    -------
    RigRun

    Raises
    ------
    InputTypeError
        ``record`` is not a TestRecord.
    InputError
        On ``tests.<name>`` when the log has no command ``u`` or nothing else; on ``period_samples``
        when it is not a positive integer.

    Examples
    --------
    >>> import numpy as np
    >>> from aseismic.measured import TestRecord
    >>> log = TestRecord("controlled", 1000.0, "xg_dd", {"xg_dd": np.ones(6), "a1": [5, 0, 3, -3, 3, -3],
    ...                                                  "u": np.zeros(6)})
    >>> run = logged_run(log, 4)
    >>> run.rms["a1"], run.peak["a1"], run.truth
    (3.0, 5.0, {})
    """
    if not isinstance(record, TestRecord):
        raise InputTypeError(f"must be a TestRecord, got {type(record).__name__}", field="record")
    period = _validate.integer_in(period_samples, 1, 2**62, "period_samples")
    measured = {name: values for name, values in record.channels.items() if name != "u"}
    if "u" not in record.channels or not measured:
        raise InputError(f"a closed-loop log needs the command 'u' and the measured channels; it has "
                         f"{sorted(record.channels)}", field=f"tests.{record.name}")
    rms, peak = _statistics({**measured, "u": record["u"]}, period)
    return RigRun(record.fs, measured, {}, record["u"], (), rms, peak, period)


def _drive_part(rig, plant, drive, fine, ratio, samples, measured_names, truth_names, filt, seed):
    """The drive part at the sampling instants, SI: measured channels with noise, filtered."""
    outputs = measured_names + truth_names
    analog = dict(zip(outputs, periodic_response(plant[outputs, "drive"], drive, fine)))
    noise = {name: rig.sensors[name].noise for name in measured_names}
    seeds = np.random.SeedSequence(seed).generate_state(len(outputs))
    doubled = {name: np.tile(analog[name], 2) for name in measured_names}
    noisy = with_sensor_noise(doubled, fine, noise, (0.0, 0.5 * fine), seeds)
    sos = filt.sos(fine)
    period = drive.size // ratio
    reps = -(-samples // period)
    parts = {}
    for name in outputs:
        if name in noisy:
            steady = scipy.signal.sosfilt(sos, noisy[name])[drive.size:]
        else:
            steady = analog[name]
        parts[name] = np.tile(steady[::ratio], reps)[:samples]
    return parts


def _control_part(rig, plant, controller, drive_part, fine, ratio, samples, filt):
    """The control part by the lifted recursion, and the commands; raises SimulationError if the
    closed loop diverges."""
    inputs = list(controller.inputs)
    names = list(plant.output_labels)
    column = plant[names, "u"]
    c, d = np.asarray(column.C, float), np.asarray(column.D, float)[:, 0]
    step, step_in, read, read_u = _filtered_fine_system(column, [names.index(name) for name in inputs], filt, fine)
    gains = np.array([rig.sensors[name].gain for name in inputs])
    lifted, before, after = _lift(step, step_in, ratio, _update_step(controller, ratio))
    radius = _spectral_radius(lifted, before, after, read * gains[:, None], read_u * gains, controller)
    report = np.hstack([c, np.zeros((len(names), step.shape[0] - c.shape[1]))])
    sampled = _sampled_rig(lifted, before, after, read, read_u, np.vstack([report, read]), np.concatenate([d, read_u]))
    drive_measured = np.column_stack([drive_part[name] for name in inputs]) if inputs else np.zeros((samples, 0))
    run = run_closed_loop(controller, sampled, drive_measured, gains)
    # the rig's outputs, then what the sensors read through their filters (it replaces a measured output's truth)
    control = dict(zip(names + inputs, run.outputs.T))
    return control, run.commands[:, 0], run.events, radius


def _sampled_rig(lifted, before, after, read, read_u, record, record_u) -> DiscretePlant:
    """The lifted recursion as the closed loop's plant: the exogenous input is the drive part of what
    the sensors read (added to the control part's ``read z + read_u h``); ``record z + record_u h``
    is recorded, h the command held from the previous sample."""
    size, count = lifted.shape[0], read.shape[0]
    return DiscretePlant(a=lifted, bw=np.zeros((size, count)), bh=before[:, None], bu=after[:, None], cy=read,
                         dyw=np.eye(count), dyh=read_u[:, None], co=record, dow=np.zeros((record.shape[0], count)),
                         doh=record_u[:, None], dou=np.zeros((record.shape[0], 1)))


def _filtered_fine_system(column, rows, filt, fine):
    """One fine step of the rig's command column (zero-order hold) with the anti-aliasing filter of
    each measured output ``rows``: z ← step z + step_in u, on z = [x; filter states by channel], and
    what a sampling instant reads, ``read z + read_u u`` (SI)."""
    a, b, c, d = matrices(column)
    phi, gamma = _zero_order_hold(a, b[:, 0], 1.0 / fine)
    a_f, b_f, c_f, d_f = filt.state_space(fine)
    n, order = phi.shape[0], a_f.shape[0]
    size = n + order * len(rows)
    step, step_in = np.zeros((size, size)), np.zeros(size)
    step[:n, :n], step_in[:n] = phi, gamma
    read, read_u = np.zeros((len(rows), size)), np.zeros(len(rows))
    for j, row in enumerate(rows):
        block = slice(n + j * order, n + (j + 1) * order)
        step[block, block] = a_f
        step[block, :n] = b_f @ c[row:row + 1]
        step_in[block] = b_f[:, 0] * d[row, 0]
        read[j, block] = c_f[0]
        read[j, :n] = d_f[0, 0] * c[row]
        read_u[j] = d_f[0, 0] * d[row, 0]
    return step, step_in, read, read_u


def _spectral_radius(lifted, before, after, read, read_u, controller) -> float:
    """Largest |eigenvalue| of the sampled loop on [z; controller state; previous command]:
    y = read z + read_u u_prev, u = C x_c + D y, x_c ← A x_c + B y, z ← L z + b_old u_prev + b_new u."""
    a, b, c, d = controller.A, controller.B, controller.C, controller.D
    n, m = lifted.shape[0], a.shape[0]
    # u = c x_c + d (read z + read_u u_prev)
    u_z, u_x, u_prev = d @ read, c, d @ read_u[:, None]
    loop = np.zeros((n + m + 1, n + m + 1))
    loop[:n, :n] = lifted + np.outer(after, u_z[0])
    loop[:n, n:n + m] = np.outer(after, u_x[0])
    loop[:n, n + m] = before + after * u_prev[0, 0]
    loop[n:n + m, :n] = b @ read
    loop[n:n + m, n:n + m] = a
    loop[n:n + m, n + m] = (b @ read_u[:, None])[:, 0]
    loop[n + m, :n], loop[n + m, n:n + m], loop[n + m, n + m] = u_z[0], u_x[0], u_prev[0, 0]
    return float(np.max(np.abs(np.linalg.eigvals(loop))))


def _update_step(controller: DigitalController, ratio: int) -> int:
    """The fine step within a period at which the D/A updates: the latency's fraction of a period,
    at least one fine step (the measurement is read before the command it produces)."""
    if controller.delay_samples:
        raise InputError("has a latency of a whole sample or more; the rig test supports less than one period",
                         field="controller.latency")
    return max(1, int(round(controller.delay_fraction * ratio)))


def _zero_order_hold(a, b, dt):
    n = a.shape[0]
    block = np.zeros((n + 1, n + 1))
    block[:n, :n], block[:n, n] = a * dt, b * dt
    exponential = scipy.linalg.expm(block)
    return exponential[:n, :n], exponential[:n, n]


def _lift(step, step_in, ratio, update):
    """One period of ``ratio`` fine steps: z ← L z + B_old u_old + B_new u_new, the new command
    held from fine step ``update`` on."""
    lifted = np.eye(step.shape[0])
    before = np.zeros(step.shape[0])
    after = np.zeros(step.shape[0])
    for j in range(ratio):
        lifted = step @ lifted
        before = step @ before + (step_in if j < update else 0.0)
        after = step @ after + (0.0 if j < update else step_in)
    return lifted, before, after
