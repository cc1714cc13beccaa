"""Structures: shear buildings, linear structures from any model's matrices, hysteretic stories, and
structures by name (:data:`STRUCTURES`)."""

from aseismic.structures.hysteretic import BilinearStory, BoucWenStory, hysteretic_energy
from aseismic.structures.linear import LinearStructure, RayleighDamping, ground_influence
from aseismic.structures.presets import STRUCTURES
from aseismic.structures.shear_building import GROUND_INPUT, ShearBuilding, story_stiffness

__all__ = ["GROUND_INPUT", "STRUCTURES", "BilinearStory", "BoucWenStory", "LinearStructure", "RayleighDamping",
           "ShearBuilding", "ground_influence", "hysteretic_energy", "story_stiffness"]
