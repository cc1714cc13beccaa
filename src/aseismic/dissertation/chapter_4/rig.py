"""The chapter 4 rig: the Notre Dame three-story frame with the active bracing (seed 4.1), its
calibration, and what the other rigs on the same frame share with it (chapters 6 and 9).

``SOURCES`` tags: *printed* (the seed's value, with its line), *computed* (arithmetic from printed
numbers), *assumed* (not in the seed: a stated choice) and *calibrated* (not in the seed: set by
:mod:`aseismic.lab.calibrate` to one printed number, which the preset's value is only the start of).
"""

from __future__ import annotations

import functools

import scipy.linalg

from aseismic.actuators import HydraulicActuator
from aseismic.actuators.hydraulic import MINERAL_OIL_BULK_MODULUS
from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.lab.experiment import DesignSpec, ExperimentSpec, calibrate_rig
from aseismic.lab.rig import LAB_PISTON_AREA, Frame, Rig, Sensor, ShakeTable, TorsionalMode
from aseismic.units import CM, LBF

__all__ = ["APPORTIONED_AREA", "APPORTIONED_BULK_MODULUS", "CHAPTER_4_TABLE", "SOURCES", "TORSION_PARTICIPATION",
           "bracing_experiment", "calibrated_table", "notre_dame_bracing", "notre_dame_frame", "notre_dame_torsion",
           "sensor"]


def _model_shapes() -> tuple[tuple[float, ...], ...]:
    """The mode shapes of the chapter 8 model of the same building (eq. 8.5)."""
    model = three_story_mr_benchmark()
    _, shapes = scipy.linalg.eigh(model.stiffness, model.mass)
    return tuple(tuple(float(v) for v in row) for row in shapes)


def sensor(span: float) -> Sensor:
    """A channel spanning ±``span`` (SI) with its noise floor 75 dB below (L297)."""
    return Sensor(span=span, noise=span * 10 ** (-75 / 20))


def notre_dame_frame() -> Frame:
    """The frame alone (L1142): 227 kg in three floors, its modes, the eq. 8.5 model's shapes."""
    return Frame(masses=(227.0 / 3.0,) * 3, frequencies_hz=(5.7, 17.3, 28.3), damping=(0.0033, 0.0023, 0.0030),
                 shapes=_model_shapes())


def notre_dame_torsion() -> TorsionalMode:
    """The frame's torsional mode (47.8 Hz, L1168), its participation calibrated to chapter 6's controller A
    (``SOURCES["notre-dame-bracing"]["torsion.participation"]``)."""
    return TorsionalMode(frequency_hz=47.8, damping=0.003, participation=0.17, sensor_shape=(0.03, 0.06, 0.1))


def notre_dame_bracing() -> Rig:
    """The chapter 4 rig: the Notre Dame three-story frame with the active bracing (seed 4.1)."""
    sensors = {"xg_dd": sensor(10.0), "x_p": sensor(0.5 * CM), **{f"a{i}": sensor(20.0) for i in (1, 2, 3)},
               "f": sensor(2000.0)}
    return Rig(
        name="notre-dame-bracing",
        frame=notre_dame_frame(),
        torsion=notre_dame_torsion(),
        actuator=HydraulicActuator.from_identified(force_gain=12500.0 * LBF, time_constant=0.015,
                                                   area_over_flow_gain=0.15, displacement_gain=7.0, gain=2.5,
                                                   area=LAB_PISTON_AREA, bulk_modulus=MINERAL_OIL_BULK_MODULUS,
                                                   valve_bandwidth_hz=200.0),
        table=ShakeTable(mass=150.0, bandwidth_hz=25.0, damping=0.7),
        sensors=sensors,
    )


@functools.cache
def calibrated_table() -> ShakeTable:
    """The table as the bracing rig's calibration leaves it (computed once: a frozen value, ~1 s to find)."""
    calibrated, _ = calibrate_rig(bracing_experiment())
    return calibrated.table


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
    return ExperimentSpec(rig=notre_dame_bracing(), designs=designs, sensor_gain=(41.5, 3), table=("a3", 232.0 * CM),
                          board=SEED_BOARD)


TORSION_PARTICIPATION = (
    "calibrated: 0.17 kg^½ (an effective mass of 0.029 kg), the largest participation at which chapter 6's "
    "controller A reaches its printed rms command, 0.057 V (Table 6.2), within the −5 dB rule above 35 Hz: both "
    "controllers were implemented (L1857), so both met the rule. The seed bounds the mode twice, and the tighter "
    "bound is taken: the controlled totals of ẍa3, 90.4 cm/s² (Table 4.1) and 13.2 in/s² (Table 6.2, A), which the "
    "mode no controller moves (L1269, L1897) cannot exceed, allow up to about 1.5 kg^½; A's rule, 0.17 (issue 21, "
    "finding 5: at the 0.3 kg^½ held before, the rule capped A at 0.036 V)")

CHAPTER_4_TABLE = ("as notre-dame-bracing, the same table, its bandwidth set by Table 4.1's uncontrolled rms ẍa3, "
                   "232.0 cm/s²")
_APPORTION = "(A and β only apportion the identified ratios among k_q, k_c and V)"
APPORTIONED_AREA = f"assumed: chapter 3's 3.81 cm (1.5 in) bore {_APPORTION}"
APPORTIONED_BULK_MODULUS = f"assumed: 1.38 GPa, mineral oil {_APPORTION}"

SOURCES = {
    "notre-dame-bracing": {
        "frame.masses": "printed: 227 kg in total, evenly distributed (L1142)",
        "frame.frequencies_hz": "printed: 5.7, 17.3, 28.3 Hz, structure alone (L1142)",
        "frame.damping": "printed: 0.33, 0.23, 0.30 % (L1142)",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion.frequency_hz": "printed: the fourth peak, 47.8 Hz, not moved by the actuator (L1168, L1269)",
        "torsion.damping": "assumed: 0.3 %, like the lateral modes",
        "torsion.participation": TORSION_PARTICIPATION,
        "torsion.sensor_shape": "assumed: the accelerometers' offsets from the centerline",
        "actuator.force_gain": f"printed: k_q A/k_c = 12500 lb/V (eq. 3.22, L824) = {12500 * LBF:.0f} N/V",
        "actuator.gain": "printed: γ = 2.5 (L809)",
        "actuator.time_constant": "printed: V/(2βk_c) = 0.015 s (eq. 3.21)",
        "actuator.area": APPORTIONED_AREA,
        "actuator.bulk_modulus": APPORTIONED_BULK_MODULUS,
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
}
