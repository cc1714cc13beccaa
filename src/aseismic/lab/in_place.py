"""In-place tests of the MR damper on its rig: the table driven by band-limited noise
while the damper's command is held at 0 V, at V_max, stepped between them, or random.

A test runs the rig (:func:`aseismic.lab.damper_rig.simulate`) from rest at its integration rate,
``PRE_ROLL`` s at rest first (the recorder running), the drive faded in and out over ``FADE`` s;
the command is the DSP's, one value per record sample, held. Every measured channel (``xg_dd``,
``a1..a3``, ``x_d``, ``f``) gets its sensor's noise floor; they and the command ``v`` pass one
anti-aliasing filter (the XFM82-like elliptic at 0.4 fs) and a 16-bit converter
(:func:`aseismic.measure.acquire`), and the pre-roll is cut off. The record
(:class:`~aseismic.measured.TestRecord`, SI) holds them and the channels ``identify-device`` reads:
``x`` (the measured x_d), ``xdot`` (:func:`velocity_estimate` of it), ``v`` and ``f``.
"""

from __future__ import annotations

import numpy as np
import scipy.signal

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError
from aseismic.excitation import band_limited_white_noise
from aseismic.lab.damper_rig import STEP, DamperRig, simulate
from aseismic.lab.damper_tests import random_command
from aseismic.lab.testbed import with_sensor_noise
from aseismic.measure.acquisition import AntiAliasFilter, acquire
from aseismic.measured import TestRecord
from aseismic.units import G

__all__ = ["FADE", "PRE_ROLL", "VELOCITY_CUTOFF", "in_place_test", "in_place_tests", "step_command",
           "table_drive", "velocity_estimate"]

PRE_ROLL = 0.1
"""s at rest before the drive starts, cut from the record (the converters' filters settle on the
rest values: the preload's deflection and force)."""
FADE = 0.25
"""s over which the drive fades in and out (a cosine taper): the rig leaves rest smoothly."""
VELOCITY_CUTOFF = 100.0
"""Hz: the zero-phase low-pass of :func:`velocity_estimate`, well above the frame's third mode
(28.3 Hz); central differences of the raw LVDT signal would amplify its noise up to the
anti-aliasing cutoff."""
MEASURED = ("xg_dd", "a1", "a2", "a3", "x_d", "f")


def in_place_test(rig: DamperRig, voltage, *, rms: float, band, duration: float, fs: float, seed: int,
                  name: str) -> TestRecord:
    """One in-place test of ``rig``: the table driven by band-limited white noise of ``rms``
    (m/s², the bare table's acceleration) over ``band`` (Hz) for ``duration`` s, the command
    ``voltage`` (V: a number, or one value per record sample), recorded at ``fs`` (Hz; a whole
    fraction of the rig's integration rate). ``seed`` draws the drive and the sensor noise."""
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    rate = _validate.positive(fs, "fs")
    ratio = int(round(1.0 / (rate * STEP)))
    if ratio < 2 or abs(ratio * rate * STEP - 1.0) > 1e-9:
        raise InputError(f"must divide the rig's rate {1.0 / STEP:g} Hz by a whole number >= 2, got {rate:g}",
                         field="fs")
    length = _validate.positive(duration, "duration")
    if length <= 2 * FADE:
        raise InputError(f"must be longer than the two fades, {2 * FADE:g} s, got {length:g}", field="duration")
    samples = int(round(length * rate))
    command = _command(voltage, samples)
    seeds = np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed")).generate_state(len(MEASURED) + 2)
    pre = int(round(PRE_ROLL * rate))
    run = simulate(rig, table_drive(rig, rms, band, samples * ratio, int(seeds[0]), pre * ratio),
                   np.repeat(np.concatenate([np.full(pre, command[0]), command]), ratio))
    analog = {name: run.channels[name] for name in (*MEASURED, "v")}
    floors = {name: rig.rig.sensors[name].noise for name in MEASURED}
    analog = with_sensor_noise(analog, run.fs, floors, (0.0, 0.4 * rate), seeds[1:])
    sampled = {key: values[pre:] for key, values in acquire(analog, run.fs, rate, AntiAliasFilter(0.4 * rate)).items()}
    x = sampled.pop("x_d")
    channels = {"x": x, "xdot": velocity_estimate(x, rate), "v": sampled.pop("v"), "f": sampled.pop("f"), **sampled}
    return TestRecord(name, rate, "xg_dd", channels)


def table_drive(rig: DamperRig, rms: float, band, samples: int, seed: int, rest: int = 0) -> np.ndarray:
    """The table's displacement command (m), ``rest`` + ``samples`` values at the rig's integration
    rate: ``rest`` at rest, then band-limited white noise of ``rms`` (m/s², the bare table's
    acceleration) over ``band`` (Hz) through the bare table's compensation (:meth:`Rig.drive`),
    faded in and out over :data:`FADE` s."""
    count = _validate.integer_in(samples, 2, 2**40, "samples")
    pre = _validate.integer_in(rest, 0, 2**40, "rest")
    noise = band_limited_white_noise((count - 1) * STEP, STEP, _validate.positive(rms, "rms"), band,
                                     seed=seed).acceleration
    fade = scipy.signal.windows.tukey(count, min(1.0, 2 * FADE / (count * STEP)))
    return np.concatenate([np.zeros(pre), rig.rig.drive(noise, 1.0 / STEP) * fade])


def _command(voltage, samples: int) -> np.ndarray:
    if np.ndim(voltage) == 0:
        return np.full(samples, _validate.finite_number(voltage, "voltage"))
    values = _validate.finite_array(voltage, "voltage", ndim=1)
    if values.size != samples:
        raise InputError(f"must have one value per record sample ({samples}), got {values.size}", field="voltage")
    return values


def step_command(samples: int, fs: float, at: float, low: float, high: float) -> np.ndarray:
    """``samples`` command values at ``fs`` (Hz): ``low`` (V) before ``at`` s, ``high`` from then on."""
    count = _validate.integer_in(samples, 1, 2**40, "samples")
    time = np.arange(count) / _validate.positive(fs, "fs")
    when = _validate.non_negative(at, "at")
    return np.where(time >= when, _validate.finite_number(high, "high"), _validate.finite_number(low, "low"))


def velocity_estimate(displacement, fs: float, cutoff: float = VELOCITY_CUTOFF) -> np.ndarray:
    """m/s: central differences of ``displacement`` (m, at ``fs`` Hz) after a zero-phase low-pass
    (Butterworth, order 4, run forward and backward) at ``cutoff`` Hz."""
    x = _validate.finite_array(displacement, "displacement", ndim=1, min_size=16)
    rate = _validate.positive(fs, "fs")
    corner = _validate.positive(cutoff, "cutoff")
    if corner >= 0.5 * rate:
        raise InputError(f"must be below half the sample rate ({0.5 * rate:g} Hz), got {corner:g}", field="cutoff")
    smooth = scipy.signal.sosfiltfilt(scipy.signal.butter(4, corner, fs=rate, output="sos"), x)
    return np.gradient(smooth, 1.0 / rate)


def in_place_tests(rig: DamperRig, *, duration: float = 4.0, fs: float = 2000.0, rms: float = 0.1 * G,
                   seed: int = 0) -> dict[str, TestRecord]:
    """The seed's three in-place tests (0 V, V_max, a step 0 → V_max at mid-record) under 0–20 Hz
    noise of ``rms`` (m/s²), and a held-out test with another seed and excitation (1–15 Hz at 1.5
    ``rms``) under a random command in [0, V_max] (0–5 Hz noise, clipped), each ``duration`` s."""
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    seeds = [int(s) for s in np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed"))
             .generate_state(5)]
    samples = int(round(_validate.positive(duration, "duration") * _validate.positive(fs, "fs")))
    v_max = rig.v_max
    plan = {
        "passive-off": (0.0, rms, (0.0, 20.0), seeds[0]),
        "passive-on": (v_max, rms, (0.0, 20.0), seeds[1]),
        "step": (step_command(samples, fs, 0.5 * duration, 0.0, v_max), rms, (0.0, 20.0), seeds[2]),
        "held-out": (random_command(np.arange(samples) / fs, (0.0, 5.0), seeds[3], v_max), 1.5 * rms, (1.0, 15.0),
                     seeds[4]),
    }
    return {name: in_place_test(rig, voltage, rms=level, band=band, duration=duration, fs=fs, seed=s, name=name)
            for name, (voltage, level, band, s) in plan.items()}
