"""Structures: shear buildings, linear structures from any model's matrices, and the seed's test structures."""

from aseismic.structures.hysteretic import BilinearStory, BoucWenStory, hysteretic_energy
from aseismic.structures.linear import LinearStructure, RayleighDamping, ground_influence
from aseismic.structures.presets import PRESETS, three_story_mr_benchmark
from aseismic.structures.shear_building import GROUND_INPUT, ShearBuilding, story_stiffness

__all__ = ["GROUND_INPUT", "PRESETS", "BilinearStory", "BoucWenStory", "LinearStructure", "RayleighDamping",
           "ShearBuilding", "ground_influence", "hysteretic_energy", "story_stiffness", "three_story_mr_benchmark"]
