"""The experimental loop gain beside the analytical one.

The last check before a closed-loop test: the structure's measured outputs are wired to the
DSP's inputs, the actuator command is driven with broadband noise, the controller's output is
measured, and the transfer function from the command to the controller output is compared with the
analytical loop gain ``K P_yu``. :func:`experimental_loop_gain` does this with a plant standing in for
the rig:

- the analog world is a fine grid at ``oversample · fs``: the command noise is held over each fine
  step and the plant is discretized *exactly* there (zero-order hold, matrix exponential), so the
  only approximation of the plant is that hold, at the fine rate;
- the plant's outputs pass through the controller's anti-aliasing filters (at the fine rate), are
  sampled at ``fs`` and run through the :class:`DigitalController` (A/D, monitor, control law, D/A,
  whole-sample latency);
- its commands are held by the zero-order hold from ``delay_fraction · T`` after each sampling
  instant, on the fine grid;
- the H1 estimate (:func:`aseismic.measure.estimate_transfer`, Hanning window, M averages) from the
  command noise to that held output is the experimental loop gain, and
  :func:`aseismic.design.loop_gain` with the continuous controller (the one emulated; the discrete one
  if there is none) is the analytical one.

The loop is open (broken at the command), so the run is a chain, not a feedback simulation. A
controller input that names the command itself (an LQG that reads the measured force ``f``
that it commands) is fed the command: an ideal force actuator.
"""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np
import scipy.linalg
import scipy.signal

from aseismic import _validate
from aseismic.design import LoopGain, loop_gain
from aseismic.digital.controller import DigitalController
from aseismic.errors import InputError, InputTypeError, SimulationError
from aseismic.excitation import band_limited_white_noise
from aseismic.linear_systems import matrices
from aseismic.measure import estimate_transfer
from aseismic.measured import TestRecord
from aseismic.signals import index, indices

__all__ = ["LoopGainTest", "experimental_loop_gain"]

_MODAL_CONDITION = 1e8  # above this the eigenvectors are too ill-conditioned for the modal recursion


@dataclasses.dataclass(frozen=True, eq=False)
class LoopGainTest:
    """Experimental and analytical loop gains on the estimate's frequency grid (0 < f ≤ band top),
    as :func:`experimental_loop_gain` measures them.

    Parameters
    ----------
    command : str
        The plant input the loop is broken at.
    experimental : LoopGain
        The H1 estimate from the command noise to the controller's held output.
    analytical : LoopGain
        The continuous controller's loop gain on the same grid (:func:`aseismic.design.loop_gain`).
    coherence : numpy.ndarray
        The estimate's coherence, in [0, 1].
    averages : int
        The segments averaged.
    fs : float
        The controller's sampling rate (Hz).
    analog_fs : float
        The fine rate (Hz) that stood for the continuous plant.

    Examples
    --------
    >>> import control as ct, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> damper = asc.DigitalController(ct.ss([], [], [], [[2.0]], inputs=["d1_dot"], outputs=["f"]), fs=200.0)
    >>> test = asc.experimental_loop_gain(plant, damper, rms=1.0, duration=20.0, averages=4)
    >>> test.command, test.fs, test.analog_fs, test.difference_db.shape == test.frequency_hz.shape
    ('f', 200.0, 2000.0, True)
    """

    command: str
    experimental: LoopGain
    analytical: LoopGain
    coherence: np.ndarray
    averages: int
    fs: float
    analog_fs: float

    @property
    def frequency_hz(self) -> np.ndarray:
        return self.experimental.frequency_hz

    @property
    def difference_db(self) -> np.ndarray:
        """Experimental minus analytical magnitude (dB)."""
        return self.experimental.magnitude_db - self.analytical.magnitude_db


def _loop_systems(plant: ct.StateSpace, controller: ct.StateSpace, command: str):
    """The plant with an output for the command where the controller reads it, and the controller
    with its output named after the command: the pair ``design.loop_gain`` connects by name."""
    outputs = list(plant.output_labels)
    column = index(command, list(plant.input_labels), "command")
    a, b, c, d = matrices(plant)
    if command in controller.input_labels and command not in outputs:
        row = np.zeros((1, d.shape[1]))
        row[0, column] = 1.0
        c, d, outputs = np.vstack([c, np.zeros((1, c.shape[1]))]), np.vstack([d, row]), outputs + [command]
    indices(list(controller.input_labels), outputs, "controller inputs")
    extended = ct.ss(a, b, c, d, inputs=list(plant.input_labels), outputs=outputs, name=plant.name)
    renamed = ct.ss(*matrices(controller), controller.dt,
                    inputs=list(controller.input_labels), outputs=[command], name=controller.name)
    return extended, renamed


def _simulate_fine(phi: np.ndarray, gamma: np.ndarray, c: np.ndarray, d: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Outputs (rows of ``c``) of x(k+1) = Φ x(k) + Γ w(k), y = C x + D w from rest, one input ``w``.
    Modal recursions (scipy.signal.lfilter, exact for a diagonalizable Φ) or, if Φ's eigenvectors are
    ill-conditioned, the convolution with the impulse response (:func:`_convolved`; Φ stable) or
    scipy.signal.dlsim (Φ not stable)."""
    if phi.shape[0] == 0:
        return np.outer(d, w)
    poles, vectors = scipy.linalg.eig(phi)
    if np.linalg.cond(vectors) < _MODAL_CONDITION:
        g = np.linalg.solve(vectors, gamma)
        modal = np.empty((poles.size, w.size), dtype=complex)
        for k, (pole, gain) in enumerate(zip(poles, g)):
            modal[k] = scipy.signal.lfilter([0.0, gain], [1.0, -pole], w.astype(complex))
        return np.real((c @ vectors) @ modal) + np.outer(d, w)
    if np.max(np.abs(poles)) < 1.0:
        return _convolved(phi, gamma, c, w) + np.outer(d, w)
    _, y, _ = scipy.signal.dlsim((phi, gamma[:, None], c, d[:, None], 1.0), w)
    return y.T


def _convolved(phi: np.ndarray, gamma: np.ndarray, c: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``y(k) = Σ_j h(j) w(k − j)`` with the impulse response ``h(j) = C Φ^(j−1) Γ`` (h(0) = 0), by
    FFT: the state sequence of dlsim's loop without the loop (on a 13-state plant and 320,000 fine
    samples 0.26 s against 2.2 s, within 8e-14 of the largest output). The columns
    ``Φ^j Γ`` are built by doubling, ``[K, Φ^m K]`` with Φ^m squared each time."""
    samples = w.size
    columns, power = gamma[:, None], phi
    while columns.shape[1] < samples - 1:
        columns = np.hstack([columns, power @ columns])
        power = power @ power
    response = np.zeros((c.shape[0], samples))
    response[:, 1:] = c @ columns[:, :samples - 1]
    return scipy.signal.fftconvolve(response, w[None, :], axes=1)[:, :samples]


def experimental_loop_gain(plant: ct.StateSpace, controller: DigitalController, *, rms: float, duration: float,
                           command: str | None = None, band_hz=None, oversample: int = 10, averages: int = 16,
                           overlap: float = 0.0, seed: int = 0) -> LoopGainTest:
    """Measure the loop gain of ``controller`` on ``plant`` (a continuous named ``StateSpace``).

    ``command``: the plant input the controller's one output drives (default: the output's own name);
    the noise on it has ``rms`` (command units) over ``band_hz`` (default 0 to fs/2) for ``duration``
    seconds, at ``oversample · fs``; ``averages`` (M) segments overlapping by the fraction ``overlap``
    for H1; ``seed`` for the noise. A run
    in which the supervisory monitor turns the controller off is a SimulationError (lower ``rms`` or
    widen the converters' spans).

    The plant runs at ``oversample · fs`` (zero-order-hold discretized), the controller at ``fs``
    with its converters and latency, and the loop is open at the command: the estimate is
    ``H1 = S_nk / S_nn`` from the injected noise n to the controller's held output k.

    Parameters
    ----------
    plant : control.StateSpace
        A continuous plant, with named inputs and outputs.
    controller : DigitalController
        One output, reading plant outputs by name.
    rms : float
        The command noise's rms (command units), positive.
    duration : float
        The test's length (s), positive.
    command : str, optional
        The plant input the controller drives (default: its output's name).
    band_hz : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the noise (default: 0 to fs/2).
    oversample : int, optional
        The fine rate's multiple of fs, 1 to 1000; it must put the latency on the fine grid.
    averages : int, optional
        M, the segments for H1.
    overlap : float, optional
        The fraction of a segment shared by consecutive segments, in [0, 1).
    seed : int, optional
        The noise's seed.

    Returns
    -------
    LoopGainTest
        The experimental and analytical loop gains and the coherence.

    Raises
    ------
    InputError
        On ``plant`` when not continuous, ``controller`` when not a DigitalController of one output,
        ``command`` when not a plant input, ``oversample`` when out of range or off the latency's
        grid, and as :func:`band_limited_white_noise` and :func:`estimate_transfer`.
    SimulationError
        On ``controller`` when the supervisory monitor turns it off during the test.

    Examples
    --------
    >>> import numpy as np, control as ct, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})
    >>> damper = asc.DigitalController(ct.ss([], [], [], [[2.0]], inputs=["d1_dot"], outputs=["f"]), fs=200.0)
    >>> test = asc.experimental_loop_gain(plant, damper, rms=1.0, duration=20.0, averages=4)  # N, s
    >>> test.averages, float(test.frequency_hz.max())
    (4, 100.0)
    """
    if not isinstance(plant, ct.StateSpace) or plant.dt not in (0, None):
        raise InputError("must be a continuous control.StateSpace", field="plant")
    if not isinstance(controller, DigitalController):
        raise InputTypeError(f"must be a DigitalController, got {type(controller).__name__}", field="controller")
    if len(controller.outputs) != 1:
        raise InputError(f"needs one command output, got {list(controller.outputs)}", field="controller")
    command = controller.outputs[0] if command is None else command
    if not isinstance(command, str):
        raise InputError(f"must name a plant input, got {command!r}", field="command")
    reference = controller.continuous if controller.continuous is not None else controller.system
    extended, analytical_controller = _loop_systems(plant, reference, command)
    ratio = _validate.integer_in(oversample, 1, 1000, "oversample")
    analog_fs = ratio * controller.fs
    fine_dt = 1.0 / analog_fs
    shift = controller.delay_fraction * ratio
    if abs(shift - round(shift)) > 1e-6:
        raise InputError(f"puts the latency fraction {controller.delay_fraction:g} T off the fine grid "
                         f"(steps of T/{ratio}); choose an oversampling that divides it", field="oversample")
    shift = int(round(shift))
    band = (0.0, controller.fs / 2) if band_hz is None else band_hz
    noise = band_limited_white_noise(duration, fine_dt, rms, band, seed, name="command-noise").acceleration
    noise = noise[: (noise.size // ratio) * ratio]

    a, b, c, d = matrices(extended)
    column = index(command, list(extended.input_labels), "command")
    rows = indices(list(controller.inputs), list(extended.output_labels), "controller inputs")
    phi, gamma, *_ = scipy.signal.cont2discrete((a, b[:, [column]], c, d[:, [column]]), fine_dt, method="zoh")
    outputs = _simulate_fine(phi, gamma[:, 0], c[rows], d[rows, column], noise)
    run = controller.run(dict(zip(controller.inputs, outputs)), analog_fs=analog_fs)
    if run.tripped_at is not None:
        first = run.events[0]
        raise SimulationError(f"the supervisory monitor turned the controller off at t = {first.time:g} s "
                              f"({first.reason} on {first.channel}: {first.value:g}); lower rms or widen the "
                              "converters' spans", field="controller")
    issued = run.commands[controller.outputs[0]]
    held = np.concatenate([np.zeros(shift), np.repeat(issued, ratio)])[: noise.size]
    record = TestRecord("loop-gain", analog_fs, command, {command: noise, "controller-output": held})
    estimate = estimate_transfer(record, outputs=["controller-output"], averages=averages, overlap=overlap)
    top = float(band[1])
    keep = (estimate.frequency > 0) & (estimate.frequency <= top)
    frequency = estimate.frequency[keep]
    analytical = loop_gain(extended, analytical_controller, frequency)
    return LoopGainTest(command, LoopGain(frequency, estimate.response[0, keep]), analytical,
                        estimate.coherence[0, keep], estimate.averages, controller.fs, analog_fs)
