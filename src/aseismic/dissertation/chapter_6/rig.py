"""The chapter 6 rig: the chapter 4 frame with the active mass driver on floor 3 (seed 6.1), and
where each of its numbers comes from (``SOURCES``, tagged as :mod:`.chapter_4.rig`'s)."""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic.actuators import HydraulicActuator, MassDriver
from aseismic.actuators.hydraulic import MINERAL_OIL_BULK_MODULUS
from aseismic.dissertation.chapter_4.rig import (
    CHAPTER_4_TABLE,
    calibrated_table,
    notre_dame_frame,
    notre_dame_torsion,
    sensor,
)
from aseismic.lab.rig import FULL_SCALE_V, Rig, ShakeTable
from aseismic.units import INCH, LBF

__all__ = ["SOURCES", "notre_dame_amd"]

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
    sensors = {"xg_dd": sensor(10.0), "x_a": sensor(FULL_SCALE_V / actuator.position_feedback),
               **{f"a{i}": sensor(20.0) for i in (1, 2, 3)}, "a_m": sensor(100.0)}
    rig = Rig(name="notre-dame-amd", frame=notre_dame_frame(), torsion=notre_dame_torsion(), actuator=actuator,
              table=ShakeTable(mass=150.0, bandwidth_hz=25.0, damping=0.7), sensors=sensors,
              mass_driver=MassDriver(moving_mass=5.2, fixed_mass=5.0))
    return dataclasses.replace(rig, table=calibrated_table())


SOURCES = {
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
        "table": f"calibrated: {CHAPTER_4_TABLE}, not recalibrated",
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
}
