"""The controlled tests on an MR damper rig: the table drives, the cases (uncontrolled, passive,
clipped-optimal) and what a table reports of each run.

- **Drives** are the table's displacement command at the rig's integration rate, through the bare
  table's compensation (:meth:`~aseismic.lab.rig.Rig.drive`): :func:`earthquake_drive` plays a
  record ``speed`` times faster at an amplitude (1.2 is 120 % of the recorded); :func:`random_drive`
  is a random-phase multisine over the band whose acceleration spectrum rises as ``f^exponent``
  (0: flat), at an rms of the bare table's acceleration, faded in and out.
- **Cases** (:func:`run_case`): ``None`` is uncontrolled, the damper detached (the linear frame);
  a number is a constant voltage (passive-off 0 V, passive-on V_max); a
  a :class:`~aseismic.digital.DigitalController` is a clipped-optimal controller on the DSP.
- **What a run reports** (:class:`CaseResult`): the floors' displacements x1–x3 and drifts d1–d3
  relative to the ground, the absolute accelerations ẍa1–3, the damper's x_d and force f, each
  about its value at the rig's rest: the LVDTs are zeroed before the test (the accumulator's
  preload deflects floor 1 at rest) and a piezoelectric force ring reads no static preload; as
  peaks, and as rms about the mean over the record after its fade-in.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.optimize

from aseismic import _validate
from aseismic.design import AuthorityMatch, match_authority
from aseismic.digital.controller import DigitalController
from aseismic.errors import DesignError, InputError, InputTypeError
from aseismic.excitation import GroundMotion, band_limited_white_noise
from aseismic.lab.damper_design import clipped_optimal, integrated_response
from aseismic.lab.damper_rig import STEP, DamperRig, simulate
from aseismic.lab.in_place import FADE
from aseismic.lab.testbed import periodic_response

__all__ = ["CHANNELS", "VALIDATED", "CaseResult", "DamperDesign", "calibrate_design", "earthquake_drive",
           "integrated_model_check", "random_drive", "run_case", "spectrum_exponent"]

CHANNELS = ("x1", "x2", "x3", "d1", "d2", "d3", "a1", "a2", "a3", "x_d", "f")
PAD = 10.0
"""s of zeros after a drive: the uncontrolled frame's periodic response then starts from rest."""
SETTLE = 2.0
"""s after the fade-in before a random test's rms is taken."""
PEAK_TOLERANCE = 0.05
"""A calibrated peak force's acceptance (relative): Table 9.3's forces, ± 5 % (issue 11)."""


DETACHED_DECIMATION = 10
"""The detached frame's response is computed at a tenth of the integration rate (1 kHz): it is
linear and its drives end below 25 Hz."""


@dataclasses.dataclass(frozen=True)
class CaseResult:
    """One run's ``peak`` and ``rms`` of each of :data:`CHANNELS` (SI; see the module), the peak
    velocity of floor 1 relative to the table (m/s) and the run's duration (s)."""

    peak: dict[str, float]
    rms: dict[str, float]
    velocity: float
    duration: float


def earthquake_drive(rig: DamperRig, record: GroundMotion, *, speed: float, amplitude: float,
                     tail: float = 2.0) -> np.ndarray:
    """The table command (m, at the rig's integration rate) that plays ``record`` ``speed`` times
    faster at ``amplitude`` times its recorded acceleration on the bare table, ``tail`` s after it."""
    _rig(rig)
    if not isinstance(record, GroundMotion):
        raise InputTypeError(f"must be a GroundMotion, got {type(record).__name__}", field="record")
    played = record.time_compressed(_validate.positive(speed, "speed"))
    level = _validate.positive(amplitude, "amplitude")
    samples = int(round((played.duration + _validate.non_negative(tail, "tail")) / STEP))
    time = np.arange(samples + int(round(PAD / STEP))) * STEP
    return rig.rig.drive(level * played.at(time), 1.0 / STEP)[:samples] * _fade(samples, start=False)


def random_drive(rig: DamperRig, *, rms: float, band, duration: float, exponent: float, seed: int) -> np.ndarray:
    """The table command (m, at the rig's integration rate) of a random-phase multisine over
    ``band`` (Hz) whose acceleration's spectral density rises as ``f^exponent``, ``rms`` m/s² on the
    bare table, ``duration`` s, faded in and out over :data:`~aseismic.lab.in_place.FADE` s."""
    _rig(rig)
    level = _validate.positive(rms, "rms")
    power = _validate.finite_number(exponent, "exponent")
    length = _validate.positive(duration, "duration")
    if length <= 2 * FADE + SETTLE:
        raise InputError(f"must exceed {2 * FADE + SETTLE:g} s (the fades and the settling)", field="duration")
    flat = band_limited_white_noise(length, STEP, 1.0, band, seed, flat=True).acceleration
    spectrum = np.fft.rfft(flat)
    frequency = np.fft.rfftfreq(flat.size, STEP)
    lines = frequency > 0
    spectrum[lines] *= (frequency[lines] / frequency[lines].max()) ** (power / 2)
    shaped = np.fft.irfft(spectrum, flat.size)
    shaped *= level / np.sqrt(np.mean(shaped**2))
    # The fade acts on the displacement command, after the compensation: a faded acceleration
    # would put lines between the multisine's, where 1/s² makes the command drift.
    return rig.rig.drive(shaped, 1.0 / STEP) * _fade(flat.size, start=True)


def _fade(samples: int, start: bool) -> np.ndarray:
    """A cosine taper over :data:`FADE` s at the end (and at the start)."""
    taper = np.ones(samples)
    ramp = min(int(round(FADE / STEP)), samples // 2)
    rise = 0.5 - 0.5 * np.cos(np.pi * np.arange(ramp) / ramp)
    taper[samples - ramp:] = rise[::-1]
    if start:
        taper[:ramp] = rise
    return taper


def spectrum_exponent(rig: DamperRig, *, channel: str, target: float, rms: float, band,
                      bounds=(0.0, 6.0)) -> float:
    """The exponent of :func:`random_drive` at which the uncontrolled (detached) rms of ``channel``
    is ``target`` (SI) for ``rms`` m/s² over ``band``: from the frame's frequency response on 0.005 Hz
    lines (a multisine's rms, without its record's line spacing), by bisection within ``bounds``."""
    _rig(rig)
    goal = _validate.positive(target, "target")
    level = _validate.positive(rms, "rms")
    low, high = (_validate.finite_number(v, "band") for v in band)
    frequency = np.arange(max(low, 0.005), high + 1e-9, 0.005)
    response = rig.rig.frequency_response([channel], "drive", frequency, attached=False)[0]
    gain = np.abs(response / rig.rig.table.bare_response(frequency)) ** 2

    def excess(power):
        weights = (frequency / frequency.max()) ** power
        return level * np.sqrt(np.sum(gain * weights) / np.sum(weights)) - goal

    first, last = (_validate.finite_number(v, "bounds") for v in bounds)
    if excess(first) * excess(last) > 0:
        raise InputError(f"no exponent within {first:g}..{last:g} gives the rms {goal:g} of {channel}", field="target")
    return float(scipy.optimize.brentq(excess, first, last, xtol=1e-6))


def run_case(rig: DamperRig, drive, case, *, transient: bool, velocity_bound: float | None = None) -> CaseResult:
    """Run ``case`` (None, a voltage, or a :class:`~aseismic.digital.DigitalController`) under
    ``drive``; ``transient``: the rms over the whole run (an earthquake) or after the fade-in and
    :data:`SETTLE` (a random test);
    ``velocity_bound``: see :func:`~aseismic.lab.damper_rig.simulate` (the detached frame's
    :attr:`CaseResult.velocity` under the same drive: a damper, which only dissipates, keeps below it)."""
    _rig(rig)
    table = _validate.finite_array(drive, "drive", ndim=1, min_size=2)
    step = STEP
    if case is None:
        channels, step = _detached(rig, table), STEP * DETACHED_DECIMATION
    elif isinstance(case, DigitalController):
        channels = simulate(rig, table, control=case, velocity_bound=velocity_bound).channels
    else:
        channels = simulate(rig, table, _validate.non_negative(case, "case"), velocity_bound=velocity_bound).channels
    start = 0 if transient else int(round((FADE + SETTLE) / step))
    about = {name: channels[name] - channels[name][0] for name in CHANNELS}
    return CaseResult(peak={name: float(np.max(np.abs(values))) for name, values in about.items()},
                      rms={name: float(np.std(values[start:])) for name, values in about.items()},
                      velocity=float(np.max(np.abs(np.gradient(channels["x1"], step)))), duration=table.size * STEP)


def _detached(rig: DamperRig, drive: np.ndarray) -> dict[str, np.ndarray]:
    """The frame without the damper (the linear rig, f = 0) from rest: its periodic response to the
    drive padded with :data:`PAD` s of zeros; x_d is the damper's end (floor 1 or the attachment's node)."""
    plant = rig.plant()
    names = [name for name in CHANNELS if name not in ("x_d", "f")]
    coordinate = rig.rig.device_coordinate
    padded = np.concatenate([drive, np.zeros(int(round(PAD / STEP)))])[::DETACHED_DECIMATION]
    kept = -(-drive.size // DETACHED_DECIMATION)
    outputs = names if coordinate in names else [*names, coordinate]
    response = periodic_response(plant[outputs, "drive"], padded, 1.0 / (STEP * DETACHED_DECIMATION))[:, :kept]
    channels = dict(zip(outputs, response))
    channels.update(x_d=channels[coordinate], f=np.zeros(kept))
    return channels


def _rig(rig) -> None:
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")


@dataclasses.dataclass(frozen=True)
class DamperDesign:
    """One clipped-optimal design of Table 9.2: ``weights`` on outputs of the design model
    (:func:`~aseismic.lab.damper_design.design_model`) and the peak force (N) its weight r is
    calibrated to at the calibration earthquake."""

    name: str
    weights: dict
    peak_force: float

    def __post_init__(self):
        if not self.weights:
            raise InputError("needs at least one weighted output", field=f"design.{self.name}.weights")
        _validate.positive(self.peak_force, f"design.{self.name}.peak_force")


def calibrate_design(rig: DamperRig, model, design: DamperDesign, drive, *, fs: float = 1000.0,
                     bounds=(1e-2, 1e-9)) -> tuple[float, object]:
    """The weight r (from ``bounds[0]`` down towards ``bounds[1]``) at which ``design``'s peak
    force under ``drive`` is its ``peak_force``, and the match (:func:`~aseismic.design.match_authority`).
    A force beyond reach down to ``bounds[1]`` is the design's shortfall, not an error: as r falls the
    clipped-optimal law turns bang-bang and its force saturates (below the damper's at V_max), so the
    design keeps ``bounds[1]`` and the match says it did not reach (``reached`` False, its ``value``)."""
    if not isinstance(design, DamperDesign):
        raise InputTypeError(f"must be a DamperDesign, got {type(design).__name__}", field="design")

    def peak(weight):
        control = DigitalController(clipped_optimal(model, design.weights, weight), fs=fs)
        return run_case(rig, drive, control, transient=True).peak["f"]

    try:
        found = match_authority(peak, design.peak_force, start=bounds[0], stop=bounds[1], relative_tolerance=0.01)
    except DesignError as error:
        if error.field != "stop":
            raise
        return bounds[1], AuthorityMatch(False, bounds[1], peak(bounds[1]), design.peak_force)
    # A peak force can jump with r (a switching instant of the law moves): the closest weight below
    # the jump is kept when it is within PEAK_TOLERANCE of the target.
    if not found.reached and abs(found.value / design.peak_force - 1.0) > PEAK_TOLERANCE:
        raise InputError(f"no weight within {bounds} reaches the peak force {design.peak_force:g} N",
                         field=f"design.{design.name}.peak_force")
    return found.weight, found


VALIDATED = ("x1", "x2", "x3", "a1", "a2", "a3", "f")
"""The floor responses (and the force) the integrated model is compared on."""


def integrated_model_check(rig: DamperRig, model, device, control: DigitalController, drive, *,
                           settle: float = 5.0) -> dict[str, dict[str, float]]:
    """The rig under ``control`` and ``drive`` against the integrated model
    (:func:`~aseismic.lab.damper_design.integrated_response`) driven by the rig's table
    acceleration: per channel of :data:`VALIDATED`, both rms values (SI, about the mean, after
    ``settle`` s: the model starts from rest, not from the preload's equilibrium) and their ratio."""
    _rig(rig)
    table = _validate.finite_array(drive, "drive", ndim=1, min_size=2)
    bound = run_case(rig, table, None, transient=False).velocity
    channels = simulate(rig, table, control=control, velocity_bound=bound).channels
    ratio = DETACHED_DECIMATION
    fs = 1.0 / (STEP * ratio)
    response = integrated_response(model, device, control, channels["xg_dd"][::ratio], fs, rig.v_max)
    start = int(round(_validate.non_negative(settle, "settle") * fs))
    checks = {}
    for name in VALIDATED:
        ours = float(np.std(channels[name][::ratio][start:]))
        theirs = float(np.std(np.asarray(response["x_d" if name == "x1" else name])[start:]))
        checks[name] = {"rig": ours, "model": theirs, "ratio": theirs / ours}
    return checks
