"""The seed's actuator, tendon and mass driver of chapter 3 (its Examples 2 and 3), converted to SI.

The actuator is the one identified on the Notre Dame test structure (eqs. 3.21–3.22):
``k_q G_h = 25/(0.015 s + 1)`` V/V, i.e. 12,500 lb/V of force per volt of valve input (so the force
ring reads 500 lb/V), γ = 2.5 and A/k_q = 0.15 in the sensors' volts. Two things the seed leaves
open are chosen here:

* the displacement sensor's gain, 1 V/in: A/k_q = 0.15 V·s/in then gives the velocity feedback
  A²/k_c = 1875 lb·s/in, and unity position feedback gives the actuator a stiffness of
  γ·12,500 lb/in. With it the tendon example's actuator pole pair sits at 90 Hz, where the seed's
  Fig. 3.11 puts it, and its zeroed-control row of Table 3.4 follows to four digits;
* the piston area and the fluid's bulk modulus, which only apportion the identified ratios among
  k_q, k_c and V (any choice gives the same model): a 3.81 cm (1.5 in) bore, the lab's actuator of
  chapters 6 and 7, and β = 1.38 GPa (200,000 psi, mineral oil). Then V ≈ 160 cm³.

The tendon and mass-driver examples use the seed's English-unit values; its SI values for k, k0
(tendon) and c1, k1 (AMD) are misprinted (see ../shared/seed/README.md).
"""

from __future__ import annotations

import math

from aseismic.actuators.configurations import MassDriver, Tendons
from aseismic.actuators.hydraulic import MINERAL_OIL_BULK_MODULUS, HydraulicActuator
from aseismic.lab.rig import LAB_PISTON_AREA
from aseismic.structures import ShearBuilding
from aseismic.units import INCH, LBF

__all__ = ["seed_actuator", "seed_mass_driver", "seed_mass_driver_building", "seed_tendon_building", "seed_tendons"]

LB_S2_PER_IN = LBF / INCH  # kg per lb·s²/in
LB_PER_IN = LBF / INCH  # N/m per lb/in
LB_S_PER_IN = LBF / INCH  # N·s/m per lb·s/in

FORCE_GAIN = 12_500 * LBF  # N/V, eq. 3.22
TIME_CONSTANT = 0.015  # s, eq. 3.21
AREA_OVER_FLOW_GAIN = 0.15  # s, in the sensors' volts
SERVO_GAIN = 2.5  # γ
DISPLACEMENT_SENSOR = 1.0 / INCH  # V/m: 1 V/in (chosen, see above)
PISTON_AREA = LAB_PISTON_AREA  # m², 3.81 cm bore (chosen)
BULK_MODULUS = MINERAL_OIL_BULK_MODULUS  # Pa (chosen)
_EXAMPLE_3_MASS = 1.4 * LB_S2_PER_IN  # kg: M of Example 3


def seed_actuator() -> HydraulicActuator:
    """The identified actuator under unity-gain position feedback (eqs. 3.21–3.22, 3.25)."""
    return HydraulicActuator.from_identified(
        force_gain=FORCE_GAIN, time_constant=TIME_CONSTANT, area_over_flow_gain=AREA_OVER_FLOW_GAIN,
        displacement_gain=DISPLACEMENT_SENSOR, gain=SERVO_GAIN, area=PISTON_AREA, bulk_modulus=BULK_MODULUS)


def seed_tendon_building() -> ShearBuilding:
    """Example 2's building: the Chung et al. (1988) single-story structure (m, c, k)."""
    return ShearBuilding(mass=[[16.69 * LB_S2_PER_IN]], damping=[[9.025 * LB_S_PER_IN]],
                         stiffness=[[7934 * LB_PER_IN]], name="tendon-building")


def seed_tendons() -> Tendons:
    """Example 2's tendons: four at 36° (k0 = 8496 lb/in together, c0 = 0) and their frame."""
    return Tendons(stiffness=8496 * LB_PER_IN, angle=math.radians(36.0), frame_mass=0.417 * LB_S2_PER_IN)


def seed_mass_driver_building() -> ShearBuilding:
    """Example 3's building: the 7 Hz single-story test structure (M, c1, k1; the driver's fixed
    parts counted in M)."""
    return ShearBuilding(mass=[[_EXAMPLE_3_MASS]], damping=[[1.75 * LB_S_PER_IN]], stiffness=[[2850 * LB_PER_IN]],
                         name="mass-driver-building")


def seed_mass_driver() -> MassDriver:
    """Example 3's driver: a 2 % moving mass on a suspension tuned to the building, c2 = 0."""
    return MassDriver(moving_mass=0.02 * _EXAMPLE_3_MASS, stiffness=57 * LB_PER_IN)
