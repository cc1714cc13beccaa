"""The chapter 5 rig: the NCEER 1:4 three-story building with active tendons (seed 5.1), calibrated
where the seed is silent to what it prints, and where each of its numbers comes from (``SOURCES``,
tagged as :mod:`.chapter_4.rig`'s).

The building is three 945 kg floors (6,250 lb, L1329) in modal form (Chung et al.'s model, chapter 3's
Example 1, is not printed); the tendons are chapter 3's Example 2 (k_0 = 8496 lb/in, θ = 36°,
L981); the actuator moves the frame that holds them, stabilized by position, velocity (an analog
differentiator of the LVDT) and pressure feedback (L1331, eqs. 3.17–3.20). Chung et al.'s matrices
and the actuator's gains are not printed; :func:`calibrate_tendon_rig` sets them, each group to the
printed numbers that pin it (see :data:`PINNED`):

- the building's stiffness matrix (six numbers: the bare frequencies and the orientation of the mode
  shapes, fitted from a shear building) and bare damping ratios: the building's poles
  *with tendons and actuator* (2.33, 7.37, 12.24 Hz, L1396), Table 5.5's uncontrolled damping (1.0,
  0.7, 0.4 %) and, for the three directions the poles leave free (the mode shapes), Table 5.2's
  uncontrolled profile: rms x1, x2 and ẍa1 against ẍa3 (0.065 in, 0.161 in, 36.1 in/s² at
  53.0 in/s², :data:`PROFILE`), in the broadband test on the rig itself. A shear building, whose
  three story stiffnesses the poles alone fix, puts a stiff top story on this building (x3 − x2
  0.020 in against the printed 0.071) and too much of the higher modes in ẍa1 (56.6 in/s²); the
  fitted matrix couples floors 1 and 3 (a frame that also bends), the rest of the row is predicted;
- the frame mass and the loop's gains and lags (:data:`START`): the two actuator pairs (−2.01 ±
  39.22j and −3.03 ± 43.26j Hz), the real pole at −140 Hz and the stroke per tendon force of Table
  5.2's uncontrolled row (0.002 in per 444 lbf), by least squares in log. With one frame coordinate
  the two pairs decay at nearly one rate (the loop couples them too strongly for two): the fit meets
  their frequencies, the real pole and the stroke, and the geometric mean of the two decay rates.

The poles are those of the command's identification test (the table held fixed, L1360).
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache

import numpy as np
import scipy.linalg
import scipy.optimize

from aseismic import _validate
from aseismic.actuators import HydraulicActuator, Tendons
from aseismic.actuators.hydraulic import MINERAL_OIL_BULK_MODULUS
from aseismic.dissertation.chapter_4.rig import APPORTIONED_AREA, APPORTIONED_BULK_MODULUS
from aseismic.errors import InputError
from aseismic.lab.calibrate import Calibration
from aseismic.lab.rig import FULL_SCALE_V, LAB_PISTON_AREA, Frame, Rig, Sensor, ShakeTable, TorsionalMode
from aseismic.structures import story_stiffness
from aseismic.units import INCH, LBF

__all__ = ["BUILDING_POLES_HZ", "ACTUATOR_POLES_HZ", "FIXED", "PINNED", "REAL_POLE_HZ", "SOURCES", "START",
           "STROKE_PER_FORCE", "PROFILE", "UNCONTROLLED_DAMPING", "calibrate_tendon_rig", "nceer_tendon",
           "stiffness_frame", "tendon_poles", "uncontrolled_profile"]

G = 9.80665
FLOOR_MASS = 6250.0 / 3 * LBF / G  # kg
BUILDING_POLES_HZ = (2.33, 7.37, 12.24)  # L1396
UNCONTROLLED_DAMPING = (0.010, 0.007, 0.004)  # Table 5.5
ACTUATOR_POLES_HZ = (complex(-2.01, 39.22), complex(-3.03, 43.26))  # L1396
REAL_POLE_HZ = -140.0  # L1396
STROKE_PER_FORCE = 0.002 * INCH / (444.0 * LBF)  # m/N: Table 5.2's uncontrolled x_a over f
STORIES_START = np.array([3e5, 7e5, 2.5e6])
"""N/m: the shear building the stiffness fit starts from (of the two with these poles, the one whose
first mode is nearer Table 5.2's uncontrolled profile, x1/x3 = 0.29: this one 0.36, the other 0.08)."""
TEST_BAND_HZ = (0.0, 10.0)  # Table 5.2's broadband test (L1470)
TEST_PERIOD_S = 20.0  # its drive's period: the lines the profile is computed on
TEST_DRIFT = 0.01  # the control tests ran on the building softened by about 1 % (L1460)
PROFILE_REFERENCE = ("a3", 53.0 * INCH)  # Table 5.2's uncontrolled rms ẍa3, m/s²
PROFILE = {"x1": 0.065 * INCH, "x2": 0.161 * INCH, "a1": 36.1 * INCH}
"""Table 5.2's uncontrolled rms x1, x2 (m) and ẍa1 (m/s²), each taken against :data:`PROFILE_REFERENCE`."""
TORSION_HZ = 100.0  # where the (unexcited) torsional mode is kept out of the way

LVDT_GAIN = 0.162 / (0.008 * INCH)
"""V/m: the command per stroke Table 5.2 implies for controller A, 0.162 V per 0.008 in rms (B–E give
0.048–0.050 in/V too: the position loop's static gain 1/g_x); x_a is then not a prediction."""
_SEARCH_LOOP_GAIN = 20418.0  # V/m: γ g_x where the global search found the two pairs
_SEARCH_VELOCITY_FEEDBACK = 9.93e5  # N·s/m: C_a there
START = {"tendons.frame_mass": 241.5, "actuator.gain": _SEARCH_LOOP_GAIN / LVDT_GAIN,
         "actuator.force_feedback": 9.8e-5 * 5.19 * LVDT_GAIN / _SEARCH_LOOP_GAIN,
         "actuator.valve_bandwidth_hz": 5.9, "actuator.differentiator_hz": 140.0}
"""Where the actuator fit starts: a global search (differential evolution) over the frame on its
tendons with the loop of eqs. 3.17–3.20 found this region, the only one with two light pairs near
40 Hz: a slow valve stage (the servo amplifier and valve, first order) integrates the loop's error."""
FIXED = {"actuator.time_constant": 0.040,
         "actuator.area_over_flow_gain": _SEARCH_VELOCITY_FEEDBACK / (12500 * LBF * LVDT_GAIN),
         "actuator.velocity_feedback": 1e-5 * LVDT_GAIN}
"""Held, not fitted (the printed numbers leave these directions free): the force lag τ and the natural
velocity feedback A/k_q (in the LVDT's volts) at the global search's values; the velocity gain η
small (1e-5 V per V/s of the LVDT), so the differentiator's pole, the seed's real pole, acts (the
fit would drive η to zero, and more of it couples the two pairs into one frequency: at 1e-4 s both
sit at 40.9 Hz)."""

PINNED = {
    "frame.frequencies_hz": "the building's poles with tendons and actuator, 2.33, 7.37, 12.24 Hz (L1396)",
    "frame.shapes": ("Table 5.2's uncontrolled rms x1, x2 and ẍa1 against its ẍa3: 0.065 in, 0.161 in, 36.1 in/s² "
                     "at 53.0 in/s² (the three directions of the stiffness matrix the poles leave free)"),
    "frame.damping": "Table 5.5's uncontrolled damping, 1.0, 0.7, 0.4 % (the identified poles' 0.21, 0.41, "
                     "0.41 % disagree, experiments.md §8)",
    "actuator": "the actuator pairs −2.01 ± 39.22j and −3.03 ± 43.26j Hz, the real pole −140 Hz (L1396) and "
                "Table 5.2's uncontrolled x_a/f = 0.002 in / 444 lbf, with the frame mass, by least squares",
}


def stiffness_frame(stiffness, damping) -> Frame:
    """Three floors of :data:`FLOOR_MASS` with the stiffness matrix ``stiffness`` (N/m, symmetric,
    positive definite) and bare modal ``damping`` ratios."""
    matrix = _validate.finite_array(stiffness, "stiffness", ndim=2)
    if matrix.shape != (3, 3) or not np.allclose(matrix, matrix.T):
        raise InputError(f"must be a symmetric 3x3 matrix, got shape {matrix.shape}", field="stiffness")
    mass = np.diag([FLOOR_MASS] * 3)
    omega_squared, shapes = scipy.linalg.eigh(matrix, mass)
    if omega_squared[0] <= 0:
        raise InputError("must be positive definite", field="stiffness")
    return Frame(masses=(FLOOR_MASS,) * 3, frequencies_hz=tuple(float(w) for w in np.sqrt(omega_squared) / (2 * np.pi)),
                 damping=tuple(float(z) for z in damping), shapes=tuple(tuple(float(v) for v in row) for row in shapes))


def tendon_poles(rig: Rig) -> dict:
    """The poles (Hz) of ``rig``'s command test (table fixed): ``building`` (the three lowest pairs
    as (frequency, damping ratio)), ``actuator`` (the pairs above 20 Hz, without the torsional
    mode, as complex numbers) and ``real`` (the real poles)."""
    if rig.tendons is None:
        raise InputError("must be a rig with tendons", field="rig.tendons")
    poles = np.linalg.eigvals(np.asarray(rig.plant(attached=True, table_locked=True).A)) / (2 * np.pi)
    upper = poles[poles.imag > 1e-9]
    upper = upper[np.argsort(upper.imag)]
    torsion = np.abs(np.abs(upper) - rig.torsion.frequency_hz) < 1e-6 * rig.torsion.frequency_hz
    upper = upper[~torsion]
    building = [(float(abs(p)), float(-p.real / abs(p))) for p in upper[:3]]
    return {"building": building, "actuator": [complex(p) for p in upper[3:]],
            "real": [float(p.real) for p in poles[np.abs(poles.imag) <= 1e-9]]}


def stroke_per_force(rig: Rig) -> float:
    """|x_a / f| (m/N) under the table's motion at the first mode, where the broadband test's rms lives."""
    response = rig.frequency_response(["x_a", "f"], "drive", [BUILDING_POLES_HZ[0]])
    return float(abs(response[0, 0] / response[1, 0]))


def _with(rig: Rig, values: dict) -> Rig:
    parts = {}
    for name, value in values.items():
        part, key = name.split(".")
        parts.setdefault(part, {})[key] = float(value)
    return dataclasses.replace(rig, **{part: dataclasses.replace(getattr(rig, part), **changes)
                                       for part, changes in parts.items()})


def uncontrolled_profile(rig: Rig) -> dict[str, float]:
    """The rms of x1, x2, ẍa1 and ẍa3 in Table 5.2's broadband test on ``rig`` softened by
    :data:`TEST_DRIFT` (tendons in place, u = 0), per unit of the flat table acceleration its drive
    asks of the bare table (:meth:`Rig.drive`), on the drive's lines (:data:`TEST_BAND_HZ`,
    :data:`TEST_PERIOD_S`: the softening moves the 1 %-damped first mode by half a line)."""
    rig = rig.softened(TEST_DRIFT)
    lines = np.arange(1, round(TEST_BAND_HZ[1] * TEST_PERIOD_S) + 1) / TEST_PERIOD_S
    names = [*PROFILE, PROFILE_REFERENCE[0]]
    response = rig.frequency_response(names, "drive", lines) / rig.table.bare_response(lines)
    return dict(zip(names, np.sqrt(np.sum(np.abs(response) ** 2, axis=1))))


def _building_miss(rig: Rig) -> np.ndarray:
    found = tendon_poles(rig)["building"]
    if len(found) < 3:
        return np.full(9, 5.0)
    frequency, damping = np.array(found).T
    profile = uncontrolled_profile(rig)
    reference, level = PROFILE_REFERENCE
    shape = [math.log(profile[name] / profile[reference] * level / value) for name, value in PROFILE.items()]
    return np.r_[np.log(frequency / BUILDING_POLES_HZ), np.log(damping / UNCONTROLLED_DAMPING), shape]


def _actuator_miss(rig: Rig) -> np.ndarray:
    poles = tendon_poles(rig)
    pairs, real = poles["actuator"], np.array(poles["real"])
    if len(pairs) != 2 or not np.any(real < 0):
        return np.full(6, 5.0)
    pairs = np.array(pairs)
    target = np.array(ACTUATOR_POLES_HZ)
    fast = real[np.argmin(np.abs(np.log(np.abs(real) / -REAL_POLE_HZ)))]
    miss = np.r_[np.log(pairs.imag / target.imag), np.log(pairs.real / target.real), np.log(fast / REAL_POLE_HZ),
                 np.log(stroke_per_force(rig) / STROKE_PER_FORCE)]
    return miss if np.all(np.isfinite(miss)) else np.full(6, 5.0)


def _fit(rig: Rig, names, start, miss) -> Rig:
    def residual(log_values):
        return miss(_with(rig, dict(zip(names, np.exp(log_values)))))

    fit = scipy.optimize.least_squares(residual, np.log(start), xtol=1e-12, ftol=1e-12, max_nfev=2000)
    return _with(rig, dict(zip(names, np.exp(fit.x))))


def calibrate_tendon_rig(rig: Rig, rounds: int = 3) -> tuple[Rig, list[Calibration]]:
    """``rig`` with its building (stiffness matrix through the poles and the uncontrolled profile, bare
    damping) and its actuator and frame set to the printed poles (see the module docstring),
    alternately, ``rounds`` times; the calibrations, one per printed number."""
    if rig.tendons is None:
        raise InputError("must be a rig with tendons", field="rig.tendons")
    names = list(START)
    for _ in range(rounds):
        rig = _fit_building(rig)
        rig = _fit(rig, names, [_value(rig, name) for name in names], _actuator_miss)
    return rig, _calibrations(rig)


def _fit_building(rig: Rig) -> Rig:
    """``rig`` with the building whose poles with the tendons and uncontrolled profile are the
    printed ones, from its present one: the bare frequencies, a rotation of the (mass-normalized)
    mode shapes and the bare damping ratios."""
    frame = rig.frame
    root_mass = np.sqrt(np.asarray(frame.masses))
    shapes = np.asarray(frame.shapes) * root_mass[:, None]
    orthonormal = shapes / np.linalg.norm(shapes, axis=0)

    def with_building(parameters):
        rotated = scipy.linalg.expm(_skew(parameters[3:6])) @ orthonormal / root_mass[:, None]
        return dataclasses.replace(rig, frame=dataclasses.replace(
            frame, frequencies_hz=tuple(np.exp(parameters[:3])), damping=tuple(np.exp(parameters[6:])),
            shapes=tuple(tuple(float(v) for v in row) for row in rotated)))

    start = np.r_[np.log(frame.frequencies_hz), np.zeros(3), np.log(frame.damping)]
    fit = scipy.optimize.least_squares(lambda p: _building_miss(with_building(p)), start, method="lm",
                                       xtol=1e-12, ftol=1e-12)
    return with_building(fit.x)


def _skew(vector) -> np.ndarray:
    """The skew-symmetric matrix whose exponential rotates about ``vector`` by its length."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _value(rig: Rig, name: str) -> float:
    part, key = name.split(".")
    return float(getattr(getattr(rig, part), key))


def _calibrations(rig: Rig) -> list[Calibration]:
    poles = tendon_poles(rig)
    found = []
    for k, ((frequency, damping), printed, ratio) in enumerate(zip(poles["building"], BUILDING_POLES_HZ,
                                                                    UNCONTROLLED_DAMPING)):
        found.append(Calibration(f"frame.frequencies_hz[{k}]", rig.frame.frequencies_hz[k], "Hz",
                                 f"pole {k + 1} with tendons (Hz)", printed, frequency))
        found.append(Calibration(f"frame.damping[{k}]", rig.frame.damping[k], "", f"mode {k + 1} damping (Table 5.5)",
                                 ratio, damping))
    profile = uncontrolled_profile(rig)
    reference, level = PROFILE_REFERENCE
    for name, printed in PROFILE.items():
        unit = "in/s²" if name.startswith("a") else "in"
        found.append(Calibration("frame.shapes", 0.0, "", f"Table 5.2 uncontrolled rms {name} at ẍa3 53.0 in/s² "
                                 f"({unit})", printed / INCH, profile[name] / profile[reference] * level / INCH))
    for k, (pole, printed) in enumerate(zip(poles["actuator"], ACTUATOR_POLES_HZ)):
        found.append(Calibration("actuator", 0.0, "", f"actuator pair {k + 1} frequency (Hz)", printed.imag, pole.imag))
        found.append(Calibration("actuator", 0.0, "", f"actuator pair {k + 1} real part (Hz)", printed.real, pole.real))
    fast = min(poles["real"], key=lambda p: abs(math.log(abs(p) / -REAL_POLE_HZ)) if p < 0 else math.inf)
    found.append(Calibration("actuator.differentiator_hz", rig.actuator.differentiator_hz, "Hz", "real pole (Hz)",
                             REAL_POLE_HZ, fast))
    found.append(Calibration("actuator.gain", rig.actuator.gain, "V/V",
                             "uncontrolled x_a/f (in/lbf)", 0.002 / 444.0, stroke_per_force(rig) * LBF / INCH))
    return found


def _uncalibrated() -> Rig:
    sensors = {"xg_dd": Sensor(20.0, 20.0 * 10 ** (-75 / 20)), **{f"a{i}": Sensor(20.0, 20.0 * 10 ** (-75 / 20))
                                                                   for i in (1, 2, 3)},
               "f": Sensor(20000.0, 20000.0 * 10 ** (-75 / 20))}
    values = {**START, **FIXED}
    actuator = HydraulicActuator.from_identified(
        force_gain=12500 * LBF, time_constant=values["actuator.time_constant"],
        area_over_flow_gain=values["actuator.area_over_flow_gain"], displacement_gain=LVDT_GAIN,
        gain=values["actuator.gain"], area=LAB_PISTON_AREA, bulk_modulus=MINERAL_OIL_BULK_MODULUS,
        velocity_feedback=values["actuator.velocity_feedback"], force_feedback=values["actuator.force_feedback"],
        valve_bandwidth_hz=values["actuator.valve_bandwidth_hz"],
        differentiator_hz=values["actuator.differentiator_hz"])
    return Rig(name="nceer-tendon", frame=stiffness_frame(story_stiffness(STORIES_START), UNCONTROLLED_DAMPING),
               torsion=TorsionalMode(frequency_hz=TORSION_HZ, damping=0.01, participation=0.0,
                                     sensor_shape=(0.0, 0.0, 0.0)),
               actuator=actuator, table=ShakeTable(mass=4500.0, bandwidth_hz=100.0, damping=0.7), sensors=sensors,
               tendons=Tendons(stiffness=8496 * LBF / INCH, angle=math.radians(36.0),
                               frame_mass=START["tendons.frame_mass"]))


@cache
def _calibrated() -> tuple[Rig, tuple[Calibration, ...]]:
    rig, calibrations = calibrate_tendon_rig(_uncalibrated())
    span = FULL_SCALE_V / LVDT_GAIN  # the loop's LVDT is the recorded x_a
    rig = dataclasses.replace(rig, sensors={**rig.sensors, "x_a": Sensor(span, span * 10 ** (-75 / 20))})
    return rig, tuple(calibrations)


def nceer_tendon() -> Rig:
    """The chapter 5 rig, calibrated (computed once per process)."""
    return _calibrated()[0]


_TENDON_SEARCH = (
    "held at the global search's value (dissertation.chapter_5.rig.START), which the search set to the two light "
    "actuator pairs, −2.01 ± 39.22j and −3.03 ± 43.26j Hz (L1396); the least-squares fit of the others leaves it there "
    "(dissertation.chapter_5.rig.FIXED)")


SOURCES = {
    "nceer-tendon": {
        "frame.masses": "printed: 6,250 lb distributed evenly among the three floors (L1329), 945 kg each",
        "frame.shapes": f"calibrated: {PINNED['frame.shapes']}",
        "frame.frequencies_hz": f"calibrated: {PINNED['frame.frequencies_hz']}",
        "frame.damping": f"calibrated: {PINNED['frame.damping']}",
        "frame": ("calibrated: the stiffness matrix (six entries) with the frequencies and the shapes (their targets "
                  "above), from a shear "
                  "building (Chung et al.'s model is one, Example 1, L894), which the poles alone fix but which puts "
                  "a stiff top story on this building; Table 3.2's Example 1 stand-in (2.10/5.93/8.01 Hz bare) does "
                  "not describe it"),
        "torsion": "assumed: none (participation 0; the seed reports no torsional mode for this building)",
        "tendons.stiffness": "printed: k_0 = 8496 lb/in, 4 × 2124 (Example 2, L981: the same tendons)",
        "tendons.angle": "printed: 36° (Example 2, L981)",
        "tendons.damping": "printed: c_0 = 0 (Example 2, L981)",
        "tendons.frame_mass": (f"calibrated: {PINNED['actuator']} (Example 2's 0.417 lb·s²/in, 73 kg, "
                               "gives no pair near 40 Hz with this stroke)"),
        "actuator.force_gain": ("assumed: chapter 3's 12,500 lb/V (eq. 3.22), the identified servo-hydraulic "
                                "actuator of the same kind; chapter 5 prints none"),
        "actuator.position_feedback": ("calibrated: 1/g_x to controller A's rms x_a per rms u_c of Table 5.2, "
                                       "0.008 in / 0.162 V (B–E: 0.048–0.050 in/V); A's x_a is therefore not a "
                                       "prediction"),
        "actuator.gain": f"calibrated: {PINNED['actuator']}",
        "actuator.force_feedback": f"calibrated: {PINNED['actuator']}",
        "actuator.valve_bandwidth_hz": f"calibrated: {PINNED['actuator']}",
        "actuator.differentiator_hz": "calibrated: the real pole at −140 Hz (L1396)",
        "actuator.time_constant": (f"calibrated: {FIXED['actuator.time_constant']} s, {_TENDON_SEARCH}"),
        "actuator.area": APPORTIONED_AREA,
        "actuator.bulk_modulus": APPORTIONED_BULK_MODULUS,
        "actuator.area_over_flow_gain": (f"calibrated: {FIXED['actuator.area_over_flow_gain']:.4g} s "
                                         f"(in the LVDT's volts), {_TENDON_SEARCH}"),
        "actuator.velocity_feedback": (f"calibrated: η = {FIXED['actuator.velocity_feedback']:.4g} V·s/m, "
                                       "held small so that the differentiator's pole is the seed's real pole at "
                                       "−140 Hz (L1396); larger, it couples the two actuator pairs into one "
                                       "frequency (see dissertation.chapter_5.rig.FIXED)"),
        "actuator": ("calibrated: tendons.frame_mass, actuator.gain, .force_feedback and .valve_bandwidth_hz "
                     f"together to {PINNED['actuator']}; the two actuator pairs decay at nearly one rate "
                     "with one frame coordinate; the fit gives 40.1 and 42.3 Hz at −1.97 and −2.91 Hz (seed 39.22, "
                     "43.26; −2.01, −3.03)"),
        "table": ("assumed: the 12 × 12 ft NCEER simulator (L1327), 4500 kg, its displacement loop at 100 Hz, 0.7; "
                  "at 40 Hz controller E, which measures ẍg, destabilizes the loop through the table (the actuator "
                  "reacts on it) at 41 Hz, where the seed found all 21 designs stable (L1460)"),
        "sensors": ("assumed: accelerometers ±20 m/s², the tendons' force sum ±20 kN, the LVDT its loop's ±10 V; "
                    "noise 75 dB below span (L297)"),
        "drift": "printed: about a 1 % decrease of the first three frequencies before the control tests (L1460)",
    },
}
