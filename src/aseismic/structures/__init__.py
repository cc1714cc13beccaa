"""Structures: shear buildings and the seed's test structures."""

from aseismic.structures.presets import PRESETS, three_story_mr_benchmark
from aseismic.structures.shear_building import GROUND_INPUT, ShearBuilding

__all__ = ["GROUND_INPUT", "PRESETS", "ShearBuilding", "three_story_mr_benchmark"]
