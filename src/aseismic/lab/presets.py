"""The seed's rigs, every parameter with where it comes from.

``SOURCE`` tags: *printed* (the seed's value, with its line), *computed* (arithmetic from printed
numbers), *assumed* (not in the seed: a stated choice) and *calibrated* (not in the seed: set by
:mod:`aseismic.lab.calibrate` to one printed number, which the preset's value is only the start of).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import scipy.linalg

from aseismic.actuators import HydraulicActuator, MassDriver
from aseismic.actuators.hydraulic import MINERAL_OIL_BULK_MODULUS
from aseismic.devices.presets import preset as damper_preset
from aseismic.errors import InputError
from aseismic.lab.damper_rig import CurrentDriver, DamperRig
from aseismic.lab.experiment import (
    DesignSpec,
    ExperimentSpec,
    calibrate_rig,
)
from aseismic.lab.nceer import FIXED as _TENDON_FIXED
from aseismic.lab.nceer import PINNED as _TENDON_PINNED
from aseismic.lab.nceer import nceer_tendon
from aseismic.lab.rig import FULL_SCALE_V, LAB_PISTON_AREA, Frame, Rig, Sensor, ShakeTable, TorsionalMode
from aseismic.units import CM, INCH, LBF

__all__ = ["PRESETS", "SOURCES", "bracing_experiment", "nceer_tendon", "notre_dame_amd", "notre_dame_bracing",
           "notre_dame_damper", "preset", "with_parameters"]

# The chapter 8 model of the same building (eq. 8.5): only its mode shapes are used here.
_MODEL_STIFFNESS = np.array([[12.0, -6.84, 0.0], [-6.84, 13.7, -6.84], [0.0, -6.84, 6.84]]) * 1e5
_MODEL_MASS = 98.3


def _model_shapes() -> tuple[tuple[float, ...], ...]:
    _, shapes = scipy.linalg.eigh(_MODEL_STIFFNESS, _MODEL_MASS * np.eye(3))
    return tuple(tuple(float(v) for v in row) for row in shapes)


def _sensor(span: float) -> Sensor:
    """A channel spanning ±``span`` (SI) with its noise floor 75 dB below (L297)."""
    return Sensor(span=span, noise=span * 10 ** (-75 / 20))


def _notre_dame_frame() -> Frame:
    return Frame(masses=(227.0 / 3.0,) * 3, frequencies_hz=(5.7, 17.3, 28.3), damping=(0.0033, 0.0023, 0.0030),
                 shapes=_model_shapes())


def _notre_dame_torsion() -> TorsionalMode:
    return TorsionalMode(frequency_hz=47.8, damping=0.003, participation=0.3, sensor_shape=(0.03, 0.06, 0.1))


def notre_dame_bracing() -> Rig:
    """The chapter 4 rig: the Notre Dame three-story frame with the active bracing (seed 4.1)."""
    sensors = {"xg_dd": _sensor(10.0), "x_p": _sensor(0.5 * CM), **{f"a{i}": _sensor(20.0) for i in (1, 2, 3)},
               "f": _sensor(2000.0)}
    return Rig(
        name="notre-dame-bracing",
        frame=_notre_dame_frame(),
        torsion=_notre_dame_torsion(),
        actuator=HydraulicActuator.from_identified(force_gain=12500.0 * LBF, time_constant=0.015,
                                                   area_over_flow_gain=0.15, displacement_gain=7.0, gain=2.5,
                                                   area=LAB_PISTON_AREA, bulk_modulus=MINERAL_OIL_BULK_MODULUS,
                                                   valve_bandwidth_hz=200.0),
        table=ShakeTable(mass=150.0, bandwidth_hz=25.0, damping=0.7),
        sensors=sensors,
    )


# The mass driver's cylinder (seed L1734–1736): 1.5 in bore; the rod and the oil are assumed.
_AMD_AREA = np.pi / 4 * (1.5**2 - 0.625**2) * INCH**2  # m², a double-ended 0.625 in rod
_AMD_BULK_MODULUS = MINERAL_OIL_BULK_MODULUS
_AMD_OIL_STIFFNESS = 4 * _AMD_BULK_MODULUS * _AMD_AREA**2 / (_AMD_AREA * 12 * INCH)  # 4βA²/V, V the 12 in stroke's oil
_AMD_FORCE_GAIN = _AMD_AREA * 3000 * LBF / INCH**2  # N/V: the blocked force at 3000 psi per volt of valve command
_AMD_STROKE_PER_VOLT = 0.0903 * INCH / 0.057  # m/V: Table 6.2, controller A's rms x_a per rms u
_AMD_LOOP_BANDWIDTH = 2 * np.pi * 45.0 / 2  # rad/s: the position loop's kinematic pole, half the valve's


def _amd_actuator() -> HydraulicActuator:
    """The mass driver's actuator: its position loop's static gain 1/α and kinematic pole
    γ/(A/k_q), the oil column C_a/τ = 4βA²/V."""
    gain = 2.5
    sensor_gain = 1.0 / _AMD_STROKE_PER_VOLT
    velocity_ratio = gain / _AMD_LOOP_BANDWIDTH
    velocity_feedback = _AMD_FORCE_GAIN * velocity_ratio * sensor_gain
    return HydraulicActuator.from_identified(
        force_gain=_AMD_FORCE_GAIN, time_constant=velocity_feedback / _AMD_OIL_STIFFNESS,
        area_over_flow_gain=velocity_ratio, displacement_gain=sensor_gain, gain=gain, area=_AMD_AREA,
        bulk_modulus=_AMD_BULK_MODULUS, valve_bandwidth_hz=45.0)


def notre_dame_amd() -> Rig:
    """The chapter 6 rig: the chapter 4 frame with the active mass driver on floor 3 (seed 6.1), on
    the same shake table, whose bandwidth is the chapter 4 calibration's."""
    actuator = _amd_actuator()
    sensors = {"xg_dd": _sensor(10.0), "x_a": _sensor(FULL_SCALE_V / actuator.position_feedback),
               **{f"a{i}": _sensor(20.0) for i in (1, 2, 3)}, "a_m": _sensor(100.0)}
    rig = Rig(name="notre-dame-amd", frame=_notre_dame_frame(), torsion=_notre_dame_torsion(), actuator=actuator,
              table=ShakeTable(mass=150.0, bandwidth_hz=25.0, damping=0.7), sensors=sensors,
              mass_driver=MassDriver(moving_mass=5.2, fixed_mass=5.0))
    return dataclasses.replace(rig, table=_calibrated_table())


@functools.cache
def _calibrated_table() -> ShakeTable:
    """The table as the bracing rig's calibration leaves it (computed once: a frozen value, ~1 s to find)."""
    calibrated, _ = calibrate_rig(bracing_experiment())
    return calibrated.table


def notre_dame_damper() -> DamperRig:
    """The chapter 9 rig: the same frame, its bare modes as chapter 9 identified them, the bracing
    removed and the prototype MR damper between the table and floor 1 (seed 9.1)."""
    bracing = notre_dame_bracing()
    frame = dataclasses.replace(bracing.frame, frequencies_hz=(5.88, 17.5, 28.3))
    sensors = {"xg_dd": bracing.sensors["xg_dd"], **{f"a{i}": bracing.sensors[f"a{i}"] for i in (1, 2, 3)},
               "x_d": _sensor(1.0 * CM), "f": _sensor(3000.0)}
    sensors["x_p"] = sensors["x_d"]  # one LVDT: x_d = x_1, the stroke of the actuator in the damper's place
    rig = dataclasses.replace(bracing, name="notre-dame-damper", frame=frame, sensors=sensors,
                              table=_calibrated_table())
    driver = CurrentDriver(resistance=4.0, inductance=0.040, loop_gain=4.0, max_current=1.0)
    return DamperRig("notre-dame-damper", rig, damper_preset("table-9.1"), driver, v_max=2.25)


_TORSION_PARTICIPATION = (
    "assumed: 0.3 kg^½ (an effective mass of 0.09 kg), bounded by the seed: the torsional mode, which no "
    "controller moves (L1269, L1897), must carry less of ẍa3 than the controlled totals, 90.4 cm/s² (Table 4.1) "
    "and 13.2 in/s² (Table 6.2, A); it carries 30 cm/s² and 9.9 in/s² of the uncontrolled ẍa3 (at 1.5 kg^½, 93 cm/s² "
    "and 28 in/s²)")

_CHAPTER_4_TABLE = ("as notre-dame-bracing, the same table, its bandwidth set by Table 4.1's uncontrolled rms ẍa3, "
                    "232.0 cm/s²")
_TENDON_SEARCH = (
    "held at the global search's value (lab.nceer.START), which the search set to the two light actuator pairs, "
    "−2.01 ± 39.22j and −3.03 ± 43.26j Hz (L1396); the least-squares fit of the others leaves it there "
    "(lab.nceer.FIXED)")

_APPORTION = "(A and β only apportion the identified ratios among k_q, k_c and V)"
_APPORTIONED_AREA = f"assumed: chapter 3's 3.81 cm (1.5 in) bore {_APPORTION}"
_APPORTIONED_BULK_MODULUS = f"assumed: 1.38 GPa, mineral oil {_APPORTION}"

SOURCES = {
    "notre-dame-bracing": {
        "frame.masses": "printed: 227 kg in total, evenly distributed (L1142)",
        "frame.frequencies_hz": "printed: 5.7, 17.3, 28.3 Hz, structure alone (L1142)",
        "frame.damping": "printed: 0.33, 0.23, 0.30 % (L1142)",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion.frequency_hz": "printed: the fourth peak, 47.8 Hz, not moved by the actuator (L1168, L1269)",
        "torsion.damping": "assumed: 0.3 %, like the lateral modes",
        "torsion.participation": _TORSION_PARTICIPATION,
        "torsion.sensor_shape": "assumed: the accelerometers' offsets from the centerline",
        "actuator.force_gain": f"printed: k_q A/k_c = 12500 lb/V (eq. 3.22, L824) = {12500 * LBF:.0f} N/V",
        "actuator.gain": "printed: γ = 2.5 (L809)",
        "actuator.time_constant": "printed: V/(2βk_c) = 0.015 s (eq. 3.21)",
        "actuator.area": _APPORTIONED_AREA,
        "actuator.bulk_modulus": _APPORTIONED_BULK_MODULUS,
        "actuator.area_over_flow_gain": "printed: A/k_q = 0.15 (L820), in sensor volts",
        "actuator.position_feedback": ("calibrated: the third attached peak of ẍg → ẍa1 at 41.5 Hz, the oil-column "
                                 "mode (L1168)"),
        "actuator.valve_bandwidth_hz": ("assumed: the servo valve's spool, first order at 200 Hz (the seed's "
                                        "first-order fit below 40 Hz holds the valve)"),
        "table.mass": "assumed: 150 kg, the 48 × 48 in aluminium slip table with the actuator rod (L1138)",
        "table.damping": "assumed: 0.7 of critical, the bare table's displacement loop",
        "table.bandwidth_hz": "calibrated: the uncontrolled rms ẍa3 of Table 4.1, 232.0 cm/s²",
        "sensors": "assumed: spans so the tests use a fair part of full scale; noise 75 dB below span (L297)",
    },
    "notre-dame-amd": {
        "frame": "as notre-dame-bracing: the chapter 4 frame (L1734)",
        "torsion": "as notre-dame-bracing",
        "mass_driver.moving_mass": "printed: 5.2 kg, piston, rod and steel disks (L1736)",
        "mass_driver.fixed_mass": ("assumed: 5 kg of cylinder, valve and mounts on floor 3; the printed 300 kg total "
                                   "(L1736) includes the frame's columns, so it does not fix the split"),
        "actuator.force_gain": ("assumed: the blocked force per volt of valve command, the 1.5 in bore with a 0.625 in "
                                f"rod at 3000 psi: {_AMD_FORCE_GAIN:.0f} N/V"),
        "actuator.gain": "assumed: γ = 2.5, chapter 3's servo setting (L809)",
        "actuator.time_constant": (f"computed: C_a/k_h with the oil column k_h = 4βA²/V = {_AMD_OIL_STIFFNESS:.3g} N/m "
                                   "(β = 1.38 GPa, V the 12 in stroke's oil)"),
        "actuator.area_over_flow_gain": ("assumed: the position loop's kinematic pole γ/(A/k_q) at 22.5 Hz, half the "
                                    "valve's band (a loop damped at 0.7 with the valve)"),
        "actuator.position_feedback": ("calibrated: 1/g_x to controller A's rms x_a per rms u of Table 6.2, "
                                       "0.0903 in / 0.057 V (the LVDT's conditioning is not printed); A's x_a is "
                                       "therefore not a prediction"),
        "actuator.valve_bandwidth_hz": "printed: the Dyval valve's operating range 0–45 Hz (L1736), first order",
        "actuator.area": "computed: the 1.5 in bore (L1734) less a 0.625 in rod (assumed), double-ended",
        "actuator.bulk_modulus": "assumed: 1.38 GPa, mineral oil",
        "table": f"calibrated: {_CHAPTER_4_TABLE}, not recalibrated",
        "sensors": ("assumed: as notre-dame-bracing; the mass driver's accelerometer spans ±100 m/s² (its peaks, "
                    "Table 6.3)"),
        "test.level": "calibrated: the uncontrolled rms ẍa3 of Table 6.2, 76.0 in/s² (the level is not printed)",
        "earthquake.amplitude": ("calibrated: the uncontrolled peak ẍa3 that Table 6.3's percentages imply, 274 in/s² "
                                 "(the record and its scaling are not printed; El Centro at 5× speed assumed)"),
        "design.ground_filter": ("assumed: Kanai–Tajimi with Kanai's firm ground, ω_g = 15.6 rad/s and ζ_g = 0.6, "
                                 "ω_g scaled by the 1:5 time scale (the seed's F, L1851, has no parameters)"),
        "design.rolloff": ("assumed: controller B's loop shaping, the command penalized 1 + 10² times more above 35 Hz "
                           "through a 2nd-order high-pass (the seed names the technique, not the filter, L1853)"),
        "design.authority": "calibrated: each controller's rms command of Table 6.2 (0.057 V, 0.055 V)",
    },
    "nceer-tendon": {
        "frame.masses": "printed: 6,250 lb distributed evenly among the three floors (L1329), 945 kg each",
        "frame.shapes": f"calibrated: {_TENDON_PINNED['frame.shapes']}",
        "frame.frequencies_hz": f"calibrated: {_TENDON_PINNED['frame.frequencies_hz']}",
        "frame.damping": f"calibrated: {_TENDON_PINNED['frame.damping']}",
        "frame": ("calibrated: the stiffness matrix (six entries) with the frequencies and the shapes (their targets "
                  "above), from a shear "
                  "building (Chung et al.'s model is one, Example 1, L894), which the poles alone fix but which puts "
                  "a stiff top story on this building; Table 3.2's Example 1 stand-in (2.10/5.93/8.01 Hz bare) does "
                  "not describe it"),
        "torsion": "assumed: none (participation 0; the seed reports no torsional mode for this building)",
        "tendons.stiffness": "printed: k_0 = 8496 lb/in, 4 × 2124 (Example 2, L981: the same tendons)",
        "tendons.angle": "printed: 36° (Example 2, L981)",
        "tendons.damping": "printed: c_0 = 0 (Example 2, L981)",
        "tendons.frame_mass": (f"calibrated: {_TENDON_PINNED['actuator']} (Example 2's 0.417 lb·s²/in, 73 kg, "
                               "gives no pair near 40 Hz with this stroke)"),
        "actuator.force_gain": ("assumed: chapter 3's 12,500 lb/V (eq. 3.22), the identified servo-hydraulic "
                                "actuator of the same kind; chapter 5 prints none"),
        "actuator.position_feedback": ("calibrated: 1/g_x to controller A's rms x_a per rms u_c of Table 5.2, "
                                       "0.008 in / 0.162 V (B–E: 0.048–0.050 in/V); A's x_a is therefore not a "
                                       "prediction"),
        "actuator.gain": f"calibrated: {_TENDON_PINNED['actuator']}",
        "actuator.force_feedback": f"calibrated: {_TENDON_PINNED['actuator']}",
        "actuator.valve_bandwidth_hz": f"calibrated: {_TENDON_PINNED['actuator']}",
        "actuator.differentiator_hz": "calibrated: the real pole at −140 Hz (L1396)",
        "actuator.time_constant": (f"calibrated: {_TENDON_FIXED['actuator.time_constant']} s, {_TENDON_SEARCH}"),
        "actuator.area": _APPORTIONED_AREA,
        "actuator.bulk_modulus": _APPORTIONED_BULK_MODULUS,
        "actuator.area_over_flow_gain": (f"calibrated: {_TENDON_FIXED['actuator.area_over_flow_gain']:.4g} s "
                                         f"(in the LVDT's volts), {_TENDON_SEARCH}"),
        "actuator.velocity_feedback": (f"calibrated: η = {_TENDON_FIXED['actuator.velocity_feedback']:.4g} V·s/m, "
                                       "held small so that the differentiator's pole is the seed's real pole at "
                                       "−140 Hz (L1396); larger, it couples the two actuator pairs into one "
                                       "frequency (see lab.nceer.FIXED)"),
        "actuator": ("calibrated: tendons.frame_mass, actuator.gain, .force_feedback and .valve_bandwidth_hz "
                     f"together to {_TENDON_PINNED['actuator']}; the two actuator pairs decay at nearly one rate "
                     "with one frame coordinate; the fit gives 40.1 and 42.3 Hz at −1.97 and −2.91 Hz (seed 39.22, "
                     "43.26; −2.01, −3.03)"),
        "table": ("assumed: the 12 × 12 ft NCEER simulator (L1327), 4500 kg, its displacement loop at 100 Hz, 0.7; "
                  "at 40 Hz controller E, which measures ẍg, destabilizes the loop through the table (the actuator "
                  "reacts on it) at 41 Hz, where the seed found all 21 designs stable (L1460)"),
        "sensors": ("assumed: accelerometers ±20 m/s², the tendons' force sum ±20 kN, the LVDT its loop's ±10 V; "
                    "noise 75 dB below span (L297)"),
        "drift": "printed: about a 1 % decrease of the first three frequencies before the control tests (L1460)",
    },
    "notre-dame-damper": {
        "frame.masses": "printed: the chapter 4 frame, 227 kg in total (L1142; the same building, L2527)",
        "frame.frequencies_hz": "printed: 5.88, 17.5, 28.3 Hz, damper disconnected (L2554)",
        "frame.damping": "assumed: chapter 4's 0.33, 0.23, 0.30 % (L1142); chapter 9 prints none",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion": "assumed: chapter 4's torsional mode (47.8 Hz, L1168), the same frame",
        "table": (f"calibrated: {_CHAPTER_4_TABLE}, not recalibrated: chapter 9's one calibration of the random "
                  "tests is the spectrum's exponent"),
        "actuator": "unused: the bracing is detached; kept for the structure's force-column test (seed 9.2.1)",
        "damper": "printed: Table 9.1, the generalized model updated in place (L2616–2625), as the rig's truth",
        "damper.x0": ("printed: 14.3 cm, and it acts: Table 9.1 fits it to in-place records that include the "
                      "measured force (L2603); chapter 8 removed it for its simulation only (L2432)"),
        "driver.resistance": "printed: 4 Ω (L2025)",
        "driver.inductance": "printed: 40 mH, L/R = 10 ms (L2025)",
        "driver.loop_gain": ("assumed: 4, a current loop making the coil's current a 2 ms lag (95 % in 6.0 ms): "
                             "the damper reaches rheological equilibrium in < 6.5 ms (L2025)"),
        "driver.max_current": "printed: 0–1 A for a 0–3 V command (L2025)",
        "v_max": "printed: 2.25 V, where the MR effect saturates (L2063, L2655)",
        "sensors.x_d": ("assumed: an LVDT spanning ±1 cm (the damper's stroke is ±2.5 cm, L2025), zeroed before each "
                        "test (the tables and the DSP read it about the rest); noise 75 dB below"),
        "sensors.x_p": "as sensors.x_d, the damper's LVDT (x_d = x_1): the stroke of the actuator standing in the "
                       "damper's place",
        "sensors.f": ("assumed: a piezoelectric force ring spanning ±3000 N (the damper's capacity, L2025), which "
                      "reads no static preload: the tables and the DSP read the force about its rest value (the "
                      "seed's passive-off peaks, 224 and 258 N, fit its rms forces, 85 and 112 N, only so); noise "
                      "75 dB below"),
        "sensors": "assumed: the accelerometers and the table's accelerometer of chapter 4",
        **{f"design.{name}.control_weight": (
            f"calibrated: clipped-optimal {name}'s weight r ({weighted}), to its peak force about the rest value at "
            f"120 % El Centro, {force} N (Table 9.3)") for name, weighted, force in (
                ("A", "x3, by ω1⁴", 696), ("B", "ẍa3", 668), ("C", "ẍa3", 769), ("D", "ẍa3", 754))},
        "alternative.damper": ("printed: Table 7.2 (L2258), the damper's section 7.4 model, run in Table 9.1's "
                               "place for the passive columns' printed alternative (chapter 9's tables)"),
        "random.spectrum_exponent": ("calibrated: the exponent p of the random tests' acceleration density f^p over "
                                     "0–20 Hz, to Table 9.5's uncontrolled rms x3, 0.467 cm at 0.20 g"),
    },
}

PRESETS = {"notre-dame-bracing": notre_dame_bracing, "notre-dame-amd": notre_dame_amd, "nceer-tendon": nceer_tendon}


def preset(name: str) -> Rig:
    """The rig preset ``name`` (see :data:`PRESETS`)."""
    if name not in PRESETS:
        raise InputError(f"unknown rig preset {name!r}; presets: {sorted(PRESETS)}", field="rig.preset")
    return PRESETS[name]()



def bracing_experiment(designs: tuple[DesignSpec, ...] = ()) -> ExperimentSpec:
    """An experiment on :func:`notre_dame_bracing` with the rig's calibration: the attached oil-column
    peak at 41.5 Hz (the third local maximum) sets the position sensor's gain, the uncontrolled rms
    ẍa3 of 232.0 cm/s² the shake table (seed 4.2–4.4).

    Parameters
    ----------
    designs : tuple of DesignSpec
        The controllers to design and test; none for the calibration alone.

    Returns
    -------
    ExperimentSpec
        The experiment, every other step at its default.

    Examples
    --------
    >>> bracing_experiment().sensor_gain
    (41.5, 3)
    """
    return ExperimentSpec(rig=notre_dame_bracing(), designs=designs, sensor_gain=(41.5, 3), table=("a3", 232.0 * CM))


def with_parameters(rig: Rig, parameters: dict) -> Rig:
    """``rig`` with ``parameters`` (dotted names as in :data:`SOURCES`, e.g. ``"table.mass"``, or
    ``"sensors.<channel>.span"``/``".noise"``) replaced; a vector parameter takes a list. Errors name
    ``rig.parameters.<name>``."""
    for name, value in parameters.items():
        field = f"rig.parameters.{name}"
        part, _, key = name.partition(".")
        if part == "sensors":
            rig = _with_sensor(rig, key, value, field)
            continue
        component = _component(rig, part)
        if component is None or key not in {f.name for f in dataclasses.fields(component)}:
            known = sorted(k for k in SOURCES.get(rig.name, {}) if _settable(rig, k))
            raise InputError(f"unknown rig parameter; known: {known}", field=field)
        current = getattr(component, key)
        if isinstance(current, tuple) != isinstance(value, list):
            raise InputError(f"must be {'a list' if isinstance(current, tuple) else 'a number'}, got {value!r}",
                             field=field)
        new = tuple(value) if isinstance(value, list) else value
        try:
            rig = dataclasses.replace(rig, **{part: dataclasses.replace(component, **{key: new})})
        except InputError as exc:
            raise exc.with_field(field) from None
    return rig


def _component(rig: Rig, part: str):
    """The rig's part ``part`` whose fields a parameter may set (None: not such a part)."""
    return getattr(rig, part, None) if part in ("frame", "torsion", "actuator", "table", "tendons") else None


def _settable(rig: Rig, name: str) -> bool:
    """Whether :func:`with_parameters` can set ``name``: a field of a part (a SOURCES entry such as
    the identified ``actuator.force_gain`` is a derived value, not a field)."""
    part, _, key = name.partition(".")
    component = _component(rig, part)
    return component is not None and key in {f.name for f in dataclasses.fields(component)}


def _with_sensor(rig: Rig, key: str, value, field: str) -> Rig:
    channel, _, attribute = key.partition(".")
    if channel not in rig.sensors or attribute not in ("span", "noise"):
        raise InputError(f"must be sensors.<channel>.span or .noise, channels {sorted(rig.sensors)}", field=field)
    try:
        sensor = dataclasses.replace(rig.sensors[channel], **{attribute: value})
    except InputError as exc:
        raise exc.with_field(field) from None
    return dataclasses.replace(rig, sensors={**rig.sensors, channel: sensor})
