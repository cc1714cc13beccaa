"""Structures by name: the registry :data:`~aseismic.presets.STRUCTURES`, filled by the packages that
register presets (:mod:`aseismic.presets`)."""

from aseismic.presets import STRUCTURES

__all__ = ["STRUCTURES"]
