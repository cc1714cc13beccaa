"""The dissertation's presets, registered by name into the toolkit's registries
(:mod:`aseismic.presets`): the damper models of chapters 7 and 9, the chapter 8 structure, the rigs
of chapters 4, 5, 6 and 9, and the start points of the damper fits.

:func:`register` is the package's ``aseismic.presets`` entry point, and importing
:mod:`aseismic.dissertation` calls it too. It imports nothing heavy: each preset is a
:class:`~aseismic.presets.LazyFactory` whose chapter module is imported on first use.
"""

from __future__ import annotations

import importlib

from aseismic.presets import DAMPER_MODELS, DAMPER_STARTS, RIGS, STRUCTURES, LazyFactory

__all__ = ["DAMPER_SOURCES", "DAMPER_START_CLASSES", "RIG_SOURCES", "damper", "register"]

_PACKAGE = "aseismic.dissertation"

DAMPER_SOURCES = {
    "bingham-1.5v": ("chapter_7_8.dampers", "seed section 7.3, Bingham fit at 1.5 V (Fig. 7.5)"),
    "gamota-filisko-1.5v": ("chapter_7_8.dampers", "seed section 7.3, Gamota-Filisko fit at 1.5 V (Fig. 7.7)"),
    "bouc-wen-1.5v": ("chapter_7_8.dampers", "seed section 7.3, Bouc-Wen fit at 1.5 V (Fig. 7.9)"),
    "modified-bouc-wen-1.5v": ("chapter_7_8.dampers",
                               "seed section 7.3, proposed (modified Bouc-Wen) fit at 1.5 V (Fig. 7.11)"),
    "table-7.2": ("chapter_7_8.dampers", "seed Table 7.2, generalized model"),
    "table-9.1": ("chapter_9.rig", "seed Table 9.1, generalized model updated in the test structure"),
}
"""The damper presets: the module whose ``DAMPERS`` holds each, and where in the seed it comes from."""

DAMPER_START_CLASSES = ("BinghamParameters", "GamotaFiliskoParameters", "BoucWenParameters",
                        "ModifiedBoucWenParameters", "GeneralizedParameters")
"""The model classes whose fits start from chapter 7's sets
(:func:`aseismic.dissertation.chapter_7_8.dampers.fit_start`)."""

RIG_SOURCES = {
    "notre-dame-bracing": ("chapter_4.rig:notre_dame_bracing",
                           "seed 4.1, the Notre Dame three-story frame with the active bracing"),
    "nceer-tendon": ("chapter_5.rig:nceer_tendon",
                     "seed 5.1, the NCEER 1:4 three-story building with active tendons, calibrated"),
    "notre-dame-amd": ("chapter_6.rig:notre_dame_amd",
                       "seed 6.1, the chapter 4 frame with the active mass driver on floor 3"),
    "notre-dame-damper": ("chapter_9.rig:notre_dame_damper",
                          "seed 9.1, the chapter 4 frame with the MR damper between the table and floor 1"),
}
"""The rig presets: the factory (under :mod:`aseismic.dissertation`) and the source of each."""


def damper(module: str, name: str):
    """The damper model ``name`` of ``module``'s ``DAMPERS`` (``module`` under :mod:`aseismic.dissertation`).

    Parameters
    ----------
    module : str
        E.g. ``"chapter_9.rig"``.
    name : str
        The preset's name.

    Returns
    -------
    DamperModel
        The parameter set.

    Examples
    --------
    >>> damper("chapter_9.rig", "table-9.1").eta  # 1/s
    190.0
    """
    return importlib.import_module(f"{_PACKAGE}.{module}").DAMPERS[name]


def register() -> None:
    """Register every dissertation preset (again: nothing changes).

    Examples
    --------
    >>> from aseismic.presets import RIGS
    >>> register()
    >>> RIGS.source("nceer-tendon")
    'seed 5.1, the NCEER 1:4 three-story building with active tendons, calibrated'
    """
    for name, (module, source) in DAMPER_SOURCES.items():
        DAMPER_MODELS.register(name, LazyFactory(f"{__name__}:damper", (module, name)), source)
    for name in DAMPER_START_CLASSES:
        DAMPER_STARTS.register(name, LazyFactory(f"{_PACKAGE}.chapter_7_8.dampers:fit_start", (name,)),
                               "seed section 7.3 and Table 7.2 (Gamota-Filisko with c0 = 50 N·s/cm)")
    STRUCTURES.register("three-story-mr-benchmark",
                        LazyFactory(f"{_PACKAGE}.chapter_7_8.structure:three_story_mr_benchmark"),
                        "seed eq. 8.5, the scaled three-story model of chapter 8")
    for name, (target, source) in RIG_SOURCES.items():
        RIGS.register(name, LazyFactory(f"{_PACKAGE}.{target}"), source)
