"""The three examples of seed section 3.3: structure, actuator configuration, measurements, the
weights of the type A (displacement) and type B (acceleration) controllers, the excitation and the
two force levels at which the seed compares its controllers.

The active-bracing example needs the three-story model of Chung et al. (1989), which the seed does
not print. It is replaced by a stand-in: a shear building with three equal floor masses of
2924/3 kg (the total mass of the same 1:4 model in its braced configuration, Example 2) whose
story stiffnesses and modal damping ratios are fitted so that its uncontrolled rms responses equal
Table 3.2's uncontrolled row. That row does not depend on the mass scale (a relative response
depends on M⁻¹K and M⁻¹C only), so the masses are a choice; they matter for the zeroed and
controlled rows, which the fit leaves free (and which come out below the seed's; see
docs/chapter-3.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import least_squares

from aseismic.actuators import Mechanism, active_bracing, building_alone
from aseismic.design import rms_response
from aseismic.dissertation.chapter_3.actuators import (
    seed_mass_driver,
    seed_mass_driver_building,
    seed_tendon_building,
    seed_tendons,
)
from aseismic.dissertation.chapter_3.seed import BRACING_NOMINAL, SPECTRAL_DENSITY, UNCONTROLLED
from aseismic.errors import DesignError
from aseismic.structures import GROUND_INPUT, ShearBuilding, story_stiffness
from aseismic.units import CM, CM_PER_S2

STAND_IN_FLOOR_MASS = 2924.0 / 3  # kg
FLOOR_CHANNELS = ["x1", "x2", "x3", "a1", "a2", "a3"]


@dataclass(frozen=True)
class Example:
    """One example. ``channels`` are the table's columns (plant output names, "f" last); ``weights``
    maps the controller type ("A", "B") to its regulated outputs (equally weighted)."""

    name: str
    mechanism: Mechanism
    uncontrolled: Mechanism
    measurements: tuple[str, ...]
    weights: dict[str, dict[str, float]]
    spectral_density: float  # two-sided, m²/s³
    forces: tuple[float, float]  # the rms force of Case 1 and Case 2, N
    channels: tuple[str, ...]
    columns: tuple[str, ...]  # the seed's column heads, units of the tables (cm, cm/s², N)
    has_zeroed: bool = True


def modal_damping(mass: np.ndarray, stiffness: np.ndarray, ratios) -> np.ndarray:
    """The damping matrix with the given modal damping ratios: C = M Φ diag(2ζω) Φ' M (Φ'MΦ = I)."""
    omega_squared, shapes = eigh(stiffness, mass)
    damping = mass @ shapes @ np.diag(2 * np.asarray(ratios) * np.sqrt(omega_squared)) @ shapes.T @ mass
    return (damping + damping.T) / 2


def _stand_in(parameters: np.ndarray) -> ShearBuilding:
    mass = np.diag([STAND_IN_FLOOR_MASS] * 3)
    stiffness = story_stiffness(parameters[:3])
    return ShearBuilding(mass, modal_damping(mass, stiffness, parameters[3:]), stiffness, name="chung-1989-stand-in")


def _uncontrolled_row(building: ShearBuilding) -> np.ndarray:
    rms = rms_response(building_alone(building).state_space(), disturbance=GROUND_INPUT,
                       spectral_density=SPECTRAL_DENSITY["active-bracing"], outputs=FLOOR_CHANNELS)
    return np.array([rms[c] / (CM if c.startswith("x") else CM_PER_S2) for c in FLOOR_CHANNELS])


@cache
def chung_stand_in() -> ShearBuilding:
    """The stand-in for Chung et al.'s (1989) three-story model: story stiffnesses and modal damping
    ratios fitted (least squares in log) to Table 3.2's uncontrolled row; the fit is exact."""
    target = np.array(BRACING_NOMINAL[UNCONTROLLED][:6])
    start = np.log([1e6, 1e6, 1e6, 2e-3, 3e-4, 6e-4])
    fit = least_squares(lambda p: np.log(_uncontrolled_row(_stand_in(np.exp(p))) / target), start,
                        xtol=1e-12, ftol=1e-12)
    if not fit.success or np.abs(fit.fun).max() > 1e-6:
        raise DesignError(f"the stand-in does not fit Table 3.2's uncontrolled row ({fit.message})", field="fit")
    return _stand_in(np.exp(fit.x))


def bracing() -> Example:
    return Example("active-bracing", active_bracing(chung_stand_in()), building_alone(chung_stand_in()),
                   measurements=("x1", "a1", "a2", "a3", "f"),
                   weights={"A": {"x1": 1.0, "x2": 1.0, "x3": 1.0}, "B": {"a1": 1.0, "a2": 1.0, "a3": 1.0}},
                   spectral_density=SPECTRAL_DENSITY["active-bracing"], forces=(2687.0, 3802.0),
                   channels=("x1", "x2", "x3", "a1", "a2", "a3", "f"),
                   columns=("σx1 (cm)", "σx2 (cm)", "σx3 (cm)", "σẍa1 (cm/s²)", "σẍa2 (cm/s²)", "σẍa3 (cm/s²)",
                            "σf (N)"))


def tendon() -> Example:
    building, tendons = seed_tendon_building(), seed_tendons()
    return Example("active-tendon", tendons.mechanism(building), tendons.grounded(building), measurements=("xp", "a1"),
                   weights={"A": {"x1": 1.0}, "B": {"a1": 1.0}},
                   spectral_density=SPECTRAL_DENSITY["active-tendon"], forces=(575.4, 1829.0),
                   channels=("x1", "xp", "a1", "f"), columns=("σx (cm)", "σa (cm)", "σẍa (cm/s²)", "σf (N)"))


def mass_driver() -> Example:
    building = seed_mass_driver_building()
    return Example("active-mass-driver", seed_mass_driver().mechanism(building), building_alone(building),
                   measurements=("x1", "xp", "a1", "a2", "f"), weights={"A": {"x1": 1.0}, "B": {"a1": 1.0}},
                   spectral_density=SPECTRAL_DENSITY["active-mass-driver"], forces=(27.15, 46.84),
                   channels=("x1", "xp", "a1", "f"),
                   columns=("σx1 (cm)", "σx1−x2 (cm)", "σẍa1 (cm/s²)", "σf (N)"), has_zeroed=False)


EXAMPLES = {"active-bracing": bracing, "active-tendon": tendon, "active-mass-driver": mass_driver}
# Table → (example, controller type)
TABLE_EXAMPLES = {"3.2": ("active-bracing", "A"), "3.3": ("active-bracing", "B"), "3.4": ("active-tendon", "A"),
                  "3.5": ("active-tendon", "B"), "3.6": ("active-mass-driver", "A"),
                  "3.7": ("active-mass-driver", "B")}
