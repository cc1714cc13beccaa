"""Simulated prescribed-motion tests of an MR damper, like the seed's section 7.4.

The tests of Table 7.2's fit: 1) a triangular displacement with a step in the command from 0 to
2.25 V as the piston passes mid-stroke (Fig. 7.12), 2) a random displacement at a constant
2.25 V (Fig. 7.14), 3) random displacement and random command (Fig. 7.16). A test is a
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

__all__ = ["damper_test", "random_command", "random_motion", "scaled_motion", "section_7_4_tests", "triangle_motion"]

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


def section_7_4_tests(model: DamperModel, noise: float = 0.02, seed: int = 0, duration: float = 4.0,
                      fs: float = 2000.0) -> dict[str, TestRecord]:
    """The three tests of the seed's section 7.4 and a fourth, held out (random motion and command
    drawn with other seeds), each ``duration`` s at ``fs`` Hz."""
    seeds = [int(s) for s in np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed"))
             .generate_state(8)]
    triangle = triangle_motion(0.01, 1.0, duration, fs)
    step = np.where(triangle.time >= 0.5 * 1.0 + 0.25, V_MAX, 0.0)  # mid-stroke, going down
    motions = [random_motion(0.005, (0.1, 4.0), duration, fs, seeds[k]) for k in (0, 1, 2)]
    tests = [
        damper_test(model, triangle, step, noise, seeds[3], "step"),
        damper_test(model, motions[0], V_MAX, noise, seeds[4], "random-motion"),
        damper_test(model, motions[1], random_command(motions[1].time, (0.0, 5.0), seeds[5]), noise, seeds[6],
                    "random-motion-command"),
        damper_test(model, motions[2], random_command(motions[2].time, (0.0, 5.0), seeds[7]), noise, seeds[3] + 1,
                    "held-out"),
    ]
    return {test.name: test for test in tests}
