"""The identification tests of a rig: one test per input, recorded as a lab's data
acquisition records them.

- ``xg_dd``: the table is driven (through the bare table's compensation, :meth:`Rig.drive`) with
  band-limited white noise, the actuator attached with u = 0 (or, ``attached=False``, detached:
  f = 0, the semi-active identification's ground test); the excited channel is the *measured*
  table acceleration, so its dips at the resonances are in the record, as in a real test;
- ``u``: the actuator command is band-limited white noise, the table held fixed. In the
  closed-loop tests the table is driven, and the actuator's reaction on it is a loop the
  identified model does not have.

Every channel is recorded in volts, as its conditioned sensor gives it (:attr:`Sensor.gain`; the
command u is volts already), so the identified model is in volts, as a laboratory's are.
The analog signals are the exact periodic response of the rig to the periodic noise at
``oversample · fs`` (or, ``periodic=False``, its exact response from rest to the drive faded in over
:data:`FADE_IN_S`, as a real test that starts with the rig at rest records it); every sensor adds
its noise floor, and the acquisition chain of :func:`aseismic.measure.acquire` filters, samples and
quantizes them (auto-ranged, as the analyzer's input amplifiers are set to fill the converters),
each channel through its own filter, matched
to within 1° (:data:`CUTOFF_SPREAD`). The result is a :class:`~aseismic.measured.TestRecord`
that ``aseismic identify`` reads like a real one; its calibration (:meth:`Rig.calibration`) says that
each channel holds volts, of which sensor, at which sensitivity and where, and is written beside each
dataset.
"""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.lab.rig import Rig
from aseismic.lab.testbed import periodic_response, response_from_rest, with_sensor_noise
from aseismic.measure.acquisition import AntiAliasFilter, acquire
from aseismic.measured import Drive, TestRecord
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["identification_drive", "identification_test"]

EXCITED = (GROUND_ACCELERATION, "u")
FADE_IN_S = 2.0
"""A test from rest (``periodic=False``) fades its drive in over its first two seconds, as a table
controller starts a test: a displacement command that started at its first value would be a step of
the table. The fade ``τ³(10 − 15τ + 6τ²)``, ``τ = t / FADE_IN_S``, starts with zero value, slope and
curvature, so the table's acceleration starts at zero."""

CUTOFF_SPREAD = 0.0015
"""The channels' anti-aliasing cutoffs differ by up to ±0.15 %: within 0.06 dB / 1° of each other up
to 90 % of the cutoff, the XFM82's matching (L303)."""


def identification_test(rig: Rig, excited: str, *, rms: float, band, duration: float, fs: float, seed: int,
                        outputs=None, oversample: int = 4, bits: int | None = 16, attached: bool = True,
                        periodic: bool = True) -> TestRecord:
    """One identification test of ``rig`` (see the module docstring): ``rms`` in m/s² (the bare
    table's acceleration) or V (the command), over ``band`` (Hz), ``duration`` s at ``fs``;
    ``outputs`` default to the rig's :attr:`~aseismic.lab.rig.Rig.channels`; ``attached``: the
    actuator in place in the ground test (the command test needs it); ``periodic``: the rig's
    steady-state response to the noise repeated (False: the test starts with the rig at rest, its
    start-up transient in the record, :func:`~aseismic.lab.testbed.response_from_rest`)."""
    if excited not in EXCITED:
        raise InputError(f"must be one of {list(EXCITED)}, got {excited!r}", field="excited")
    if not isinstance(attached, bool) or (excited == "u" and not attached):
        raise InputError(f"must be True or False, and True for the command test, got {attached!r}", field="attached")
    _check_start(periodic, excited, band)
    respond = periodic_response if periodic else response_from_rest
    factor = _validate.integer_in(oversample, 1, 64, "oversample")
    rate = _validate.positive(fs, "fs")
    fine = factor * rate
    names = [name for name in (rig.channels if outputs is None else outputs) if name != excited]
    seeds = np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed")).generate_state(len(names) + 3)
    noise = _noise(rms, band, duration, fine, factor, int(seeds[0]))
    if excited == GROUND_ACCELERATION:
        channels = [GROUND_ACCELERATION, *names]
        column = rig.plant(attached=attached)[channels, "drive"]
        drive = rig.drive(noise, fine)
        analog = dict(zip(channels, respond(column, drive if periodic else _faded_in(drive, fine), fine)))
    else:
        column = rig.plant(attached=True, table_locked=True)[names, "u"]
        played = noise if periodic else _faded_in(noise, fine)
        analog = {"u": played, **dict(zip(names, respond(column, played, fine)))}
    analog = rig.volts(analog)
    floors = {name: rig.sensors[name].noise * rig.sensors[name].gain for name in analog if name in rig.sensors}
    analog = with_sensor_noise(analog, fine, floors, (0.0, min(0.4 * rate, 0.5 * fine)), seeds[1:])
    spread = np.random.default_rng(seeds[-1]).uniform(-CUTOFF_SPREAD, CUTOFF_SPREAD, len(analog))
    sampled = {}
    for name, deviation in zip(analog, spread):  # each channel its own filter, matched as the XFM82s are
        sampled |= acquire({name: analog[name]}, fine, rate, AntiAliasFilter(0.4 * rate * (1 + deviation)), bits=bits)
    calibration = rig.calibration(sampled)
    calibration[excited] = calibration.get(excited, {}) | {"hold": "none"}  # sampled like the outputs
    return TestRecord(f"{excited}-test", rate, excited, sampled, calibration)


def _check_start(periodic, excited: str, band) -> None:
    """``periodic`` is a bool, and a ground test from rest has a band that starts above 0 Hz."""
    if not isinstance(periodic, bool):
        raise InputError(f"must be True or False, got {periodic!r}", field="periodic")
    if not periodic and excited == GROUND_ACCELERATION and band[0] <= 0:
        raise InputError(f"must start above 0 Hz for a ground test from rest, got {band}: the table's displacement "
                         "command of a noise reaching 0 Hz wanders without bound, and a periodic test does not start",
                         field="band")


def _faded_in(signal: np.ndarray, fs: float) -> np.ndarray:
    """``signal`` (sampled at ``fs`` Hz) with its first :data:`FADE_IN_S` seconds faded in."""
    n = min(signal.size, int(round(FADE_IN_S * fs)))
    tau = np.arange(n) / n
    out = np.array(signal, float)
    out[:n] *= tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    return out


def _noise(rms: float, band, duration: float, fine: float, factor: int, seed: int) -> np.ndarray:
    """The test's band-limited white noise at ``fine`` Hz, whole samples at ``fine / factor``."""
    noise = band_limited_white_noise(duration, 1.0 / fine, rms, band, seed=seed).acceleration
    return noise[: noise.size - noise.size % factor]


def identification_drive(rig: Rig, excited: str, *, rms: float, band, duration: float, fs: float, seed: int,
                         oversample: int = 4, periodic: bool = True) -> Drive:
    """What :func:`identification_test` plays (same arguments, same seed): for ``xg_dd`` the shake
    table's displacement command (m) through the bare table's compensation (:meth:`Rig.drive`), for
    ``u`` the actuator's command (V), at ``oversample · fs``, for a real table or actuator controller.

    Parameters
    ----------
    rig : Rig
        The rig (its table's compensation shapes the table command).
    excited : str
        ``"xg_dd"`` or ``"u"``.
    rms, band, duration, fs, seed, oversample, periodic
        As for :func:`identification_test`: m/s² or V, Hz, s, Hz, the seed, the oversampling, and
        whether the test is periodic (False: the drive fades in over :data:`FADE_IN_S`).

    Returns
    -------
    Drive

    Raises
    ------
    InputError
        Naming the argument, as :func:`identification_test`.

    Examples
    --------
    >>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
    >>> drive = identification_drive(notre_dame_bracing(), "u", rms=0.1, band=(0.0, 50.0), duration=2.0,
    ...                              fs=250.0, seed=3)
    >>> drive.fs, drive.unit, drive.values.size
    (1000.0, 'V', 2000)
    """
    if excited not in EXCITED:
        raise InputError(f"must be one of {list(EXCITED)}, got {excited!r}", field="excited")
    _check_start(periodic, excited, band)
    factor = _validate.integer_in(oversample, 1, 64, "oversample")
    fine = factor * _validate.positive(fs, "fs")
    first = np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed")).generate_state(1)
    noise = _noise(rms, band, duration, fine, factor, int(first[0]))  # the first word of identification_test's
    if excited == GROUND_ACCELERATION:
        played, what, unit = rig.drive(noise, fine), "table displacement command", "m"
    else:
        played, what, unit = noise, "actuator command", "V"
    return Drive(f"{excited}-test", what, unit, fine, played if periodic else _faded_in(played, fine))
