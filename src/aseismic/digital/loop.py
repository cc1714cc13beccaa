"""The digital controller closed around a discrete linear plant, one compiled loop (numba).

The plant's state ``z`` advances once per controller sample. At sample k, with ``w_k`` a row of
exogenous samples (a drive, the ground), ``h_k`` the command issued at the previous sample (0 at
k = 0) and ``u_k`` the command issued now, in this order::

    y_k     = Cy z_k + Dyw w_k + Dyh h_k             the controller's inputs (SI)
    u_k     = the DSP's command for gains · y_k       (DigitalController.step_values)
    out_k   = Co z_k + Dow w_k + Doh h_k + Dou u_k    what is recorded
    z_{k+1} = A z_k + Bw w_k + Bh h_k + Bu u_k

The DSP's sample is the controller module's (A/D, monitor, v = C x + D y, D/A and its saturation
shut-off, latch, latency pipe, x ← A x + B y); the loop is compiled in :mod:`aseismic.digital._kernels`.
The fraction of a period of latency is the plant's: a plant discretized with the hold's timing
carries it in ``Bh`` and ``Bu`` (the rig test's lifted recursion).

Why this is not the closed-loop engine (:mod:`aseismic.simulation`): it does no time stepping. A
linear plant under a held command is exact at the controller's samples once discretized (``A``,
``Bh``, ``Bu`` above), so one recursion per sample gives the loop with no integration error, the
latency's fraction included; the engine integrates a continuous plant with nonlinear devices on a
fixed step, which for a linear plant could only approximate this.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic import _validate
from aseismic.digital._kernels import closed_loop
from aseismic.digital.controller import DigitalController
from aseismic.digital.converters import ConverterTable
from aseismic.digital.monitor import Event
from aseismic.errors import InputError, InputTypeError, SimulationError

__all__ = ["ClosedLoopRun", "DiscretePlant", "run_closed_loop"]

_SHAPES = (("a", "states", "states"), ("bw", "states", "exogenous"), ("bh", "states", "commands"),
           ("bu", "states", "commands"), ("cy", "inputs", "states"), ("dyw", "inputs", "exogenous"),
           ("dyh", "inputs", "commands"), ("co", "outputs", "states"), ("dow", "outputs", "exogenous"),
           ("doh", "outputs", "commands"), ("dou", "outputs", "commands"))


@dataclasses.dataclass(frozen=True, eq=False)
class DiscretePlant:
    """The plant of the module docstring, one step per controller sample: ``a``, ``bw``, ``bh``,
    ``bu`` advance the state, ``cy``, ``dyw``, ``dyh`` give the controller's inputs, ``co``,
    ``dow``, ``doh``, ``dou`` the recorded outputs. Each is a finite 2-D array (kept as contiguous
    float64); their numbers of states, exogenous inputs, commands, controller inputs and recorded
    outputs must agree.

    At sample k, with ``w_k`` the exogenous samples, ``h_k`` the command issued at the previous
    sample and ``u_k`` the one issued now::

        y_k     = Cy z_k + Dyw w_k + Dyh h_k
        out_k   = Co z_k + Dow w_k + Doh h_k + Dou u_k
        z_{k+1} = A z_k + Bw w_k + Bh h_k + Bu u_k

    Every signal is in its own SI unit (the matrices carry the units between them); a plant with
    nothing of a kind (no states, no exogenous input) has matrices with zero rows or columns.

    Parameters
    ----------
    a : array_like, shape (states, states)
        A: the state over one controller period.
    bw : array_like, shape (states, exogenous)
        Bw: what the exogenous samples w_k (a drive, the ground) add to the next state.
    bh : array_like, shape (states, commands)
        Bh: what the previous sample's command h_k adds (a hold's fraction of a period of latency).
    bu : array_like, shape (states, commands)
        Bu: what the command u_k issued now adds.
    cy : array_like, shape (inputs, states)
        Cy: the controller's inputs y_k from the state.
    dyw : array_like, shape (inputs, exogenous)
        Dyw: from the exogenous samples.
    dyh : array_like, shape (inputs, commands)
        Dyh: from the previous command.
    co : array_like, shape (outputs, states)
        Co: the recorded outputs from the state.
    dow : array_like, shape (outputs, exogenous)
        Dow: from the exogenous samples.
    doh : array_like, shape (outputs, commands)
        Doh: from the previous command.
    dou : array_like, shape (outputs, commands)
        Dou: from the command issued now.

    Raises
    ------
    InputError
        On the matrix (``a``, ``bw``, …) that is not finite and two-dimensional, or whose number of
        states, exogenous inputs, commands, inputs or outputs differs from the others' (an
        :class:`~aseismic.errors.InputTypeError` where it is not numeric).

    Examples
    --------
    >>> plant = DiscretePlant(a=[[0.5]], bw=[[1.0]], bh=[[0.0]], bu=[[1.0]], cy=[[1.0]], dyw=[[0.0]],
    ...                       dyh=[[0.0]], co=[[1.0]], dow=[[0.0]], doh=[[0.0]], dou=[[0.0]])
    >>> plant.sizes
    {'states': 1, 'exogenous': 1, 'commands': 1, 'inputs': 1, 'outputs': 1}
    """

    a: np.ndarray
    bw: np.ndarray
    bh: np.ndarray
    bu: np.ndarray
    cy: np.ndarray
    dyw: np.ndarray
    dyh: np.ndarray
    co: np.ndarray
    dow: np.ndarray
    doh: np.ndarray
    dou: np.ndarray

    def __post_init__(self):
        sizes = {}
        for field, rows, columns in _SHAPES:
            matrix = np.ascontiguousarray(_validate.finite_array(getattr(self, field), field, ndim=2, min_size=0))
            for axis, size in ((rows, matrix.shape[0]), (columns, matrix.shape[1])):
                expected = sizes.setdefault(axis, size)
                if size != expected:
                    raise InputError(f"must be {rows} × {columns}: has {size} {axis}, the plant {expected}",
                                     field=field)
            object.__setattr__(self, field, matrix)

    @property
    def sizes(self) -> dict[str, int]:
        """The numbers of states, exogenous inputs, commands, controller inputs and recorded outputs."""
        return {"states": self.a.shape[0], "exogenous": self.bw.shape[1], "commands": self.bu.shape[1],
                "inputs": self.cy.shape[0], "outputs": self.co.shape[0]}


@dataclasses.dataclass(frozen=True, eq=False)
class ClosedLoopRun:
    """A run of :func:`run_closed_loop`, a row per sample: the ``commands`` issued (a column per
    controller output), the recorded ``outputs``, the controller's inputs as its A/D converters gave
    them (``converted``); the monitor's ``events`` and the sample that tripped it (None: never).

    Parameters
    ----------
    commands : numpy.ndarray, shape (samples, commands)
        The commands u_k issued at each sample (each in its controller output's unit; 0 from the
        trip on, and everywhere without a controller).
    outputs : numpy.ndarray, shape (samples, outputs)
        The recorded outputs out_k (their SI units).
    converted : numpy.ndarray, shape (samples, inputs)
        The controller's inputs, ``gains · y_k`` through the A/D converters (quantized, clipped).
    events : tuple of Event
        What tripped the supervisory monitor (empty: nothing, or no controller).
    tripped_at : int or None
        The sample (from 0) at which the monitor tripped; None: never.

    Examples
    --------
    >>> import numpy as np
    >>> run = ClosedLoopRun(np.zeros((2, 1)), np.ones((2, 1)), np.ones((2, 1)), (), None)
    >>> run.outputs.shape, run.tripped_at
    ((2, 1), None)
    """

    commands: np.ndarray
    outputs: np.ndarray
    converted: np.ndarray
    events: tuple[Event, ...]
    tripped_at: int | None


def run_closed_loop(controller: DigitalController | None, plant: DiscretePlant, exogenous,
                    gains=None) -> ClosedLoopRun:
    """Run ``controller`` closed around ``plant`` from rest (the controller reset, z = 0, h = 0)
    over the rows of ``exogenous`` (samples × the plant's exogenous inputs); ``gains`` (one per
    controller input, default 1) scale y to what the DSP reads. Without a controller the command is
    0. The controller's runtime is left as :meth:`DigitalController.step_values` would leave it.

    Each sample is the recursion of the module docstring: ``y_k = Cy z_k + Dyw w_k + Dyh h_k``;
    the DSP's sample on ``gains · y_k`` (A/D, monitor, ``v = C x + D y`` of eqs. 2.48–2.49, D/A,
    latch, latency pipe) issues u_k; ``out_k = Co z_k + Dow w_k + Doh h_k + Dou u_k``;
    ``z_{k+1} = A z_k + Bw w_k + Bh h_k + Bu u_k``; h_{k+1} = u_k. It is exact at the samples for
    a plant discretized with the controller's hold, so it does no time stepping of its own.

    Parameters
    ----------
    controller : DigitalController or None
        The controller, its inputs and outputs as many as the plant's controller inputs and commands;
        None: the command is 0 (the plant in open loop).
    plant : DiscretePlant
        The plant at the controller's period.
    exogenous : array_like, shape (samples, exogenous)
        One row of exogenous samples w_k per controller sample (their SI units).
    gains : array_like, shape (inputs,), optional
        What each controller input y is multiplied by before the A/D converter (the DSP's unit per
        the input's SI unit, e.g. V/(m/s²)); default 1.

    Returns
    -------
    ClosedLoopRun
        The commands, recorded outputs and converted inputs at every sample, and the monitor's events.

    Raises
    ------
    InputError
        On ``plant`` when it is not a :class:`DiscretePlant`; on ``controller`` when it is not a
        :class:`DigitalController` (or None) or its inputs and outputs do not match the plant's; on
        ``exogenous`` when not finite, two-dimensional and of the plant's exogenous inputs; on
        ``gains`` when not one finite value per controller input.
    SimulationError
        On ``controller`` where a command is not finite or beyond ``_kernels.DIVERGED`` (1e6 in
        its unit), or a plant state not finite or beyond ``aseismic._validate.DIVERGENCE_LIMIT``.

    Examples
    --------
    A proportional controller u = −2 y around ``z_{k+1} = 0.5 z_k + w_k + u_k``, y = out = z,
    kicked by w_0 = 1:

    >>> import control as ct
    >>> plant = DiscretePlant(a=[[0.5]], bw=[[1.0]], bh=[[0.0]], bu=[[1.0]], cy=[[1.0]], dyw=[[0.0]],
    ...                       dyh=[[0.0]], co=[[1.0]], dow=[[0.0]], doh=[[0.0]], dou=[[0.0]])
    >>> dsp = DigitalController(ct.ss([], [], [], [[-2.0]], inputs=["y"], outputs=["u"]), fs=100.0)
    >>> run = run_closed_loop(dsp, plant, [[1.0], [0.0], [0.0]])
    >>> run.outputs[:, 0].tolist(), run.commands[:, 0].tolist()  # z_{k+1} = (0.5 − 2) z_k
    ([0.0, 1.0, -1.5], [0.0, -2.0, 3.0])
    """
    sizes, samples, scale = _checked(controller, plant, exogenous, gains)
    if controller is not None:
        controller.reset()
    count = samples.shape[0]
    commands, computed = np.zeros((count, sizes["commands"])), np.zeros((count, sizes["commands"]))
    outputs, converted = np.zeros((count, sizes["outputs"])), np.zeros((count, sizes["inputs"]))
    a, b, c, d, adc, dac, limits, delay = _dsp_arrays(controller, sizes)
    state, pipe = np.zeros(a.shape[0]), np.zeros((delay, sizes["commands"]))
    trip, diverged, head = closed_loop(plant.a, plant.bw, plant.bh, plant.bu, plant.cy, plant.dyw, plant.dyh,
                                       plant.co, plant.dow, plant.doh, plant.dou, scale, samples, a, b, c, d, adc,
                                       dac, limits, state, pipe, commands, outputs, converted, computed)
    if diverged >= 0:
        when = f"sample {diverged}" if controller is None else f"t = {diverged / controller.fs:.3f} s"
        raise SimulationError(f"the closed loop diverged at {when}: a command or the plant's state became "
                              "non-finite or too large", field="controller")
    if controller is None:
        return ClosedLoopRun(commands, outputs, converted, (), None)
    tripped = None if trip < 0 else int(trip)
    controller._finish_block(converted, computed, tripped, state, np.roll(pipe, -head, axis=0))
    return ClosedLoopRun(commands, outputs, converted, tuple(controller.monitor.events), tripped)


def _checked(controller, plant, exogenous, gains):
    """The plant's sizes, checked against the controller's inputs and outputs, and the exogenous
    samples and the gains as contiguous arrays of the plant's sizes."""
    if not isinstance(plant, DiscretePlant):
        raise InputTypeError(f"must be a DiscretePlant, got {type(plant).__name__}", field="plant")
    sizes = plant.sizes
    if controller is not None:
        if not isinstance(controller, DigitalController):
            raise InputTypeError(f"must be a DigitalController or None, got {type(controller).__name__}",
                             field="controller")
        if (len(controller.inputs), len(controller.outputs)) != (sizes["inputs"], sizes["commands"]):
            raise InputError(f"has {len(controller.inputs)} input(s) and {len(controller.outputs)} output(s); the "
                             f"plant gives {sizes['inputs']} and takes {sizes['commands']}", field="controller")
    samples = _validate.finite_array(exogenous, "exogenous", ndim=2, min_size=0)
    if samples.shape[1] != sizes["exogenous"]:
        raise InputError(f"must have {sizes['exogenous']} column(s), one per exogenous input, got "
                         f"{samples.shape[1]}", field="exogenous")
    scale = np.ones(sizes["inputs"]) if gains is None else _validate.finite_array(gains, "gains", ndim=1, min_size=0)
    if scale.size != sizes["inputs"]:
        raise InputError(f"must hold {sizes['inputs']} value(s), one per controller input, got {scale.size}",
                         field="gains")
    return sizes, np.ascontiguousarray(samples), np.ascontiguousarray(scale)


def _dsp_arrays(controller, sizes):
    """The kernel's controller: a, b, c, d, the A/D and D/A tables as rows (step, inverse, low,
    high, span), the limits and the whole-sample delay; without a controller, one that commands 0."""
    if controller is None:
        inputs, commands = sizes["inputs"], sizes["commands"]
        return (np.zeros((0, 0)), np.zeros((0, inputs)), np.zeros((commands, 0)), np.zeros((commands, inputs)),
                _rows(ConverterTable.of([None] * inputs)), _rows(ConverterTable.of([None] * commands)),
                np.full(inputs, np.inf), 0)
    arrays = controller.arrays()
    return (arrays.a, arrays.b, arrays.c, arrays.d, _rows(arrays.adc), _rows(arrays.dac), arrays.limits,
            arrays.delay_samples)


def _rows(table: ConverterTable) -> np.ndarray:
    return np.array([table.step, table.inverse, table.low, table.high, table.span])
