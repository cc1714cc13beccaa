"""MR damper models (Bingham, Gamota–Filisko, Bouc–Wen, modified Bouc–Wen, the generalized model) and
the elastic–plastic spring of a bilinear story: parameter sets, presets by name, prescribed-motion runs.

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
from aseismic.devices.presets import DAMPER_MODELS, preset

__all__ = [
    "DAMPER_MODELS",
    "MODEL_CLASSES",
    "BilinearParameters",
    "BinghamParameters",
    "BoucWenParameters",
    "DamperModel",
    "GamotaFiliskoParameters",
    "GeneralizedParameters",
    "ModifiedBoucWenParameters",
    "Motion",
    "PrescribedResult",
    "preset",
    "simulate_prescribed",
    "sinusoid",
    "stable_step",
]
