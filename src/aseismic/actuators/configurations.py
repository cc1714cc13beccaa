"""The seed's three actuator configurations as mechanisms (section 3.3), rebuilt from their
equations of motion (the printed matrices of eqs. 3.26, 3.36 and 3.46 lost signs and terms).

* Active bracing (eq. 3.23): the actuator, on a rigid brace from the ground, pushes floor 1; its
  stroke is x1. Under a higher floor i the brace stands on floor i − 1 and the stroke is the drift
  ``di = xi − x(i−1)``.
* Active tendon (eqs. 3.33–3.34): the actuator moves a frame of mass m0 that pulls the first floor
  through tendons at angle θ; the tendon stretch is ``xp + x1 cos θ``; the stroke is ``xp``.
* Active mass driver (eqs. 3.43–3.44): the actuator pushes the moving mass against the floor it
  rides on; the stroke is ``xp = x2 − x1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic._validate import finite_number, non_negative, positive
from aseismic.actuators.mechanism import Mechanism
from aseismic.errors import InputError
from aseismic.structures import ShearBuilding


def active_bracing(building: ShearBuilding, floor: int = 1) -> Mechanism:
    """A shear building with the actuator braced under ``floor``: to the ground under floor 1
    (eq. 3.23), else to floor ``floor − 1``, which it pushes back; a higher floor's stroke is the
    extra output ``d<floor>`` (the drift), its rate ``d<floor>_dot``."""
    if not isinstance(building, ShearBuilding):
        raise InputError(f"must be a ShearBuilding, got {type(building).__name__}", field="building")
    coordinates = tuple(f"x{i}" for i in range(1, building.n + 1))
    force = -building.device_location(floor)  # +1 on the floor, −1 on the one below: also the drift
    if floor == 1:
        stroke, rate, outputs = "x1", "v1", {}
    else:
        stroke, rate = f"d{floor}", f"d{floor}_dot"
        outputs = {stroke: (force, np.zeros(building.n)), rate: (np.zeros(building.n), force)}
    return Mechanism(f"{building.name}-active-bracing", coordinates, building.mass, building.damping,
                     building.stiffness, force, stroke=stroke, stroke_rate=rate, outputs=outputs)


def building_alone(building: ShearBuilding) -> Mechanism:
    """The shear building with the bracing removed: nothing pushes it (its ``f`` input is unused)."""
    bracing = active_bracing(building)
    return Mechanism(building.name, bracing.coordinates, bracing.mass, bracing.damping, bracing.stiffness,
                     np.zeros(building.n), stroke="x1", stroke_rate="v1")


@dataclass(frozen=True)
class Tendon:
    """Single-story building with an active tendon system (seed Fig. 3.10), SI units.

    ``mass`` m, ``damping`` c, ``stiffness`` k of the building; ``angle`` θ (rad) of the tendons;
    ``tendon_stiffness`` k0 and ``tendon_damping`` c0 of all tendons together; ``frame_mass`` m0 of
    the frame and the actuator's rod and piston.
    """

    mass: float
    damping: float
    stiffness: float
    angle: float
    tendon_stiffness: float
    tendon_damping: float
    frame_mass: float

    def __post_init__(self):
        for name in ("mass", "stiffness", "tendon_stiffness", "frame_mass"):
            positive(getattr(self, name), name)
        for name in ("damping", "tendon_damping"):
            non_negative(getattr(self, name), name)
        if not 0.0 <= finite_number(self.angle, "angle") < np.pi / 2:
            raise InputError(f"must be in [0, π/2) rad, got {self.angle:g}", field="angle")

    def _pull(self) -> np.ndarray:
        return np.array([1.0, np.cos(self.angle)])  # tendon stretch per (xp, x1)

    def mechanism(self) -> Mechanism:
        """Coordinates (xp, x1): frame/piston and building (eqs. 3.33–3.34); extra output ``f0``, the
        tendon force k0·stretch + c0·stretch rate (Fig. 3.12)."""
        pull = self._pull()
        ground = np.diag([0.0, 1.0])
        return Mechanism(
            "active-tendon", ("xp", "x1"), np.diag([self.frame_mass, self.mass]),
            self.tendon_damping * np.outer(pull, pull) + self.damping * ground,
            self.tendon_stiffness * np.outer(pull, pull) + self.stiffness * ground,
            force=[1.0, 0.0], stroke="xp", stroke_rate="vp",
            outputs={"f0": (self.tendon_stiffness * pull, self.tendon_damping * pull)},
        )

    def grounded(self) -> Mechanism:
        """The building with the tendons fixed to the ground (the seed's uncontrolled case)."""
        cos2 = np.cos(self.angle) ** 2
        return Mechanism("tendon-grounded", ("x1",), [[self.mass]],
                         [[self.damping + self.tendon_damping * cos2]],
                         [[self.stiffness + self.tendon_stiffness * cos2]],
                         force=[0.0], stroke="x1", stroke_rate="v1")


@dataclass(frozen=True)
class MassDriver:
    """Single-story building with an active mass driver (seed Fig. 3.13), SI units.

    ``mass`` M, ``damping`` c1, ``stiffness`` k1 of the building; ``driver_mass`` m,
    ``driver_damping`` c2, ``driver_stiffness`` k2 of the moving mass's suspension.
    """

    mass: float
    damping: float
    stiffness: float
    driver_mass: float
    driver_damping: float
    driver_stiffness: float

    def __post_init__(self):
        for name in ("mass", "stiffness", "driver_mass"):
            positive(getattr(self, name), name)
        for name in ("damping", "driver_damping", "driver_stiffness"):
            non_negative(getattr(self, name), name)

    def mechanism(self) -> Mechanism:
        """Coordinates (x1, x2): building and moving mass (eqs. 3.43–3.44); extra outputs the stroke
        ``xp = x2 − x1`` and its rate ``vp``."""
        stroke = np.array([-1.0, 1.0])
        spring = np.outer(stroke, stroke)
        floor = np.diag([1.0, 0.0])
        return Mechanism(
            "active-mass-driver", ("x1", "x2"), np.diag([self.mass, self.driver_mass]),
            self.damping * floor + self.driver_damping * spring,
            self.stiffness * floor + self.driver_stiffness * spring,
            force=stroke, stroke="xp", stroke_rate="vp",
            outputs={"xp": (stroke, np.zeros(2)), "vp": (np.zeros(2), stroke)},
        )

    def building_alone(self) -> Mechanism:
        """The building with the mass driver removed (the seed's uncontrolled case)."""
        return Mechanism("mass-driver-removed", ("x1",), [[self.mass]], [[self.damping]], [[self.stiffness]],
                         force=[0.0], stroke="x1", stroke_rate="v1")
