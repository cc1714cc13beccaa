"""The closed-loop engine: a linear plant with named signals, nonlinear devices attached by signal
name, a controller at its own rate, command laws between controller and devices, noisy sensors.

>>> from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
>>> from aseismic.excitation import el_centro
>>> plant = three_story_mr_benchmark().state_space()
>>> response = simulate(plant, el_centro().time_compressed(5))
>>> round(response.peaks(["x3"])["x3"] * 100, 3)  # cm
0.92
"""

from __future__ import annotations

import dataclasses
import math
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import control as ct
import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic._validate import diverged, environment_limit, finite_array, finite_number, non_negative, positive
from aseismic.devices._kernels import MAX_SUBSTEPS_VARIABLE, max_substeps
from aseismic.digital.controller import DigitalController, matrices_only
from aseismic.errors import InputError, InputTypeError, SimulationError
from aseismic.excitation import GroundMotion
from aseismic.semiactive.laws import CommandLaw, ConstantVoltage, PrescribedCommand
from aseismic.signals import GROUND_ACCELERATION, index, indices
from aseismic.simulation import _kernels
from aseismic.simulation.discretize import first_order_hold
from aseismic.simulation.response import Response

if TYPE_CHECKING:
    from aseismic.devices.models import DamperModel

DEFAULT_STEP = 2e-4  # s; five steps per 1 kHz controller sample, converged (tests/simulate)
DEFAULT_OUTPUT_RATE = 1000.0
MIN_CONTROLLER_SAMPLES = 2
# Work limits, raised by the environment: 5e7 steps is ~30 s of the Table 8.1 loop.
MAX_STEPS_VARIABLE, DEFAULT_MAX_STEPS = "ASEISMIC_MAX_STEPS", 5e7
MAX_MEMORY_VARIABLE, DEFAULT_MAX_MEMORY_GB = "ASEISMIC_MAX_MEMORY_GB", 4.0
VELOCITY_WINDOW_S = 1.0  # s; the ground velocity behind the device sub-step estimate (_check_device_work)


@dataclass(frozen=True)
class CommandDriver:
    """A first-order stage between a device's command law and the device: the driver's output
    ``i`` (its own unit, e.g. a coil's current in A) follows its target ``i* = clip(v / gain, 0,
    limit)``, ``v`` the law's command, as ``di/dt = (i* − i) / time_constant``, and the device
    sees ``gain · i``.

    The loop integrates the lag exactly over each step with the command held; the device sees the
    driver's output at the step's ends, and over the step its midpoint value ``gain (i(t) +
    i(t + h)) / 2``, held. The driver's output is recorded as ``<input>_driver``.

    Parameters
    ----------
    time_constant : float
        The lag's time constant tau (s), positive.
    gain : float
        The device's command per unit of the driver's output (e.g. V/A), positive.
    limit : float
        The largest output (its unit), positive; default unbounded.
    initial : float
        The output at t = 0 (its unit), in [0, limit]; default 0.

    Raises
    ------
    InputError
        On ``time_constant``, ``gain``, ``limit`` or ``initial`` out of range.

    Examples
    --------
    A coil's current 0–1 A for 0–3 V, with a 2 ms lag:

    >>> driver = CommandDriver(2e-3, gain=3.0, limit=1.0)
    >>> driver.target(4.5), driver.target(1.5)
    (1.0, 0.5)
    """

    time_constant: float
    gain: float
    limit: float = math.inf
    initial: float = 0.0

    def __post_init__(self):
        positive(self.time_constant, "driver.time_constant")
        positive(self.gain, "driver.gain")
        limit = math.inf if self.limit == math.inf else positive(self.limit, "driver.limit")
        if not limit >= non_negative(self.initial, "driver.initial"):
            raise InputError(f"must be at most the limit {limit:g}, got {self.initial:g}", field="driver.initial")

    def target(self, command: float) -> float:
        """The output (its unit) the driver settles at under ``command`` (the device's unit, e.g. V)."""
        return min(max(float(command) / self.gain, 0.0), self.limit)


@dataclass(frozen=True)
class PlacedDevice:
    """A nonlinear device placed in a plant by signal names.

    The device sees the plant outputs ``displacement`` and ``velocity``, pushes the plant input
    ``force_input`` with its force, and takes its voltage from ``law``, directly or through a
    ``driver``: ``f = F(q, x, ẋ, v)``, its states ``q̇`` by the model's equations
    (:mod:`aseismic.devices`).

    Parameters
    ----------
    model : DamperModel
        The device's parameters (``aseismic.devices``).
    force_input : str
        The plant input its force f (N) enters.
    displacement, velocity : str
        The plant outputs that are its displacement (m) and velocity (m/s).
    law : CommandLaw
        Its voltage (V) per sample; default 0 V.
    driver : CommandDriver, optional
        A first-order stage between the law and the device; default none (the device sees the
        law's command).
    initial_state : array_like of float, optional
        The device's internal states at t = 0 (the model's units); default the model's
        ``initial_state()``.

    Raises
    ------
    InputError
        On ``model``, ``law`` or ``driver`` of the wrong kind, or ``initial_state`` of the wrong
        size or not finite.

    Examples
    --------
    >>> from aseismic.dissertation.chapter_7_8.dampers import DAMPERS
    >>> PlacedDevice(DAMPERS["table-7.2"], "f", "d1", "d1_dot").command_channel
    'f_command'
    """

    model: DamperModel
    force_input: str
    displacement: str
    velocity: str
    law: CommandLaw = field(default_factory=lambda: ConstantVoltage(0.0))
    driver: CommandDriver | None = None
    initial_state: tuple | None = None

    def __post_init__(self):
        if not all(hasattr(self.model, name) for name in ("kind", "to_array", "n_states", "initial_state")):
            raise InputError(f"must be a damper parameter set (aseismic.devices), got {type(self.model).__name__}",
                             field="model")
        if not isinstance(self.law, CommandLaw):
            raise InputError(f"must be a command law (aseismic.semiactive), got {type(self.law).__name__}",
                             field="law")
        if self.driver is not None and not isinstance(self.driver, CommandDriver):
            raise InputError(f"must be a CommandDriver, got {type(self.driver).__name__}", field="driver")
        if self.initial_state is not None:
            values = finite_array(self.initial_state, "initial_state", ndim=1, min_size=0)
            if values.size != self.model.n_states:
                raise InputError(f"must hold the model's {self.model.n_states} states, got {values.size}",
                                 field="initial_state")
            object.__setattr__(self, "initial_state", tuple(values.tolist()))

    @property
    def command_channel(self) -> str:
        return f"{self.force_input}_command"


@dataclass(frozen=True)
class _Layout:
    """Which plant rows and columns the kernel uses, in its input order."""

    input_names: list[str]
    input_columns: list[int]
    n_devices: int


def _layout(plant, excitation_input, devices, direct) -> _Layout:
    inputs = list(plant.input_labels)
    names = [excitation_input] + [d.force_input for d in devices] + list(direct)
    for position, name in enumerate(names):
        if names.index(name) != position:
            raise InputError(f"plant input {name!r} is driven twice", field="devices")
    columns = indices(names, inputs, "plant inputs")
    return _Layout(names, columns, len(devices))


def _rows(plant, names, layout, field_name):
    outputs = list(plant.output_labels)
    c_rows, d_rows = [], []
    for name in names:
        if name in outputs:
            i = outputs.index(name)
            c_rows.append(np.asarray(plant.C)[i])
            d_rows.append(np.asarray(plant.D)[i, layout.input_columns])
        elif name in layout.input_names:  # a measured plant input, e.g. the device force
            c_rows.append(np.zeros(plant.nstates))
            d_rows.append(np.eye(len(layout.input_names))[layout.input_names.index(name)])
        else:
            raise InputError(f"unknown signal {name!r}; plant outputs are {outputs}", field=field_name)
    shape = (len(names), plant.nstates), (len(names), len(layout.input_names))
    return np.array(c_rows, dtype=float).reshape(shape[0]), np.array(d_rows, dtype=float).reshape(shape[1])


def step_for_rate(fs: float, largest: float = DEFAULT_STEP) -> float:
    """The largest integration step, at most ``largest``, that divides the period of a controller
    at ``fs``, so that it samples exactly on steps: ``T/⌈T/largest⌉`` with ``T = 1/fs``.

    Parameters
    ----------
    fs : float
        The controller's rate (Hz).
    largest : float
        The longest step allowed (s).

    Returns
    -------
    float
        The step (s).

    Raises
    ------
    InputError
        On ``fs`` or ``step`` (``largest``) if not positive.

    Examples
    --------
    >>> step_for_rate(1000.0), step_for_rate(300.0) * 300 * 17
    (0.0002, 1.0)
    """
    period = 1.0 / positive(fs, "fs")
    return period / math.ceil(period / positive(largest, "step") * (1.0 - 1e-12))


def _steps_per_period(period: float, step: float, field_name: str) -> int:
    """How many integration steps make up ``period``; it must be a whole multiple of the step (a
    rate above the integration rate would run the controller in slow motion)."""
    count = int(round(period / step))
    if count < 1 or abs(count * step - period) > 1e-9 * period:
        raise InputError(f"{1.0 / period:g} Hz is not a whole fraction of the integration rate {1.0 / step:g} Hz "
                         f"(step {step:g} s); choose a step that divides its period (simulate.step_for_rate)",
                         field=field_name)
    return count


def _check_work(n_steps: int, n_records: int, channels: int, step: float) -> None:
    """Refuse a run whose steps or recorded histories exceed the limits (raised by environment)."""
    max_steps = environment_limit(MAX_STEPS_VARIABLE, DEFAULT_MAX_STEPS)
    if n_steps > max_steps:
        raise SimulationError(f"the run needs {n_steps:.3g} integration steps of {step:g} s, above the limit "
                              f"{max_steps:.3g}; shorten the record or raise the limit with {MAX_STEPS_VARIABLE}",
                              field="duration")
    history_bytes = 8.0 * (n_steps + 1 + n_records * channels)
    max_bytes = environment_limit(MAX_MEMORY_VARIABLE, DEFAULT_MAX_MEMORY_GB) * 2**30
    if history_bytes > max_bytes:
        raise SimulationError(f"the run needs {history_bytes / 2**30:.3g} GiB for its excitation and histories, "
                              f"above the limit {max_bytes / 2**30:.3g} GiB; lower output_rate, shorten the record "
                              f"or raise the limit with {MAX_MEMORY_VARIABLE}", field="duration")


def _check_device_work(devices: list[PlacedDevice], excitation: GroundMotion, n_steps: int, step: float,
                       velocity_bound: float | None) -> None:
    """Refuse a device whose RK4 sub-steps would explode (a stiff parameter set), before the loop.

    The loop takes ``ceil(step rho)`` sub-steps per step with ``rho`` the rate bound at the current
    sliding velocity (``devices._kernels.rate_bound``). Before the run that velocity is unknown; the
    estimate takes ``velocity_bound`` or else the record's peak ground velocity (the integral of its
    acceleration, forgetting with the time constant VELOCITY_WINDOW_S), the scale of a device's
    velocity in a building, and the largest voltage the device sees (``_largest_command``).
    """
    from aseismic.devices import _kernels as device_kernels
    from aseismic.devices.prescribed import check_substeps, sliding_velocity_offset

    stateful = [d for d in devices if d.model.n_states]
    if not stateful:
        return
    if velocity_bound is None:
        from scipy.signal import lfilter

        dt = excitation.dt  # a leaky integral: an uncorrected or noise record's velocity drifts, a building's doesn't
        leak = math.exp(-dt / VELOCITY_WINDOW_S)
        bound = float(np.max(np.abs(lfilter([dt], [1.0, -leak], excitation.acceleration))))
        basis = f"the record's peak ground velocity {bound:.3g} m/s"
    else:
        bound, basis = velocity_bound, f"the velocity bound {velocity_bound:.3g} m/s"
    for device in stateful:
        command = _largest_command(device)
        velocity = bound + sliding_velocity_offset(device.model, 0.0, command)
        rate = float(device_kernels.rate_bound(device.model.kind, device.model.to_array(), velocity, command))
        per_step = max(1.0, math.ceil(step * rate - 1e-9))
        check_substeps(n_steps * per_step, step / per_step,
                       f"the device {device.force_input!r} (estimated at {basis})", "devices")


def _largest_command(device: PlacedDevice) -> float:
    """The largest command ``device`` sees (V): its law's, through its driver where it has one."""
    command = float(device.law.parameter)
    return command if device.driver is None else device.driver.gain * device.driver.target(command)


def _exact_stride(excitation: GroundMotion, step: float, n_steps: int, periods: list[int]) -> int:
    """How many steps of a loop with no nonlinear device one exact step may span: the most that
    divides every one of ``periods`` (steps per record, per controller sample) and the record's
    sample interval, so that the excitation stays linear over each step (the first-order hold is
    then exact, and the response the same as at ``step`` up to rounding); 1 where the record's
    interval is no whole number of steps, or the run goes past the record's end (beyond it the
    excitation drops to zero within one step)."""
    samples = excitation.dt / step
    whole = round(samples)
    if whole < 1 or abs(samples - whole) > 1e-9 * samples or n_steps * step > excitation.duration * (1 + 1e-12):
        return 1
    return math.gcd(whole, *periods)


@dataclass(frozen=True)
class DiscreteController:
    """The controller as the loop runs it: ``x(k+1) = a x(k) + b y(k)``, demands ``c x(k) + d y(k)``,
    sampled every ``steps_per_sample`` integration steps; ``inputs`` are the measured signals,
    ``outputs`` the demands."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    steps_per_sample: int
    inputs: list[str]
    outputs: list[str]

    @classmethod
    def none(cls) -> "DiscreteController":
        empty = np.zeros((0, 0))
        return cls(empty, empty, empty, empty, 1, [], [])


def _discrete_controller(controller: DigitalController | None, step: float) -> DiscreteController:
    """The controller's matrices (eqs. 2.48–2.49) at its period, a whole number of integration steps."""
    if controller is None:
        return DiscreteController.none()
    controller = matrices_only(controller)
    n_sub = _steps_per_period(controller.period, step, "controller.fs")
    return DiscreteController(controller.A, controller.B, controller.C, controller.D, n_sub,
                              list(controller.inputs), list(controller.outputs))


def _sensor_noise(noise: dict[str, float], offset: dict[str, float], measured: list[str], n_samples: int,
                  seed: int) -> np.ndarray:
    """What each sample adds to the measured signals: the noise's draws less the sensors' offsets."""
    for name, given in (("sensor_noise", noise), ("sensor_offset", offset)):
        unknown = sorted(set(given) - set(measured))
        if unknown:
            raise InputError(f"{name} on unmeasured signal(s) {unknown}; measured: {measured}", field=name)
    rms = np.array([non_negative(noise.get(name, 0.0), f"sensor_noise.{name}") for name in measured])
    zero = np.array([finite_number(offset.get(name, 0.0), f"sensor_offset.{name}") for name in measured])
    if not np.any(rms):  # no noise: the draws times zero, without drawing them
        draws = np.zeros((n_samples, len(measured)))
    else:
        draws = np.random.default_rng(seed).standard_normal((n_samples, len(measured))) * rms
    return draws - zero if np.any(zero) else draws


@dataclass(frozen=True)
class DeviceArrays:
    """The devices and their laws as the compiled loop takes them, one row or entry per device:
    model kinds, parameter vectors (padded), initial internal states (padded), law kinds and
    parameters, the demand each law reads (-1: none), the measured channel holding each
    device's force (-1: the force itself, unmeasured), each law's prescribed command at each
    controller sample (zeros for the other laws) and each device's driver (``_kernels.loop_kernel``)."""

    kinds: np.ndarray
    parameters: np.ndarray
    initial_states: np.ndarray
    law_kinds: np.ndarray
    law_parameters: np.ndarray
    law_demands: np.ndarray
    force_channels: np.ndarray
    histories: np.ndarray
    drivers: np.ndarray


def _device_arrays(devices: list[PlacedDevice], demands: list[str], measured: list[str], step: float,
                   n_samples: int, sample_period: float) -> DeviceArrays:
    kinds = np.array([d.model.kind for d in devices], dtype=np.int64)
    vectors = [d.model.to_array() for d in devices]
    params = np.zeros((len(devices), max([len(v) for v in vectors], default=1)))
    for row, vector in zip(params, vectors):
        row[: len(vector)] = vector
    q0 = np.zeros((len(devices), max([d.model.n_states for d in devices], default=1)))
    for row, device in zip(q0, devices):
        row[: device.model.n_states] = device.model.initial_state() if device.initial_state is None \
            else device.initial_state
    prescribed = [isinstance(d.law, PrescribedCommand) for d in devices]
    histories = np.zeros((len(devices), n_samples if any(prescribed) else 1))
    drivers = np.zeros((len(devices), 4))
    for k, device in enumerate(devices):
        if prescribed[k]:
            histories[k] = device.law.at(np.arange(n_samples) * sample_period)
        if device.driver is not None:
            d = device.driver
            drivers[k] = math.exp(-step / d.time_constant), d.gain, d.limit, d.initial
    return DeviceArrays(
        kinds=kinds, parameters=params, initial_states=q0,
        law_kinds=np.array([d.law.kind for d in devices], dtype=np.int64),
        law_parameters=np.array([d.law.parameter for d in devices], dtype=float),
        law_demands=np.array([index(d.law.demand, demands, "law.demand") if d.law.demand else -1
                              for d in devices], dtype=np.int64),
        force_channels=np.array([measured.index(d.force_input) if d.force_input in measured else -1
                                 for d in devices], dtype=np.int64),
        histories=histories, drivers=drivers)


@dataclass(frozen=True)
class LoopAssembly:
    """A closed loop laid out for an integrator: matrices in the kernel's input order
    ``[excitation, device forces..., direct inputs...]``, device and law arrays, sampled excitation.

    ``step`` is the integrator's: the step asked for, or for a loop without devices a whole
    multiple of it over which the plant is propagated exactly (``_exact_stride``); ``excitation``,
    ``record_every`` and ``controller.steps_per_sample`` count in it."""

    plant: ct.StateSpace
    layout: _Layout
    devices: list
    measured: list[str]
    demands: list[str]
    a: np.ndarray
    b: np.ndarray
    attach_c: np.ndarray
    attach_d: np.ndarray
    meas_c: np.ndarray
    meas_d: np.ndarray
    noise: np.ndarray
    controller: DiscreteController
    device_arrays: DeviceArrays
    direct_demands: np.ndarray
    excitation: np.ndarray  # at every step
    initial_state: np.ndarray  # the plant's, at t = 0
    record_every: int
    record_device_states: bool
    step: float
    provenance: dict


def assemble(plant: ct.StateSpace, excitation: GroundMotion, *, excitation_input: str = GROUND_ACCELERATION,
             devices: list[PlacedDevice] = (), controller: DigitalController | None = None,
             direct: dict[str, str] | None = None, sensor_noise: dict[str, float] | None = None,
             seed: int = 0, step: float = DEFAULT_STEP, output_rate: float = DEFAULT_OUTPUT_RATE,
             duration: float | None = None, initial_state=None, sensor_offset: dict[str, float] | None = None,
             velocity_bound: float | None = None, record_device_states: bool = False) -> LoopAssembly:
    """Check a closed loop's description and lay it out for an integrator; arguments as :func:`simulate`."""
    if not isinstance(plant, ct.StateSpace) or plant.isdtime(strict=True):
        raise InputError("must be a continuous-time control.StateSpace", field="plant")
    if not isinstance(excitation, GroundMotion):
        raise InputError("must be a GroundMotion", field="excitation")
    devices, direct = list(devices), dict(direct or {})
    for device in devices:
        if not isinstance(device, PlacedDevice):
            raise InputTypeError(f"must be a list of PlacedDevice, got {type(device).__name__}", field="devices")
    step = positive(step, "step")
    duration = excitation.duration if duration is None else positive(duration, "duration")
    layout = _layout(plant, excitation_input, devices, direct)
    discrete = _discrete_controller(controller, step)
    measured, demands, n_sub = discrete.inputs, discrete.outputs, discrete.steps_per_sample
    n_steps = int(np.floor(duration / step + 1e-9))
    if n_steps < 1:
        raise InputError(f"the run lasts {duration:.3g} s, less than one integration step ({step:g} s)",
                         field="duration")
    record_every = _steps_per_period(1.0 / positive(output_rate, "output_rate"), step, "output_rate")
    n_records = n_steps // record_every + 1
    _check_work(n_steps, n_records, plant.nstates + plant.ninputs + plant.noutputs + len(devices) + len(demands),
                step)
    _check_device_work(devices, excitation, n_steps, step,
                       None if velocity_bound is None else non_negative(velocity_bound, "velocity_bound"))
    if controller is not None and n_steps // n_sub + 1 < MIN_CONTROLLER_SAMPLES:
        raise InputError(f"the controller would sample {n_steps // n_sub + 1} time(s) in the {duration:g} s run; "
                         f"it needs at least {MIN_CONTROLLER_SAMPLES}", field="controller.fs")
    # nothing nonlinear: the plant is propagated exactly over the longest steps the loop allows
    stride = 1 if devices else _exact_stride(excitation, step, n_steps,
                                             [record_every] + ([n_sub] if controller is not None else []))
    exact_step, n_exact = step * stride, n_steps // stride
    if controller is not None:
        discrete = dataclasses.replace(discrete, steps_per_sample=n_sub // stride)
    attach_c, attach_d = _rows(plant, [s for d in devices for s in (d.displacement, d.velocity)], layout, "devices")
    if np.any(attach_d[:, 1:]):
        raise InputError("a device's displacement or velocity may not depend directly on plant inputs",
                         field="devices")
    meas_c, meas_d = _rows(plant, measured, layout, "controller inputs")
    n_samples = n_steps // n_sub + 1
    if not isinstance(record_device_states, bool):
        raise InputTypeError(f"must be True or False, got {record_device_states!r}", field="record_device_states")
    return LoopAssembly(
        plant=plant, layout=layout, devices=devices, measured=measured, demands=demands,
        a=np.asarray(plant.A, dtype=float),
        b=np.ascontiguousarray(np.asarray(plant.B, dtype=float)[:, layout.input_columns]),
        attach_c=attach_c, attach_d=attach_d, meas_c=meas_c, meas_d=meas_d,
        noise=_sensor_noise(dict(sensor_noise or {}), dict(sensor_offset or {}), measured, n_samples, seed),
        controller=discrete,
        device_arrays=_device_arrays(devices, demands, measured, step, n_samples, n_sub * step),
        direct_demands=np.array(indices(list(direct.values()), demands, "direct"), dtype=np.int64),
        excitation=excitation.at(np.arange(n_exact + 1) * exact_step),
        initial_state=_initial_state(initial_state, plant.nstates),
        record_every=record_every // stride, record_device_states=record_device_states,
        step=exact_step, provenance=dict(excitation=excitation.name, step=step, seed=seed, controller_steps=n_sub),
    )


def _initial_state(values, n_states: int) -> np.ndarray:
    if values is None:
        return np.zeros(n_states)
    state = np.ascontiguousarray(finite_array(values, "initial_state", ndim=1, min_size=0))
    if state.size != n_states:
        raise InputError(f"must hold the plant's {n_states} states, got {state.size}", field="initial_state")
    return state


def simulate(plant: ct.StateSpace, excitation: GroundMotion, *, excitation_input: str = GROUND_ACCELERATION,
             devices: list[PlacedDevice] = (), controller: DigitalController | None = None,
             direct: dict[str, str] | None = None, sensor_noise: dict[str, float] | None = None,
             seed: int = 0, step: float = DEFAULT_STEP, output_rate: float = DEFAULT_OUTPUT_RATE,
             duration: float | None = None, initial_state=None, sensor_offset: dict[str, float] | None = None,
             velocity_bound: float | None = None, record_device_states: bool = False) -> Response:
    """Simulate the closed loop of ``plant`` under ``excitation``.

    ``excitation_input``: the plant input the record drives; ``devices``: the attached
    :class:`PlacedDevice` s; ``controller``: a :class:`~aseismic.digital.DigitalController` (its
    matrices at its period, a whole number of steps; no converters or latency); ``direct``: plant input →
    controller output that drives it without a device (an ideal actuator); ``sensor_noise``: rms of
    white noise added to each measured signal at the controller's samples, drawn with ``seed``;
    ``step``: integration step (s); ``output_rate``: Hz at which histories are recorded (a whole
    number of steps); ``duration``: s, default the record's. The loop starts from the plant state
    ``initial_state`` (default rest at zero) and each device's own initial state.

    Returns every plant output, each device's force and command, and the controller's demands.

    The plant ``ẋ = A x + B u``, ``y = C x + D u`` is propagated exactly over each step with its
    inputs varying linearly (first-order hold: ``x(t+h) = Φ x(t) + Γ0 u(t) + Γ1 (u(t+h) − u(t))``),
    ``u = [ẍg, device forces, direct inputs]``, the record interpolated linearly at the steps. Each
    device's force ``f = F(q, x, ẋ, v)`` and internal states follow its model
    (:mod:`aseismic.devices`), advanced by RK4 on as many sub-steps as its stiffness needs, in a
    predictor–corrector with the plant. The controller samples every ``T/step`` steps, runs
    eqs. 2.48–2.49, ``x_c(k+1) = A_c x_c(k) + B_c y(k)``, demands ``C_c x_c(k) + D_c y(k)``, on the
    measurements y (plus the sensor noise), and holds its demands (zero-order hold) to the next
    sample; each device's command law turns them into its voltage.

    Parameters
    ----------
    plant : control.StateSpace
        A continuous-time system with named inputs and outputs (SI: m, m/s, m/s², N).
    excitation : GroundMotion
        The record driving ``excitation_input`` (m/s²).
    excitation_input : str
        The plant input the record drives; default ``"xg_dd"``.
    devices : list of PlacedDevice
        The nonlinear devices (their forces in N, commands in V), each on its own plant input.
    controller : DigitalController, optional
        The controller (its inputs plant outputs or device-force inputs, its outputs the demands);
        matrices only (:attr:`~aseismic.digital.DigitalController.has_hardware` False), its period a
        whole number of steps (:func:`step_for_rate`). None: no controller.
    direct : dict of str to str, optional
        Plant input → the controller output that drives it directly (an ideal actuator, the demand's
        unit that of the input, e.g. N).
    sensor_noise : dict of str to float, optional
        Controller input → the rms of the Gaussian white noise added to it at each sample (its unit).
    seed : int
        Seed of the sensor noise's generator; default 0.
    step : float
        The integration step h (s); default 2e-4.
    output_rate : float
        The rate the histories are recorded at (Hz, a whole number of steps per record); default 1000.
    duration : float, optional
        The run's length (s); default the record's.
    initial_state : array_like of float, optional
        The plant's state at t = 0 (its units), one value per state; default zeros.
    sensor_offset : dict of str to float, optional
        Controller input → a constant taken off it at each sample (its unit): a sensor zeroed at
        the structure's initial state (an LVDT zeroed, a piezoelectric force ring reading no
        static load).
    velocity_bound : float, optional
        The largest velocity across the devices (m/s) for the estimate of their sub-steps before
        the run; default the record's peak ground velocity (the record an acceleration).
    record_device_states : bool
        Also record the devices' internal states, ``<input>_state<k>`` (the model's units); default
        False.

    Returns
    -------
    Response
        At ``output_rate`` from t = 0: every plant output, each device's force (its plant input's
        name, N), command (``<input>_command``, V) and its driver's output (``<input>_driver``,
        the driver's unit) where it has one, each direct input and the controller's demands; the
        provenance holds the record's name, the step, the seed and the steps per
        controller sample.

    Raises
    ------
    InputError
        Naming the field: ``plant`` (not a continuous ``StateSpace``), ``excitation`` (not a
        ``GroundMotion``), ``devices`` (not a list of :class:`PlacedDevice`, an input driven twice, a
        displacement or velocity that depends directly on a plant input), ``plant inputs`` or
        ``controller inputs`` (an unknown signal), ``controller`` (not a matrices-only
        ``DigitalController``), ``controller.fs`` (a period that is not a whole number of steps, or
        fewer than 2 samples in the run), ``direct``, ``law.demand`` (an unknown demand),
        ``sensor_noise``, ``sensor_offset``, ``initial_state``, ``velocity_bound``, ``step``,
        ``output_rate`` and ``duration`` (out of range), ``record_device_states`` (not a bool).
    SimulationError
        On ``duration`` for a run beyond the step or memory limit (``ASEISMIC_MAX_STEPS``,
        ``ASEISMIC_MAX_MEMORY_GB``); on ``devices`` (estimated before the run, beyond
        ``ASEISMIC_MAX_TOTAL_SUBSTEPS`` in all) or ``devices[i].model`` (beyond
        ``ASEISMIC_MAX_SUBSTEPS`` in one step) for a device too stiff to integrate; on ``plant``, ``direct`` or
        ``devices[i]`` for a state or input that diverged.

    Examples
    --------
    A 5 Hz single-story building (kg, N·s/m, N/m) under the first 5 s of El Centro, then with a
    1 kHz controller pushing ``f = 2000 v1`` (N) through an ideal actuator under floor 1:

    >>> import control as ct
    >>> from aseismic.structures import ShearBuilding
    >>> from aseismic.excitation import el_centro
    >>> plant = ShearBuilding(mass=[1000.0], damping=[[2000.0]], stiffness=[[1.0e6]]).state_space({"f": 1})
    >>> bare = simulate(plant, el_centro(), duration=5.0)
    >>> dsp = DigitalController(ct.ss([], [], [], [[2000.0]], inputs=["v1"], outputs=["fc"]), fs=1000.0)
    >>> damped = simulate(plant, el_centro(), controller=dsp, direct={"f": "fc"}, duration=5.0)
    >>> round(bare.peaks(["x1"])["x1"] * 100, 3), round(damped.peaks(["x1"])["x1"] * 100, 3)  # cm
    (0.737, 0.575)
    """
    with single_threaded_blas():  # OpenBLAS workers left spinning would slow the integrator below
        loop = assemble(plant, excitation, excitation_input=excitation_input, devices=devices,
                        controller=controller, direct=direct, sensor_noise=sensor_noise, seed=seed, step=step,
                        output_rate=output_rate, duration=duration, initial_state=initial_state,
                        sensor_offset=sensor_offset, velocity_bound=velocity_bound,
                        record_device_states=record_device_states)
        hold = _hold(loop)
    cap = max_substeps()
    (outcome,) = _run_group([(0, loop, hold)], cap)  # the batched kernel, one run: one compiled loop
    return _finish(loop, *outcome, cap)


_CHUNK = 8  # runs per batched kernel call in simulate_many
_WORKERS = max(1, os.cpu_count() or 1)  # threads running batched kernel calls
_HOLDS: dict = {}
_HOLDS_LOCK = threading.Lock()
_MAX_HOLDS = 32


def _hold(loop: LoopAssembly) -> tuple:
    """``first_order_hold`` of the loop's plant and step, remembered for the last few plants (a
    study runs one plant many times; the matrix exponential is a tenth of a run)."""
    key = (loop.a.shape, loop.b.shape, loop.a.tobytes(), loop.b.tobytes(), loop.step)
    with _HOLDS_LOCK:  # the batch's worker threads share it
        hold = _HOLDS.get(key)
        if hold is None:
            if len(_HOLDS) >= _MAX_HOLDS:
                _HOLDS.pop(next(iter(_HOLDS)))
            hold = _HOLDS[key] = first_order_hold(loop.a, loop.b, loop.step)  # the kernels only read them
    return hold


def _finish(loop: LoopAssembly, states, inputs, commands, demand_values, driver_values, device_states, status,
            cap: int) -> Response:
    """The response of a finished kernel run, or the SimulationError its status or states call for."""
    if status[0] == _kernels.TOO_MANY_SUBSTEPS:
        step_index, needed, device = int(status[1]), int(status[2]), int(status[3])
        model = loop.devices[device].model
        values = ", ".join(f"{name}={value:.4g}" for name, value in model.to_dict().items())
        raise SimulationError(
            f"device {device} ({loop.devices[device].force_input!r}), {type(model).__name__}({values}), needs "
            f"{needed:.3g} RK4 sub-steps in the plant step at t = {step_index * loop.step:.6g} s, above the limit "
            f"{cap} per step: the parameter set is too stiff to integrate; check it, or raise the limit with "
            f"{MAX_SUBSTEPS_VARIABLE}", field=f"devices[{device}].model")
    if status[0] == _kernels.DIVERGED:
        raise _divergence(loop, int(status[1]), int(status[2]), int(status[3]))
    return response(loop, states, inputs, commands, demand_values, driver_values, device_states)


def _divergence(loop: LoopAssembly, step_index: int, what: int, position: int) -> SimulationError:
    """The error of a run the kernel stopped at ``step_index`` because plant input or state
    ``position`` (``what``: ``_kernels.DIVERGED_INPUT`` or ``DIVERGED_STATE``) diverged."""
    time, step = step_index * loop.step, loop.provenance["step"]  # the step asked for (a linear loop's is exact)
    if what == _kernels.DIVERGED_STATE:
        label = list(loop.plant.state_labels)[position]
        return diverged(f"the plant state {label!r}", time, "plant",
                        f"the closed loop is unstable, or the step {step:g} s too long for it")
    name = loop.layout.input_names[position]
    if position > loop.layout.n_devices:
        return diverged(f"the direct input {name!r}", time, "direct",
                        f"the controller's loop through {name!r} is unstable, or the step {step:g} s too long")
    device = position - 1
    model = type(loop.devices[device].model).__name__
    return diverged(f"the force of device {device} ({name!r}, {model})", time, f"devices[{device}]",
                    f"the device may be too stiff for the mass it pushes at a step of {loop.step:g} s; try a "
                    "smaller step")


def _shape(loop: LoopAssembly, phi) -> tuple:
    """What must agree for loops to share one batched kernel call."""
    c, d = loop.controller, loop.device_arrays
    arrays = (phi, loop.attach_c, loop.attach_d, loop.meas_c, loop.meas_d, c.a, c.b, c.c, c.d, d.parameters,
              d.initial_states, loop.direct_demands, d.drivers)
    return tuple(a.shape for a in arrays) + (loop.noise.shape[1], _kernels.kinds_mask(d.kinds),
                                             loop.record_device_states)


def _stack(arrays, dtype=float) -> np.ndarray:
    if len(arrays) == 1:  # a single run: a view with a leading axis (np.stack's copy is a tenth of a linear run)
        return np.ascontiguousarray(arrays[0], dtype=dtype)[np.newaxis]
    return np.ascontiguousarray(np.stack(arrays), dtype=dtype)


def _padded(arrays, axis: int = 0) -> np.ndarray:
    """Arrays of equal shape but along ``axis`` (0 or the last), zero-padded along it to the longest."""
    if axis and len(arrays) == 1:
        return _stack(arrays)
    if axis:
        return np.moveaxis(_padded([np.moveaxis(a, -1, 0) for a in arrays]), 1, -1).copy()
    out = np.zeros((len(arrays), max(a.shape[0] for a in arrays)) + arrays[0].shape[1:])
    for row, a in zip(out, arrays):
        row[: a.shape[0]] = a
    return out


def simulate_batch(loops: list[LoopAssembly]) -> list[Response]:
    """Run many assembled loops (:func:`assemble`) through the compiled integrator, in parallel
    over the machine's cores, and return their responses in order: each equal to what
    :func:`simulate` returns for the same arguments.

    Loops of one shape (plant order, devices, their state counts and model kinds, controller and
    measurement sizes) share one compiled call; excitations, durations, steps, rates, parameters, devices'
    models and laws, controllers and noise may all differ from loop to loop. Loops of different
    shapes are grouped and run one group after another. The first loop that fails (a device needing
    more sub-steps than the limit, a force or state that diverged) raises its :class:`SimulationError` after
    the batch has run; use :func:`simulate_many` for keyword descriptions of the runs.

    >>> from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    >>> from aseismic.excitation import el_centro
    >>> plant = three_story_mr_benchmark().state_space()
    >>> record = el_centro().time_compressed(5)
    >>> loops = [assemble(plant, record.scaled(k)) for k in (0.5, 1.0)]
    >>> [round(r.peaks(["x3"])["x3"] * 100, 3) for r in simulate_batch(loops)]  # cm
    [0.46, 0.92]
    """
    loops = list(loops)
    for position, loop in enumerate(loops):
        if not isinstance(loop, LoopAssembly):
            raise InputTypeError(f"must be a list of LoopAssembly (simulate.assemble), got {type(loop).__name__} at "
                             f"position {position}", field="loops")
    size = max(1, -(-len(loops) // _WORKERS))
    parts = [loops[i : i + size] for i in range(0, len(loops), size)]
    with single_threaded_blas(), ThreadPoolExecutor(max_workers=len(parts) or 1,
                                                    thread_name_prefix="aseismic-batch") as pool:
        results = list(pool.map(_batch, parts))
    return [response for part in results for response in part]


def _batch(loops: list[LoopAssembly]) -> list[Response]:
    groups = {}
    for position, loop in enumerate(loops):
        hold = _hold(loop)  # one matrix exponential per plant and step
        groups.setdefault(_shape(loop, hold[0]), []).append((position, loop, hold))
    cap = max_substeps()
    results = [None] * len(loops)
    for members in groups.values():
        for (position, loop, _), outcome in zip(members, _run_group(members, cap)):
            results[position] = (loop, outcome)
    return [_finish(loop, *outcome, cap) for loop, outcome in results]


def _run_group(members, cap: int) -> list[tuple]:
    """One batched kernel call for loops of one shape; per loop (states, inputs, commands, demands,
    drivers' outputs, devices' states, status)."""
    loops = [loop for _, loop, _ in members]
    cs, ds = [loop.controller for loop in loops], [loop.device_arrays for loop in loops]
    n_steps = np.array([loop.excitation.shape[0] - 1 for loop in loops], dtype=np.int64)
    record_every = np.array([loop.record_every for loop in loops], dtype=np.int64)
    n_rec = n_steps // record_every + 1
    runs, rows = len(loops), int(n_rec.max())
    ns, nu = loops[0].b.shape
    states = np.zeros((runs, rows, ns))
    inputs = np.zeros((runs, rows, nu))
    commands = np.zeros((runs, rows, ds[0].kinds.shape[0]))
    demands = np.zeros((runs, rows, cs[0].c.shape[0]))
    driven = any(device.driver is not None for loop in loops for device in loop.devices)
    drivers = np.zeros((runs, rows if driven else 0, ds[0].kinds.shape[0]))  # recorded where driven
    device_states = np.zeros((runs, rows if loops[0].record_device_states else 0, ds[0].initial_states.size))
    status = np.zeros((runs, _kernels.STATUS_SIZE), dtype=np.int64)
    kernel = _kernels.loop_kernel(_kernels.kinds_mask(np.concatenate([d.kinds for d in ds])), driven)
    kernel(
        _stack([h[0] for _, _, h in members]), _stack([h[1] for _, _, h in members]),
        _stack([h[2] for _, _, h in members]), _padded([loop.excitation for loop in loops]), n_steps,
        _stack([lp.initial_state for lp in loops]), _stack([lp.attach_c for lp in loops]),
        _stack([lp.attach_d for lp in loops]),
        _stack([lp.meas_c for lp in loops]), _stack([lp.meas_d for lp in loops]),
        _padded([lp.noise for lp in loops]), _stack([c.a for c in cs]), _stack([c.b for c in cs]),
        _stack([c.c for c in cs]), _stack([c.d for c in cs]), _stack([d.kinds for d in ds], np.int64),
        _stack([d.parameters for d in ds]), _stack([d.initial_states for d in ds]),
        _stack([d.law_kinds for d in ds], np.int64), _stack([d.law_parameters for d in ds]),
        _stack([d.law_demands for d in ds], np.int64), _stack([d.force_channels for d in ds], np.int64),
        _stack([lp.direct_demands for lp in loops], np.int64), _padded([d.histories for d in ds], axis=-1),
        _stack([d.drivers for d in ds]), np.array([c.steps_per_sample for c in cs], dtype=np.int64), record_every,
        np.array([lp.step for lp in loops], dtype=float), cap, states, inputs, commands, demands, drivers,
        device_states, status)
    return [(states[r, : n_rec[r]], inputs[r, : n_rec[r]], commands[r, : n_rec[r]], demands[r, : n_rec[r]],
             drivers[r, : n_rec[r]], device_states[r, : n_rec[r]], status[r]) for r in range(runs)]


def simulate_many(runs, **common) -> list[Response]:
    """:func:`simulate` for many runs at once, in parallel over the cores (:func:`simulate_batch`).

    ``runs``: one mapping per run of :func:`simulate`'s arguments (``plant``, ``excitation``,
    ``devices``, ``controller``, ``seed``, ...); ``common``: arguments shared by every run, which a
    run's own mapping overrides. Returns the responses in order, each equal to ``simulate(**common,
    **run)``.

    >>> from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    >>> from aseismic.excitation import el_centro
    >>> record = el_centro().time_compressed(5)
    >>> responses = simulate_many([dict(excitation=record.scaled(k)) for k in (0.5, 1.0, 2.0)],
    ...                           plant=three_story_mr_benchmark().state_space())
    >>> [round(r.peaks(["x3"])["x3"] * 100, 3) for r in responses]  # cm
    [0.46, 0.92, 1.84]
    """
    runs = list(runs)
    for position, run in enumerate(runs):
        if not isinstance(run, dict):
            raise InputTypeError(f"must be a list of dicts of simulate's arguments, got {type(run).__name__} at "
                             f"position {position}", field="runs")
        missing = [name for name in ("plant", "excitation") if name not in {**common, **run}]
        if missing:
            raise InputError(f"run {position} has no {' or '.join(missing)}", field="runs")
    # Assembly is Python (it holds the GIL); the compiled batches do not. Chunks are assembled here
    # while earlier chunks integrate on the worker threads, so every core stays busy. One BLAS
    # limit for all threads: contexts entered and left by several threads would not nest.
    with single_threaded_blas(), ThreadPoolExecutor(max_workers=_WORKERS, thread_name_prefix="aseismic-batch") as pool:
        pending = []
        try:
            for start in range(0, len(runs), _CHUNK):
                loops = []
                for run in runs[start : start + _CHUNK]:
                    arguments = {**common, **run}
                    loops.append(assemble(arguments.pop("plant"), arguments.pop("excitation"), **arguments))
                pending.append(pool.submit(_batch, loops))
        except BaseException:
            for future in pending:
                future.cancel()
            raise
        results = [future.result() for future in pending]
    return [response for chunk in results for response in chunk]


def response(loop: LoopAssembly, states, inputs, commands, demand_values, driver_values, device_states) -> Response:
    """Named channels from recorded plant states and inputs, device commands, controller demands,
    drivers' outputs and (where recorded) devices' internal states."""
    plant = loop.plant
    outputs = _kernels.outputs(states, inputs, np.ascontiguousarray(plant.C, dtype=float),
                               np.ascontiguousarray(np.asarray(plant.D, dtype=float)[:, loop.layout.input_columns]))
    channels = {name: outputs[:, i] for i, name in enumerate(plant.output_labels)}
    for k, name in enumerate(loop.layout.input_names[1:], start=1):
        channels[name] = inputs[:, k]
    n_q = loop.device_arrays.initial_states.shape[1]
    for k, device in enumerate(loop.devices):
        channels[device.command_channel] = commands[:, k]
        if device.driver is not None:
            channels[f"{device.force_input}_driver"] = driver_values[:, k]
        if loop.record_device_states:
            for i in range(device.model.n_states):
                channels[f"{device.force_input}_state{i}"] = device_states[:, k * n_q + i]
    for k, name in enumerate(loop.demands):
        channels[name] = demand_values[:, k]
    time = np.arange(states.shape[0]) * (loop.record_every * loop.step)
    return Response(time, channels, loop.provenance)
