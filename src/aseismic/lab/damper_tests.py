"""Simulated prescribed-motion tests of an MR damper: triangular and random displacements, held,
stepped or random commands. A test is a
:class:`~aseismic.measured.TestRecord` with channels ``x`` (m), ``xdot`` (m/s), ``v`` (V) and
``f`` (N): the model's force plus white measurement noise of ``noise`` times its rms.
"""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.devices import Motion, simulate_prescribed
from aseismic.devices.models import DamperModel
from aseismic.excitation import band_limited_white_noise
from aseismic.measured import TestRecord

__all__ = ["V_MAX", "damper_test", "random_command", "random_motion", "scaled_motion", "triangle_motion"]

V_MAX = 2.25


def triangle_motion(amplitude: float, period: float, duration: float, fs: float) -> Motion:
    """A triangular displacement of ``amplitude`` (m) and ``period`` (s), starting at 0 going up,
    with its (piecewise constant) velocity.

    ``x(t) = a (1 − 4 |φ − ½|)`` with the phase ``φ = (t/p + ¼) mod 1``, and ``ẋ = ±4a/p`` (+ while
    φ < ½), sampled at ``t = k/fs`` for k = 0 … round(duration · fs).

    Parameters
    ----------
    amplitude : float
        a (m), positive.
    period : float
        p (s), positive.
    duration : float
        The motion's length (s), positive.
    fs : float
        The sampling rate (Hz), positive.

    Returns
    -------
    Motion
        Time (s), displacement (m) and velocity (m/s).

    Raises
    ------
    InputError
        On ``amplitude``, ``period``, ``duration`` or ``fs`` when not positive.

    Examples
    --------
    >>> motion = triangle_motion(0.01, 1.0, 1.0, 100.0)  # 1 cm, 1 s, for 1 s at 100 Hz
    >>> motion.displacement[[0, 25, 50, 75, 100]].round(6).tolist(), float(motion.velocity[0])  # m, m/s
    ([0.0, 0.01, 0.0, -0.01, 0.0], 0.04)
    """
    a = _validate.positive(amplitude, "amplitude")
    p = _validate.positive(period, "period")
    time = np.arange(int(round(_validate.positive(duration, "duration") * _validate.positive(fs, "fs"))) + 1) / fs
    phase = (time / p + 0.25) % 1.0
    x = a * (1.0 - 4.0 * np.abs(phase - 0.5))
    v = np.where(phase < 0.5, 4.0 * a / p, -4.0 * a / p)
    return Motion(time, x, v)


def scaled_motion(time, displacement, velocity, speed: float = 1.0, amplitude: float = 1.0) -> Motion:
    """A recorded motion played ``speed`` times faster and ``amplitude`` times larger (a stress test
    of the integration: the velocity grows by ``speed * amplitude``). Time restarts at 0.

    ``t' = (t − t_0)/s``, ``x' = a x``, ``ẋ' = a s ẋ``.

    Parameters
    ----------
    time : array_like of float, shape (samples,)
        The recorded times (s), at least two.
    displacement : array_like of float, shape (samples,)
        The recorded displacement (m).
    velocity : array_like of float, shape (samples,)
        The recorded velocity (m/s).
    speed : float
        s: how many times faster it is played, positive; default 1.
    amplitude : float
        a: how many times larger, positive; default 1.

    Returns
    -------
    Motion
        Time (s, from 0), displacement (m) and velocity (m/s).

    Raises
    ------
    InputError
        On ``time``, ``displacement`` or ``velocity`` when not finite and one-dimensional (``time``
        with fewer than two samples); on ``speed`` or ``amplitude`` when not positive.

    Examples
    --------
    >>> motion = triangle_motion(0.01, 1.0, 1.0, 100.0)
    >>> fast = scaled_motion(motion.time + 2.0, motion.displacement, motion.velocity, speed=2.0, amplitude=3.0)
    >>> float(fast.time[-1]), round(float(fast.displacement.max()), 6), round(float(fast.velocity.max()), 6)
    (0.5, 0.03, 0.24)
    """
    t = _validate.finite_array(time, "time", ndim=1, min_size=2)
    s = _validate.positive(speed, "speed")
    a = _validate.positive(amplitude, "amplitude")
    x = _validate.finite_array(displacement, "displacement", ndim=1)
    v = _validate.finite_array(velocity, "velocity", ndim=1)
    return Motion((t - t[0]) / s, a * x, a * s * v)


def random_motion(rms: float, band, duration: float, fs: float, seed: int) -> Motion:
    """Band-limited random displacement of ``rms`` (m) over ``band`` (Hz), velocity by central
    differences (as the seed computes it from the measured displacement).

    The displacement is :func:`~aseismic.excitation.band_limited_white_noise` read in m (every
    line outside ``band`` removed, scaled to exactly ``rms``), sampled at ``t = k/fs``; the velocity
    is ``numpy.gradient``: ``(x_{k+1} − x_{k−1}) fs/2``, one-sided at the ends.

    Parameters
    ----------
    rms : float
        The displacement's root mean square (m), positive.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz), 0 ≤ f_lo < f_hi ≤ fs/2.
    duration : float
        The motion's length (s).
    fs : float
        The sampling rate (Hz).
    seed : int
        The random generator's seed.

    Returns
    -------
    Motion
        ``round(duration · fs) + 1`` samples: time (s), displacement (m), velocity (m/s).

    Raises
    ------
    InputError
        From :func:`~aseismic.excitation.band_limited_white_noise`: on ``duration``, ``dt`` (1/fs),
        ``rms`` or ``seed`` when out of range, on ``band`` when not a pair in range.

    Examples
    --------
    >>> import numpy as np
    >>> motion = random_motion(0.005, (0.1, 10.0), 2.0, 200.0, seed=1)  # 5 mm rms to 10 Hz, 2 s
    >>> len(motion.time), round(float(np.sqrt(np.mean(motion.displacement**2))), 9)  # m
    (401, 0.005)
    """
    x = band_limited_white_noise(duration, 1.0 / fs, rms, band, seed=seed).acceleration
    time = np.arange(x.size) / fs
    return Motion(time, x, np.gradient(x, time))


def random_command(time, band, seed: int, v_max: float = V_MAX) -> np.ndarray:
    """A random command in [0, v_max] (V): band-limited noise about v_max / 2, clipped.

    ``v(t) = clip(v_max/2 + n(t), 0, v_max)`` with ``n`` band-limited white noise over ``band`` of
    rms ``v_max/2`` (:func:`~aseismic.excitation.band_limited_white_noise`), sampled at the
    spacing of the first two times.

    Parameters
    ----------
    time : array_like of float, shape (samples,)
        The sample times (s), evenly spaced, at least two.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz) of the noise.
    seed : int
        The random generator's seed.
    v_max : float
        The largest command (V), positive; default 2.25 V (``V_MAX``).

    Returns
    -------
    numpy.ndarray, shape (samples,)
        The command (V), one per time.

    Raises
    ------
    InputError
        On ``time`` when not finite and one-dimensional with two samples or more; from
        :func:`~aseismic.excitation.band_limited_white_noise` on ``rms`` (``v_max``/2 not
        positive), ``band`` or ``seed``.

    Examples
    --------
    >>> import numpy as np
    >>> command = random_command(np.arange(401) / 200.0, (0.0, 5.0), seed=2)
    >>> command.shape, float(command.min()), float(command.max())  # V, clipped to [0, 2.25]
    ((401,), 0.0, 2.25)
    """
    t = _validate.finite_array(time, "time", ndim=1, min_size=2)
    noise = band_limited_white_noise(t[-1] - t[0], t[1] - t[0], 0.5 * v_max, band, seed=seed).acceleration
    return np.clip(0.5 * v_max + noise[: t.size], 0.0, v_max)


def damper_test(model: DamperModel, motion: Motion, voltage, noise: float, seed: int, name: str) -> TestRecord:
    """The test record of ``model`` under ``motion`` and ``voltage`` with force noise ``noise``.

    The force is :func:`~aseismic.devices.simulate_prescribed`'s plus white Gaussian measurement
    noise, ``f_k + noise · std(f) · n_k`` with ``n_k`` standard normal draws of
    ``numpy.random.default_rng(seed)``; the rate is ``1/(time[1] − time[0])``.

    Parameters
    ----------
    model : DamperModel
        The damper's parameters.
    motion : Motion
        The prescribed piston motion: time (s, evenly spaced), displacement (m), velocity (m/s).
    voltage : float or array_like of float
        The command (V), one value or one per sample.
    noise : float
        The force noise's rms as a fraction of the force's standard deviation, ≥ 0.
    seed : int
        The noise generator's seed.
    name : str
        The test's name.

    Returns
    -------
    TestRecord
        Channels ``x`` (m), ``xdot`` (m/s), ``v`` (V, the excited channel) and ``f`` (N).

    Raises
    ------
    InputError
        On ``noise`` when negative; from :func:`~aseismic.devices.simulate_prescribed` on
        ``model``, ``time``, ``displacement``, ``velocity`` or ``voltage``.
    SimulationError
        From :func:`~aseismic.devices.simulate_prescribed`, for a model too stiff to integrate.

    Examples
    --------
    >>> from aseismic.devices import BinghamParameters, sinusoid
    >>> model = BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # f = f_f sgn(v) + c0 v + f0 (N)
    >>> record = damper_test(model, sinusoid(1.0, 0.01, 1.0, 100.0), 0.0, noise=0.0, seed=0, name="sine")
    >>> record.fs, sorted(record.channels), round(float(record["f"][0]), 3)  # Hz, N
    (100.0, ['f', 'v', 'x', 'xdot'], 103.142)
    """
    result = simulate_prescribed(model, motion.time, motion.displacement, voltage, velocity=motion.velocity)
    level = _validate.non_negative(noise, "noise") * float(np.std(result.force))
    force = result.force + level * np.random.default_rng(seed).standard_normal(result.force.size)
    fs = 1.0 / float(motion.time[1] - motion.time[0])
    command = np.broadcast_to(np.asarray(voltage, float), motion.time.shape).copy()
    return TestRecord(name, fs, "v", {"x": motion.displacement, "xdot": motion.velocity, "v": command, "f": force})
