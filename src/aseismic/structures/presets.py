"""The seed's test structures."""

import numpy as np

from aseismic.structures.shear_building import ShearBuilding


def three_story_mr_benchmark() -> ShearBuilding:
    """The scaled three-story model of the seed's chapter 8 (eq. 8.5), SI units."""
    return ShearBuilding(
        mass=np.diag([98.3, 98.3, 98.3]),
        damping=np.array([[175.0, -50.0, 0.0], [-50.0, 100.0, -50.0], [0.0, -50.0, 50.0]]),
        stiffness=1e5 * np.array([[12.0, -6.84, 0.0], [-6.84, 13.7, -6.84], [0.0, -6.84, 6.84]]),
        name="three-story-mr-benchmark",
    )


PRESETS = {"three-story-mr-benchmark": three_story_mr_benchmark}
