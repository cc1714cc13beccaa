"""Structures: shear buildings and the seed's test structures."""

from aseismic.structures.presets import PRESETS, three_story_mr_benchmark
from aseismic.structures.shear_building import GROUND_INPUT, ShearBuilding, story_stiffness

__all__ = ["GROUND_INPUT", "PRESETS", "ShearBuilding", "story_stiffness", "three_story_mr_benchmark"]
