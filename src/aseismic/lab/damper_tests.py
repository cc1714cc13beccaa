"""Simulated prescribed-motion tests of an MR damper: triangular and random displacements, held,
stepped or random commands (the seed's section 7.4 tests are
:func:`aseismic.dissertation.chapter_7_8.damper_tests.section_7_4_tests`). A test is a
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
    with its (piecewise constant) velocity."""
    a = _validate.positive(amplitude, "amplitude")
    p = _validate.positive(period, "period")
    time = np.arange(int(round(_validate.positive(duration, "duration") * _validate.positive(fs, "fs"))) + 1) / fs
    phase = (time / p + 0.25) % 1.0
    x = a * (1.0 - 4.0 * np.abs(phase - 0.5))
    v = np.where(phase < 0.5, 4.0 * a / p, -4.0 * a / p)
    return Motion(time, x, v)


def scaled_motion(time, displacement, velocity, speed: float = 1.0, amplitude: float = 1.0) -> Motion:
    """A recorded motion played ``speed`` times faster and ``amplitude`` times larger (a stress test
    of the integration: the velocity grows by ``speed * amplitude``). Time restarts at 0."""
    t = _validate.finite_array(time, "time", ndim=1, min_size=2)
    s = _validate.positive(speed, "speed")
    a = _validate.positive(amplitude, "amplitude")
    x = _validate.finite_array(displacement, "displacement", ndim=1)
    v = _validate.finite_array(velocity, "velocity", ndim=1)
    return Motion((t - t[0]) / s, a * x, a * s * v)


def random_motion(rms: float, band, duration: float, fs: float, seed: int) -> Motion:
    """Band-limited random displacement of ``rms`` (m) over ``band`` (Hz), velocity by central
    differences (as the seed computes it from the measured displacement)."""
    x = band_limited_white_noise(duration, 1.0 / fs, rms, band, seed=seed).acceleration
    time = np.arange(x.size) / fs
    return Motion(time, x, np.gradient(x, time))


def random_command(time, band, seed: int, v_max: float = V_MAX) -> np.ndarray:
    """A random command in [0, v_max] (V): band-limited noise about v_max / 2, clipped."""
    t = _validate.finite_array(time, "time", ndim=1, min_size=2)
    noise = band_limited_white_noise(t[-1] - t[0], t[1] - t[0], 0.5 * v_max, band, seed=seed).acceleration
    return np.clip(0.5 * v_max + noise[: t.size], 0.0, v_max)


def damper_test(model: DamperModel, motion: Motion, voltage, noise: float, seed: int, name: str) -> TestRecord:
    """The test record of ``model`` under ``motion`` and ``voltage`` with force noise ``noise``."""
    result = simulate_prescribed(model, motion.time, motion.displacement, voltage, velocity=motion.velocity)
    level = _validate.non_negative(noise, "noise") * float(np.std(result.force))
    force = result.force + level * np.random.default_rng(seed).standard_normal(result.force.size)
    fs = 1.0 / float(motion.time[1] - motion.time[0])
    command = np.broadcast_to(np.asarray(voltage, float), motion.time.shape).copy()
    return TestRecord(name, fs, "v", {"x": motion.displacement, "xdot": motion.velocity, "v": command, "f": force})
