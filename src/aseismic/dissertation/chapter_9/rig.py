"""The chapter 9 rig: the chapter 4 frame, its bracing removed and the prototype MR damper between
the table and floor 1 (seed 9.1), the damper's in-place model of Table 9.1 as its truth, and where
each of its numbers comes from (``SOURCES``, tagged as :mod:`.chapter_4.rig`'s)."""

from __future__ import annotations

import dataclasses

from aseismic.devices.models import GeneralizedParameters
from aseismic.dissertation.chapter_4.rig import CHAPTER_4_TABLE, calibrated_table, notre_dame_bracing, sensor
from aseismic.dissertation.chapter_7_8.dampers import PER_S, PER_V
from aseismic.lab.damper_rig import CurrentDriver, DamperRig
from aseismic.units import CM, N_PER_CM, N_S_PER_CM, PER_CM2

__all__ = ["DAMPERS", "SOURCES", "TABLE_9_1", "notre_dame_damper"]

TABLE_9_1 = GeneralizedParameters(
    c0a=8.0 * N_S_PER_CM,
    c0b=6.0 * N_S_PER_CM * PER_V,
    k0=50 * N_PER_CM,
    c1a=290 * N_S_PER_CM,
    c1b=5.0 * N_S_PER_CM * PER_V,
    k1=12 * N_PER_CM,
    x0=14.3 * CM,
    alpha_a=100 * N_PER_CM,
    alpha_b=450 * N_PER_CM * PER_V,
    gamma=363 * PER_CM2,
    beta=363 * PER_CM2,
    A=301,
    n=2,
    eta=190 * PER_S,
)
"""Table 9.1 (L2616–2625): the generalized model updated for the damper in the test structure."""
DAMPERS = {"table-9.1": TABLE_9_1}
"""The chapter's damper presets by name."""


def notre_dame_damper() -> DamperRig:
    """The chapter 9 rig: the same frame, its bare modes as chapter 9 identified them, the bracing
    removed and the prototype MR damper between the table and floor 1 (seed 9.1)."""
    bracing = notre_dame_bracing()
    frame = dataclasses.replace(bracing.frame, frequencies_hz=(5.88, 17.5, 28.3))
    sensors = {"xg_dd": bracing.sensors["xg_dd"], **{f"a{i}": bracing.sensors[f"a{i}"] for i in (1, 2, 3)},
               "x_d": sensor(1.0 * CM), "f": sensor(3000.0)}
    sensors["x_p"] = sensors["x_d"]  # one LVDT: x_d = x_1, the stroke of the actuator in the damper's place
    rig = dataclasses.replace(bracing, name="notre-dame-damper", frame=frame, sensors=sensors,
                              table=calibrated_table())
    driver = CurrentDriver(resistance=4.0, inductance=0.040, loop_gain=4.0, max_current=1.0)
    return DamperRig("notre-dame-damper", rig, TABLE_9_1, driver, v_max=2.25)


SOURCES = {
    "notre-dame-damper": {
        "frame.masses": "printed: the chapter 4 frame, 227 kg in total (L1142; the same building, L2527)",
        "frame.frequencies_hz": "printed: 5.88, 17.5, 28.3 Hz, damper disconnected (L2554)",
        "frame.damping": "assumed: chapter 4's 0.33, 0.23, 0.30 % (L1142); chapter 9 prints none",
        "frame.shapes": "assumed: the mode shapes of the chapter 8 model of the same building (eq. 8.5)",
        "torsion": "assumed: chapter 4's torsional mode (47.8 Hz, L1168), the same frame",
        "table": (f"calibrated: {CHAPTER_4_TABLE}, not recalibrated: chapter 9's one calibration of the random "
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
