"""A virtual shake-table test: measured-looking records from a known linear model.

:func:`shake_table_test` excites one input of a named ``StateSpace`` with band-limited white noise
(the other inputs held at zero), computes the exact steady-state response,
adds sensor noise to every channel and passes the channels through the acquisition chain of
:mod:`aseismic.measure.acquisition`. The response is periodic: the noise record is a finite
Fourier series (see :func:`aseismic.excitation.band_limited_white_noise`), and the response of a
stable system to it is the same series with each line multiplied by G(j w)
(:func:`periodic_response`), which an ODE solver reproduces after its start-up transient dies out.

:func:`csi_bracing_plant` is the known model used by the identification examples and tests: a
shear building with a servo-hydraulic actuator under one floor, with control-structure
interaction: Model 1 of :mod:`aseismic.actuators`.
"""

from __future__ import annotations

from dataclasses import replace

import control as ct
import numpy as np
import scipy.linalg
import scipy.signal

from aseismic import _validate
from aseismic.actuators import FORCE, ClosedLoopActuator, Mechanism, active_bracing, model_1
from aseismic.errors import InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.linear_systems import CHUNK, matrices, resolvent, resolvent_response
from aseismic.measure.acquisition import AntiAliasFilter, acquire
from aseismic.measure.transfer import HOLDS
from aseismic.measured import TestRecord
from aseismic.structures import ShearBuilding

__all__ = ["csi_bracing_plant", "held_response", "periodic_response", "response_from_rest", "shake_table_test",
           "with_sensor_noise"]


def csi_bracing_plant(building: ShearBuilding, floor: int = 1, stiffness: float = 1.0e5,
                      time_constant: float = 0.01, damping: float = 1.5e3) -> ct.StateSpace:
    """``building`` with a hydraulic actuator between floor ``floor - 1`` and ``floor``.

    The actuator (eq. 3.25 with the displacement loop closed) obeys
    ``tau f' = stiffness (u - d) - damping d' - f``: ``u`` is the command (m, the displacement the
    servo loop asks for), ``d`` the interstory drift across the actuator, ``tau = V/(2 beta k_c)``,
    ``stiffness = A k_q gamma / k_c`` and ``damping = A^2 / k_c`` (the velocity feedback through
    the oil column that makes the poles of the structure zeros of u -> f, chapter 3). ``f`` pushes
    floor ``floor`` in the positive direction (eq. 3.23).

    Inputs ``xg_dd`` (m/s²) and ``u`` (m); outputs those of ``building.state_space`` (``x_i, v_i,
    d_i, d_i_dot, a_i``) and ``f`` (N); states ``x_i, v_i, f``.

    Parameters
    ----------
    building : ShearBuilding
        The n-story building (kg, N·s/m, N/m).
    floor : int
        The floor (1-based) the actuator pushes, from the floor below (the ground for 1); default 1.
    stiffness : float
        The closed loop's stiffness ``A k_q γ / k_c`` (N/m), positive; default 1e5.
    time_constant : float
        τ (s), positive; default 0.01.
    damping : float
        The natural velocity feedback ``A²/k_c`` (N·s/m), ≥ 0; default 1.5e3.

    Returns
    -------
    control.StateSpace
        Model 1 of :mod:`aseismic.actuators` (:func:`~aseismic.actuators.model_1` of
        :func:`~aseismic.actuators.active_bracing` and a
        :class:`~aseismic.actuators.ClosedLoopActuator`), named ``<building.name>+actuator``.

    Raises
    ------
    InputError
        On ``building`` when it is not a ShearBuilding, ``floor`` when not an integer in 1 … n,
        ``stiffness`` or ``time_constant`` when not positive, ``damping`` when negative.

    Examples
    --------
    >>> import control as ct
    >>> from aseismic.structures import ShearBuilding
    >>> plant = csi_bracing_plant(ShearBuilding(mass=[1000.0], damping=[[2000.0]], stiffness=[[1.0e6]]))
    >>> plant.input_labels, plant.state_labels
    (['xg_dd', 'u'], ['x1', 'v1', 'f'])
    >>> round(float(ct.dcgain(plant[["f"], ["u"]])))  # N/m: the loop's 1e5 in series with the story's 1e6
    90909
    """
    actuator = ClosedLoopActuator(stiffness, time_constant, damping)
    model = model_1(_with_drifts(active_bracing(building, floor), building), actuator)
    outputs = [*building.state_space().output_labels, FORCE]
    plant = model[outputs, :]  # the building's output order
    return ct.ss(*matrices(plant), inputs=model.input_labels, outputs=outputs,
                 states=model.state_labels, name=f"{building.name}+actuator")


def _with_drifts(mechanism: Mechanism, building: ShearBuilding) -> Mechanism:
    """``mechanism`` with every interstory drift ``d_i`` and drift rate ``d_i_dot`` as outputs."""
    zero = np.zeros(building.n)
    drifts = {i: -building.device_location(i) for i in range(1, building.n + 1)}  # x_i - x_(i-1)
    outputs = {**{f"d{i}": (row, zero) for i, row in drifts.items()},
               **{f"d{i}_dot": (zero, row) for i, row in drifts.items()}}
    return replace(mechanism, outputs=outputs)


def periodic_response(system: ct.StateSpace, signal, fs: float) -> np.ndarray:
    """Steady-state periodic response of the single-input ``system`` to the periodic ``signal``
    sampled at ``fs``: ``irfft(G(j w_k) rfft(signal))``, one row per output.

    ``G(jω) = C (jωI − A)⁻¹ B + D`` at each line ``ω_k = 2π k fs/N`` of the N-sample period (the
    lines where the signal's transform is 0 are skipped): the response the system settles to when
    the signal repeats forever, with no start-up transient.

    Parameters
    ----------
    system : control.StateSpace
        A continuous, asymptotically stable system with one input.
    signal : array_like of float, shape (N,)
        One period of the input (its unit), at least two samples.
    fs : float
        The sampling rate (Hz), positive.

    Returns
    -------
    numpy.ndarray, shape (outputs, N)
        Each output (its unit) at the signal's samples.

    Raises
    ------
    InputError
        On ``system`` when it has more than one input or is not asymptotically stable; on ``signal``
        when not finite and one-dimensional with two samples or more; on ``fs`` when not positive.

    Examples
    --------
    A 1 Hz sine through the lag 10/(s + 10): amplitude ``1/√(1 + (2π/10)²)``.

    >>> import numpy as np
    >>> lag = ct.ss([[-10.0]], [[10.0]], [[1.0]], [[0.0]])
    >>> y = periodic_response(lag, np.sin(2 * np.pi * np.arange(100) / 100.0), 100.0)
    >>> y.shape, round(float(np.abs(y).max()), 3)
    ((1, 100), 0.847)
    """
    u, spectrum, omega, lines, (a, b, c, d) = _signal_lines(system, signal, fs)
    out = np.zeros((c.shape[0], spectrum.size), complex)
    out[:, lines] = resolvent_response(a, b[:, 0], c, d[:, 0], 1j * omega[lines]) * spectrum[lines]
    return np.fft.irfft(out, u.size, axis=1)


def _signal_lines(system: ct.StateSpace, signal, fs: float):
    """The checks of :func:`periodic_response`, then the signal, its real FFT, the lines' ω (rad/s),
    the indices of its nonzero lines and the system's (A, B, C, D)."""
    if system.ninputs != 1:
        raise InputError(f"must have one input, has {system.ninputs}", field="system")
    rate = _validate.positive(fs, "fs")
    u = _validate.finite_array(signal, "signal", ndim=1, min_size=2)
    spectrum = np.fft.rfft(u)
    omega = 2.0 * np.pi * np.fft.rfftfreq(u.size, 1.0 / rate)
    a, b, c, d = matrices(system)
    if np.max(np.linalg.eigvals(a).real, initial=-np.inf) >= 0:
        raise InputError("must be asymptotically stable for a steady-state response", field="system")
    return u, spectrum, omega, np.flatnonzero(spectrum != 0), (a, b, c, d)


FREE_DECAY_BLOCK = 4096
"""Samples per block of :func:`response_from_rest`'s free decay: ``C A_dʲ`` is tabulated for one block."""


def response_from_rest(system: ct.StateSpace, signal, fs: float) -> np.ndarray:
    """Response, at the samples, of the single-input ``system`` starting from rest when the
    ``signal`` sampled at ``fs`` is switched on: a test that starts with the system at rest, its
    start-up transient in the record (which is then not periodic).

    ``y_k = y_p,k − C A_dᵏ x_p(0)``, ``A_d = exp(A/fs)``: the :func:`periodic_response` ``y_p`` less
    the free decay of the periodic steady state's initial state
    ``x_p(0) = (1/N) Σ_k (jω_k I − A)⁻¹ B U_k``. The input is the same band-limited interpolation of
    the samples.

    Parameters
    ----------
    system : control.StateSpace
        A continuous, asymptotically stable system with one input.
    signal : array_like of float, shape (N,)
        The input (its unit), at least two samples.
    fs : float
        The sampling rate (Hz), positive.

    Returns
    -------
    numpy.ndarray, shape (outputs, N)
        Each output (its unit) at the signal's samples.

    Raises
    ------
    InputError
        As :func:`periodic_response`.

    Examples
    --------
    A unit step into the lag 10/(s + 10) from rest: ``1 − exp(−10 t)``, 0.632 at t = 0.1 s.

    >>> lag = ct.ss([[-10.0]], [[10.0]], [[1.0]], [[0.0]])
    >>> y = response_from_rest(lag, np.ones(1000), 1000.0)
    >>> round(float(y[0, 0]), 12), round(float(y[0, 100]), 6), round(float(1 - np.exp(-1.0)), 6)
    (0.0, 0.632121, 0.632121)
    """
    u, spectrum, omega, lines, (a, b, c, d) = _signal_lines(system, signal, fs)
    weight = np.where((lines == 0) | (2 * lines == u.size), 1.0, 2.0)  # a line and its conjugate, but DC, Nyquist
    out = np.zeros((c.shape[0], spectrum.size), complex)
    start = np.zeros(a.shape[0])  # x_p(0): the inverse real FFT at sample 0 of the lines' states
    for first in range(0, lines.size, CHUNK):  # one solve per line serves the outputs and x_p(0)
        part = lines[first:first + CHUNK]
        states = resolvent(a, b[:, 0], 1j * omega[part]) * spectrum[part, None]
        out[:, part] = c @ states.T + d[:, :1] * spectrum[part]
        start += (states.real * weight[first:first + CHUNK, None]).sum(axis=0)
    response = np.fft.irfft(out, u.size, axis=1)
    step = scipy.linalg.expm(a / fs)
    block = min(u.size, FREE_DECAY_BLOCK)
    observed = np.empty((block, *c.shape))  # C A_d^j, j < block
    observed[0] = c
    for j in range(1, block):
        observed[j] = observed[j - 1] @ step
    jump = np.linalg.matrix_power(step, block)
    state = start / u.size
    for first in range(0, u.size, block):
        count = min(block, u.size - first)
        response[:, first:first + count] -= (observed[:count] @ state).T
        state = jump @ state
    return response


def held_response(system: ct.StateSpace, signal, fs: float) -> np.ndarray:
    """Steady-state periodic response, at the samples, of the single-input ``system`` driven through a
    zero-order hold by the periodic sequence ``signal`` at ``fs`` (Hz): a D/A converter playing it.

    The response at the sampling instants is that of the zero-order-hold equivalent
    ``x[k+1] = A_d x[k] + B_d u[k]``, ``A_d = exp(A T)``, ``B_d = int_0^T exp(A t) dt B``: each
    line of ``rfft(signal)`` is multiplied by ``C (z I - A_d)^-1 B_d + D`` at ``z = exp(j w T)``.

    Parameters
    ----------
    system : control.StateSpace
        A stable continuous system with one input.
    signal : array_like
        One period of the held sequence (the input's unit).
    fs : float
        The converter's rate (Hz).

    Returns
    -------
    numpy.ndarray
        One row per output, one column per sample.

    Raises
    ------
    InputError
        More than one input, an unstable system, non-finite samples or a non-positive rate.

    Examples
    --------
    >>> lag = ct.ss([[-10.0]], [[10.0]], [[1.0]], [[0.0]])
    >>> round(float(held_response(lag, np.ones(8), 100.0)[0, 3]), 12)  # a constant input: the static gain
    1.0
    """
    if system.ninputs != 1:
        raise InputError(f"must have one input, has {system.ninputs}", field="system")
    rate = _validate.positive(fs, "fs")
    u = _validate.finite_array(signal, "signal", ndim=1, min_size=2)
    a, b, c, d = matrices(system)
    if np.max(np.linalg.eigvals(a).real, initial=-np.inf) >= 0:
        raise InputError("must be asymptotically stable for a steady-state response", field="system")
    a_d, b_d, *_ = scipy.signal.cont2discrete((a, b, c, d), 1.0 / rate, method="zoh")
    spectrum = np.fft.rfft(u)
    lines = np.flatnonzero(spectrum != 0)
    z = np.exp(2j * np.pi * np.fft.rfftfreq(u.size, 1.0 / rate)[lines] / rate)
    out = np.zeros((c.shape[0], spectrum.size), complex)
    out[:, lines] = resolvent_response(a_d, b_d[:, 0], c, d[:, 0], z) * spectrum[lines]
    return np.fft.irfft(out, u.size, axis=1)


def with_sensor_noise(analog: dict, fine: float, noise: dict, band, seeds) -> dict:
    """``analog`` (name → array at ``fine`` Hz) with band-limited white sensor noise of rms
    ``noise[name]`` over ``band`` added to each channel (channel k drawn from ``seeds[k]``)."""
    noisy = {}
    for seed, (channel, values) in zip(seeds, analog.items()):
        size = noise.get(channel, 0.0)
        if size > 0:
            sensor = band_limited_white_noise((values.size - 1) / fine, 1.0 / fine, size, band, seed=int(seed))
            values = values + sensor.acceleration[: values.size]
        noisy[channel] = values
    return noisy


def shake_table_test(plant: ct.StateSpace, excited: str, outputs, duration: float, fs: float, rms: float,
                     band: tuple[float, float], seed: int, noise: float = 0.01, bits: int | None = 16,
                     oversample: int = 4, antialias: AntiAliasFilter | None = None, skew: float = 0.0,
                     name: str | None = None, hold: str = "none") -> TestRecord:
    """One test of ``plant``: ``excited`` driven by band-limited white noise of ``rms`` over
    ``band`` (Hz), the other inputs at zero, for ``duration`` s; the input and ``outputs`` are
    recorded at ``fs`` with sensor noise of ``noise`` times each channel's rms (white up to the
    anti-aliasing cutoff), the anti-aliasing filter (default: the XFM82-like elliptic at 0.4 fs),
    ``bits`` quantization and channel ``skew`` (see :func:`~aseismic.measure.acquisition.acquire`).
    The analog signals are computed at ``oversample * fs``. ``seed`` sets every random draw.

    The record states its input's hold (``calibration[excited]["hold"]``: ``"none"``, or ``"zoh"``).
    ``hold="zoh"``: the input is a D/A converter's output instead, the recorded sequence (at
    ``fs``) held between samples, and the outputs are sampled at the converter's instants with no
    filter (:func:`held_response`; sensor noise white to ``fs/2``; ``oversample``, ``antialias``
    and ``skew`` do not apply): the H1 estimate then reads the plant times
    :func:`~aseismic.measure.transfer.hold_factor`.

    The response is exact: the periodic steady state of the noise record (:func:`periodic_response`,
    each line times G(jω)) or, held, of its zero-order-hold equivalent (:func:`held_response`).

    Parameters
    ----------
    plant : control.StateSpace
        A stable continuous system with named inputs and outputs (SI).
    excited : str
        The input driven (recorded under its own name).
    outputs : sequence of str
        The outputs recorded.
    duration : float
        The test's length (s).
    fs : float
        The recording rate (Hz), positive.
    rms : float
        The drive's root mean square (the input's unit, e.g. m/s² or m), positive.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz) of the drive.
    seed : int
        Sets every random draw (drive and sensor noise), 0 ≤ seed < 2**63.
    noise : float
        Each channel's sensor noise rms as a fraction of the channel's rms, ≥ 0; default 0.01.
    bits : int or None
        The converters' bits (None: no quantization); default 16.
    oversample : int
        The analog signals' rate in multiples of ``fs``, 1 to 64; default 4.
    antialias : AntiAliasFilter, optional
        The filter before the converters; default ``AntiAliasFilter(0.4 * fs)``.
    skew : float
        The delay between converting consecutive channels (s), ≥ 0; default 0.
    name : str, optional
        The record's name; default ``"<excited>-test"``.
    hold : {"none", "zoh"}
        The input's hold; default ``"none"``.

    Returns
    -------
    TestRecord
        At ``fs``: the channel ``excited`` (the excited input) and each of ``outputs``.

    Raises
    ------
    InputError
        On ``hold`` when not one of ``"none"``, ``"zoh"``; on ``excited`` or ``outputs`` for a name
        the plant lacks; on ``oversample``, ``fs``, ``noise`` or ``seed`` when out of range; from
        :func:`~aseismic.excitation.band_limited_white_noise` (``duration``, ``rms``, ``band``),
        :func:`periodic_response` (``system``, not stable) and
        :func:`~aseismic.measure.acquisition.acquire` (``skew``, the filter's fields).

    Examples
    --------
    >>> from aseismic.structures import ShearBuilding
    >>> plant = csi_bracing_plant(ShearBuilding(mass=[1000.0], damping=[[2000.0]], stiffness=[[1.0e6]]))
    >>> record = shake_table_test(plant, "xg_dd", ["a1", "f"], duration=4.0, fs=200.0, rms=1.0,
    ...                           band=(0.5, 50.0), seed=3)
    >>> record.fs, sorted(record.channels), len(record)  # Hz, 4 s of samples
    (200.0, ['a1', 'f', 'xg_dd'], 800)
    """
    if hold not in HOLDS:
        raise InputError(f"must be one of {list(HOLDS)}, got {hold!r}", field="hold")
    if excited not in plant.input_labels:
        raise InputError(f"is not an input of the plant ({list(plant.input_labels)})", field="excited")
    names = list(outputs)
    for output in names:
        if output not in plant.output_labels:
            raise InputError(f"{output!r} is not an output of the plant ({list(plant.output_labels)})",
                             field="outputs")
    factor = _validate.integer_in(oversample, 1, 64, "oversample")
    rate = _validate.positive(fs, "fs")
    level = _validate.non_negative(noise, "noise")
    filt = antialias or AntiAliasFilter(0.4 * rate)
    fine = factor * rate
    seeds = np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed")).generate_state(len(names) + 2)
    column = plant[names, excited]
    if hold == "zoh":
        return _held_test(column, excited, names, duration, rate, rms, band, level, bits, seeds, name)
    drive = band_limited_white_noise(duration, 1.0 / fine, rms, band, seed=int(seeds[0])).acceleration
    drive = drive[: drive.size - drive.size % factor]  # whole samples at fs
    analog = {excited: drive, **dict(zip(names, periodic_response(column, drive, fine)))}
    noise = {channel: level * float(np.sqrt(np.mean(values**2))) for channel, values in analog.items()}
    analog = with_sensor_noise(analog, fine, noise, (0.0, min(filt.cutoff, 0.5 * fine)), seeds[1:])
    sampled = acquire(analog, fine, rate, filt, bits=bits, skew=skew)
    return TestRecord(name or f"{excited}-test", rate, excited, sampled, {excited: {"hold": hold}})


def _held_test(column, excited, names, duration, rate, rms, band, level, bits, seeds, name) -> TestRecord:
    """:func:`shake_table_test` with ``hold="zoh"``."""
    samples = max(int(round(duration * rate)), 2)  # what the converter plays in ``duration`` s
    drive = band_limited_white_noise((samples - 1) / rate, 1.0 / rate, rms, band, seed=int(seeds[0])).acceleration
    clean = {excited: drive, **dict(zip(names, held_response(column, drive, rate)))}
    noise = {channel: level * float(np.sqrt(np.mean(values**2))) for channel, values in clean.items()}
    sampled = acquire(with_sensor_noise(clean, rate, noise, (0.0, 0.5 * rate), seeds[1:]), rate, rate, bits=bits)
    return TestRecord(name or f"{excited}-test", rate, excited, sampled, {excited: {"hold": "zoh"}})
