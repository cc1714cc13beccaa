"""The seed's rigs, every parameter with where it comes from.

``SOURCE`` tags: *printed* (the seed's value, with its line), *computed* (arithmetic from printed
numbers), *assumed* (not in the seed: a stated choice) and *calibrated* (not in the seed: set by
:mod:`aseismic.lab.calibrate` to one printed number, which the preset's value is only the start of).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg

from aseismic.devices.presets import preset as damper_preset
from aseismic.errors import InputError
from aseismic.lab.damper_rig import CurrentDriver, DamperRig
from aseismic.lab.experiment import DesignSpec, ExperimentSpec
from aseismic.lab.rig import BracingActuator, Frame, Rig, Sensor, ShakeTable, TorsionalMode
from aseismic.units import CM, LBF

__all__ = ["PRESETS", "SOURCES", "notre_dame_damper", "preset"]

# The chapter 8 model of the same building (eq. 8.5): only its mode shapes are used here.
_CHAPTER_8_STIFFNESS = np.array([[12.0, -6.84, 0.0], [-6.84, 13.7, -6.84], [0.0, -6.84, 6.84]]) * 1e5
_CHAPTER_8_MASS = 98.3


def _chapter_8_shapes() -> tuple[tuple[float, ...], ...]:
    _, shapes = scipy.linalg.eigh(_CHAPTER_8_STIFFNESS, _CHAPTER_8_MASS * np.eye(3))
    return tuple(tuple(float(v) for v in row) for row in shapes)


def notre_dame_bracing() -> Rig:
    """The chapter 4 rig: the Notre Dame three-story frame with the active bracing (seed 4.1)."""
    floor = 227.0 / 3.0
    sensors = {
        "xg_dd": Sensor(span=10.0, noise=10.0 * 10 ** (-75 / 20)),
        "x_p": Sensor(span=0.5 * CM, noise=0.5 * CM * 10 ** (-75 / 20)),
        **{f"a{i}": Sensor(span=20.0, noise=20.0 * 10 ** (-75 / 20)) for i in (1, 2, 3)},
        "f": Sensor(span=2000.0, noise=2000.0 * 10 ** (-75 / 20)),
    }
    return Rig(
        name="notre-dame-bracing",
        frame=Frame(masses=(floor,) * 3, frequencies_hz=(5.7, 17.3, 28.3), damping=(0.0033, 0.0023, 0.0030),
                    shapes=_chapter_8_shapes()),
        torsion=TorsionalMode(frequency_hz=47.8, damping=0.003, participation=1.5, sensor_shape=(0.03, 0.06, 0.1)),
        actuator=BracingActuator(force_gain=12500.0 * LBF, position_gain=2.5, time_constant=0.015,
                                 velocity_ratio=0.15, sensor_gain=7.0, valve_bandwidth_hz=200.0),
        table=ShakeTable(mass=150.0, bandwidth_hz=25.0, damping=0.7),
        sensors=sensors,
    )


def notre_dame_damper() -> DamperRig:
    """The chapter 9 rig: the same frame, its bare modes as chapter 9 identified them, the bracing
    removed and the prototype MR damper between the table and floor 1 (seed 9.1)."""
    bracing = notre_dame_bracing()
    frame = dataclasses.replace(bracing.frame, frequencies_hz=(5.88, 17.5, 28.3))
    sensors = {
        "xg_dd": bracing.sensors["xg_dd"],
        **{f"a{i}": bracing.sensors[f"a{i}"] for i in (1, 2, 3)},
        "x_d": Sensor(span=1.0 * CM, noise=1.0 * CM * 10 ** (-75 / 20)),
        "f": Sensor(span=3000.0, noise=3000.0 * 10 ** (-75 / 20)),
    }
    rig = dataclasses.replace(bracing, name="notre-dame-damper", frame=frame, sensors=sensors)
    driver = CurrentDriver(resistance=4.0, inductance=0.040, loop_gain=4.0, max_current=1.0)
    return DamperRig("notre-dame-damper", rig, damper_preset("table-9.1"), driver, v_max=2.25)


SOURCES = {
    "notre-dame-bracing": {
        "frame.masses": "printed: 227 kg in total, evenly distributed (L1142)",
        "frame.frequencies_hz": "printed: 5.7, 17.3, 28.3 Hz, structure alone (L1142)",
        "frame.damping": "printed: 0.33, 0.23, 0.30 % (L1142)",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion.frequency_hz": "printed: the fourth peak, 47.8 Hz, not moved by the actuator (L1168, L1269)",
        "torsion.damping": "assumed: 0.3 %, like the lateral modes",
        "torsion.participation": "assumed: 1.5 kg^½ (an effective mass of 2.25 kg, 1 % of the floors')",
        "torsion.sensor_shape": "assumed: the accelerometers' offsets from the centerline",
        "actuator.force_gain": f"printed: k_q A/k_c = 12500 lb/V (eq. 3.22, L824) = {12500 * LBF:.0f} N/V",
        "actuator.position_gain": "printed: γ = 2.5 (L809)",
        "actuator.time_constant": "printed: V/(2βk_c) = 0.015 s (eq. 3.21)",
        "actuator.velocity_ratio": "printed: A/k_q = 0.15 (L820), in sensor volts",
        "actuator.sensor_gain": ("calibrated: the third attached peak of ẍg → ẍa1 at 41.5 Hz, the oil-column "
                                 "mode (L1168)"),
        "actuator.valve_bandwidth_hz": ("assumed: the servo valve's spool, first order at 200 Hz (the seed's "
                                        "first-order fit below 40 Hz holds the valve)"),
        "table.mass": "assumed: 150 kg, the 48 × 48 in aluminium slip table with the actuator rod (L1138)",
        "table.damping": "assumed: 0.7 of critical, the bare table's displacement loop",
        "table.bandwidth_hz": "calibrated: the uncontrolled rms ẍa3 of Table 4.1, 232.0 cm/s²",
        "sensors": "assumed: spans so the tests use a fair part of full scale; noise 75 dB below span (L297)",
    },
    "notre-dame-damper": {
        "frame.masses": "printed: the chapter 4 frame, 227 kg in total (L1142; the same building, L2527)",
        "frame.frequencies_hz": "printed: 5.88, 17.5, 28.3 Hz, damper disconnected (L2554)",
        "frame.damping": "assumed: chapter 4's 0.33, 0.23, 0.30 % (L1142); chapter 9 prints none",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion": "assumed: chapter 4's torsional mode (47.8 Hz, L1168), the same frame",
        "table": ("assumed: chapter 4's table preset (150 kg, 25 Hz, 0.7), not calibrated here (the calibration "
                  "to Table 9.5 belongs to the controlled tests)"),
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
        "sensors.x_d": "assumed: an LVDT spanning ±1 cm (the damper's stroke is ±2.5 cm, L2025); noise 75 dB below",
        "sensors.f": "assumed: a force ring spanning ±3000 N (the damper's capacity, L2025); noise 75 dB below",
        "sensors": "assumed: the accelerometers and the table's accelerometer of chapter 4",
    },
}

PRESETS = {"notre-dame-bracing": notre_dame_bracing}


def preset(name: str) -> Rig:
    """The rig preset ``name`` (see :data:`PRESETS`)."""
    if name not in PRESETS:
        raise InputError(f"unknown rig preset {name!r}; presets: {sorted(PRESETS)}", field="rig.preset")
    return PRESETS[name]()



def chapter_4_experiment():
    """The chapter 4 experiment on :func:`notre_dame_bracing` (seed 4.2–4.4, Table 4.1): the attached
    oil-column peak at 41.5 Hz and the uncontrolled rms ẍa3 of 232.0 cm/s² calibrate the rig; one
    design with equal weights on ẍa1–ẍa3, measurements x_p, ẍa1–ẍa3 and f, its authority calibrated
    to the controlled rms force of 167 N."""
    design = DesignSpec("Controlled", weights={"a1": 1.0, "a2": 1.0, "a3": 1.0}, force_rms=167.0)
    return ExperimentSpec(rig=notre_dame_bracing(), designs=(design,), sensor_gain=(41.5, 3),
                          table=("a3", 232.0 * CM))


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
        component = getattr(rig, part, None) if part in ("frame", "torsion", "actuator", "table") else None
        if component is None or key not in {f.name for f in dataclasses.fields(component)}:
            known = sorted(k for k in SOURCES.get(rig.name, {}) if "." in k)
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


def _with_sensor(rig: Rig, key: str, value, field: str) -> Rig:
    channel, _, attribute = key.partition(".")
    if channel not in rig.sensors or attribute not in ("span", "noise"):
        raise InputError(f"must be sensors.<channel>.span or .noise, channels {sorted(rig.sensors)}", field=field)
    try:
        sensor = dataclasses.replace(rig.sensors[channel], **{attribute: value})
    except InputError as exc:
        raise exc.with_field(field) from None
    return dataclasses.replace(rig, sensors={**rig.sensors, channel: sensor})
