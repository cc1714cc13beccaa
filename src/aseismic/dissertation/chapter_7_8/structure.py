"""The scaled three-story model of chapter 8 (eq. 8.5), registered as the structure preset
``three-story-mr-benchmark`` (:mod:`aseismic.dissertation.presets`)."""

import numpy as np

from aseismic.structures.shear_building import ShearBuilding

__all__ = ["three_story_mr_benchmark"]


def three_story_mr_benchmark() -> ShearBuilding:
    """The scaled three-story model of the seed's chapter 8 (eq. 8.5), SI units.

    Returns
    -------
    ShearBuilding
        98.3 kg floors, the printed damping (N·s/m) and stiffness (N/m) matrices.

    Examples
    --------
    >>> round(float(three_story_mr_benchmark().natural_frequencies_hz()[0]), 2)
    5.46
    """
    return ShearBuilding(
        mass=np.diag([98.3, 98.3, 98.3]),
        damping=np.array([[175.0, -50.0, 0.0], [-50.0, 100.0, -50.0], [0.0, -50.0, 50.0]]),
        stiffness=1e5 * np.array([[12.0, -6.84, 0.0], [-6.84, 13.7, -6.84], [0.0, -6.84, 6.84]]),
        name="three-story-mr-benchmark",
    )
