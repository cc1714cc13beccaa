"""MR damper models of the seed's chapter 7 and the elastic–plastic spring of a bilinear story:
parameter sets, presets, prescribed-motion runs.

The compiled kernels are in ``_kernels`` (used also by the closed-loop simulator).
"""

from aseismic.devices.models import (
    MODEL_CLASSES,
    BilinearParameters,
    BinghamParameters,
    BoucWenParameters,
    DamperModel,
    GamotaFiliskoParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
)
from aseismic.devices.prescribed import Motion, PrescribedResult, simulate_prescribed, sinusoid, stable_step
from aseismic.devices.presets import PRESET_SOURCES, PRESETS, preset

__all__ = [
    "MODEL_CLASSES",
    "BilinearParameters",
    "BinghamParameters",
    "BoucWenParameters",
    "DamperModel",
    "GamotaFiliskoParameters",
    "GeneralizedParameters",
    "ModifiedBoucWenParameters",
    "Motion",
    "PRESETS",
    "PRESET_SOURCES",
    "PrescribedResult",
    "preset",
    "simulate_prescribed",
    "sinusoid",
    "stable_step",
]
