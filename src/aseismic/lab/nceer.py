"""The chapter 5 rig: the NCEER 1:4 three-story building with active tendons (seed 5.1), calibrated
where the seed is silent to what it prints.

The building is a shear building of three 945 kg floors (6,250 lb, L1329; Chung et al.'s model is
one, chapter 3's Example 1); the tendons are chapter 3's Example 2 (k_0 = 8496 lb/in, θ = 36°,
L981); the actuator moves the frame that holds them, stabilized by position, velocity (an analog
differentiator of the LVDT) and pressure feedback (L1331, eqs. 3.17–3.20). Chung et al.'s matrices
and the actuator's gains are not printed; :func:`calibrate_tendon_rig` sets them, each group to the
printed numbers that pin it (see :data:`PINNED`):

- the three story stiffnesses and bare damping ratios: the building's poles *with tendons and
  actuator* (2.33, 7.37, 12.24 Hz, L1396) and Table 5.5's uncontrolled damping (1.0, 0.7, 0.4 %);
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

from aseismic.errors import InputError
from aseismic.lab.calibrate import Calibration
from aseismic.lab.rig import FULL_SCALE_V, Frame, Rig, Sensor, ServoActuator, ShakeTable, Tendons, TorsionalMode
from aseismic.structures import story_stiffness
from aseismic.units import INCH, LBF

__all__ = ["BUILDING_POLES_HZ", "ACTUATOR_POLES_HZ", "FIXED", "PINNED", "REAL_POLE_HZ", "START", "STROKE_PER_FORCE",
           "UNCONTROLLED_DAMPING", "calibrate_tendon_rig", "nceer_tendon", "shear_frame", "tendon_poles"]

G = 9.80665
FLOOR_MASS = 6250.0 / 3 * LBF / G  # kg
BUILDING_POLES_HZ = (2.33, 7.37, 12.24)  # L1396
UNCONTROLLED_DAMPING = (0.010, 0.007, 0.004)  # Table 5.5
ACTUATOR_POLES_HZ = (complex(-2.01, 39.22), complex(-3.03, 43.26))  # L1396
REAL_POLE_HZ = -140.0  # L1396
STROKE_PER_FORCE = 0.002 * INCH / (444.0 * LBF)  # m/N: Table 5.2's uncontrolled x_a over f
STORIES_START = np.array([3e5, 7e5, 2.5e6])
"""N/m: the start that selects, of the two shear buildings with these poles, the one whose first mode
has Table 5.2's uncontrolled profile (x1/x3 = 0.29: this one 0.36, the other 0.08)."""
TORSION_HZ = 100.0  # where the (unexcited) torsional mode is kept out of the way

LVDT_GAIN = 0.162 / (0.008 * INCH)
"""V/m: the command per stroke Table 5.2 implies for controller A, 0.162 V per 0.008 in rms (B–E give
0.048–0.050 in/V too: the position loop's static gain 1/g_x); x_a is then not a prediction."""
_SEARCH_LOOP_GAIN = 20418.0  # V/m: γ g_x where the global search found the two pairs
_SEARCH_VELOCITY_FEEDBACK = 9.93e5  # N·s/m: C_a there
START = {"tendons.frame_mass": 241.5, "actuator.position_gain": _SEARCH_LOOP_GAIN / LVDT_GAIN,
         "actuator.pressure_gain": 9.8e-5 * 5.19 * LVDT_GAIN / _SEARCH_LOOP_GAIN,
         "actuator.valve_bandwidth_hz": 5.9, "actuator.differentiator_hz": 140.0}
"""Where the actuator fit starts: a global search (differential evolution) over the frame on its
tendons with the loop of eqs. 3.17–3.20 found this region, the only one with two light pairs near
40 Hz: a slow valve stage (the servo amplifier and valve, first order) integrates the loop's error."""
FIXED = {"actuator.time_constant": 0.040,
         "actuator.velocity_ratio": _SEARCH_VELOCITY_FEEDBACK / (12500 * LBF * LVDT_GAIN),
         "actuator.velocity_gain": 1e-5}
"""Held, not fitted (the printed numbers leave these directions free): the force lag τ and the natural
velocity feedback A/k_q (in the LVDT's volts) at the global search's values; the velocity gain η
small (s), so the differentiator's pole, the seed's real pole, acts (the fit would drive η to zero,
and more of it couples the two pairs into one frequency: at 1e-4 s both sit at 40.9 Hz)."""

PINNED = {
    "frame.frequencies_hz": "the building's poles with tendons and actuator, 2.33, 7.37, 12.24 Hz (L1396)",
    "frame.damping": "Table 5.5's uncontrolled damping, 1.0, 0.7, 0.4 % (the identified poles' 0.21, 0.41, "
                     "0.41 % disagree, experiments.md §8)",
    "actuator": "the actuator pairs −2.01 ± 39.22j and −3.03 ± 43.26j Hz, the real pole −140 Hz (L1396) and "
                "Table 5.2's uncontrolled x_a/f = 0.002 in / 444 lbf, with the frame mass, by least squares",
}


def shear_frame(stories, damping) -> Frame:
    """Three floors of :data:`FLOOR_MASS` joined by ``stories`` (N/m, from the ground up), with
    bare modal ``damping`` ratios."""
    mass = np.diag([FLOOR_MASS] * 3)
    omega_squared, shapes = scipy.linalg.eigh(story_stiffness(stories), mass)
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


def _building_miss(rig: Rig) -> np.ndarray:
    found = tendon_poles(rig)["building"]
    if len(found) < 3:
        return np.full(6, 5.0)
    frequency, damping = np.array(found).T
    return np.r_[np.log(frequency / BUILDING_POLES_HZ), np.log(damping / UNCONTROLLED_DAMPING)]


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
    """``rig`` with its building (story stiffnesses through the bare frequencies, bare damping) and its
    actuator and frame set to the printed poles (see the module docstring), alternately, ``rounds``
    times; the calibrations, one per printed number."""
    if rig.tendons is None:
        raise InputError("must be a rig with tendons", field="rig.tendons")
    names = list(START)
    stories = STORIES_START
    for _ in range(rounds):
        rig, stories = _fit_building(rig, stories)
        rig = _fit(rig, names, [_value(rig, name) for name in names], _actuator_miss)
    return rig, _calibrations(rig)


def _fit_building(rig: Rig, stories) -> tuple[Rig, np.ndarray]:
    """``rig`` with the shear building whose poles with the tendons are the printed ones, from ``stories``."""
    def with_building(log_values):
        values = np.exp(log_values)
        return dataclasses.replace(rig, frame=shear_frame(values[:3], values[3:]))

    fit = scipy.optimize.least_squares(lambda p: _building_miss(with_building(p)),
                                       np.log(np.r_[stories, rig.frame.damping]), xtol=1e-12, ftol=1e-12)
    return with_building(fit.x), np.exp(fit.x[:3])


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
    for k, (pole, printed) in enumerate(zip(poles["actuator"], ACTUATOR_POLES_HZ)):
        found.append(Calibration("actuator", 0.0, "", f"actuator pair {k + 1} frequency (Hz)", printed.imag, pole.imag))
        found.append(Calibration("actuator", 0.0, "", f"actuator pair {k + 1} real part (Hz)", printed.real, pole.real))
    fast = min(poles["real"], key=lambda p: abs(math.log(abs(p) / -REAL_POLE_HZ)) if p < 0 else math.inf)
    found.append(Calibration("actuator.differentiator_hz", rig.actuator.differentiator_hz, "Hz", "real pole (Hz)",
                             REAL_POLE_HZ, fast))
    found.append(Calibration("actuator.position_gain", rig.actuator.position_gain, "V/V",
                             "uncontrolled x_a/f (in/lbf)", 0.002 / 444.0, stroke_per_force(rig) * LBF / INCH))
    return found


def _uncalibrated() -> Rig:
    sensors = {"xg_dd": Sensor(20.0, 20.0 * 10 ** (-75 / 20)), **{f"a{i}": Sensor(20.0, 20.0 * 10 ** (-75 / 20))
                                                                   for i in (1, 2, 3)},
               "f": Sensor(20000.0, 20000.0 * 10 ** (-75 / 20))}
    values = {**START, **FIXED}
    actuator = ServoActuator(force_gain=12500 * LBF, position_gain=values["actuator.position_gain"],
                             time_constant=values["actuator.time_constant"],
                             velocity_ratio=values["actuator.velocity_ratio"], sensor_gain=LVDT_GAIN,
                             valve_bandwidth_hz=values["actuator.valve_bandwidth_hz"],
                             velocity_gain=values["actuator.velocity_gain"],
                             differentiator_hz=values["actuator.differentiator_hz"],
                             pressure_gain=values["actuator.pressure_gain"])
    return Rig(name="nceer-tendon", frame=shear_frame(STORIES_START, UNCONTROLLED_DAMPING),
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
