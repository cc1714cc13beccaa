"""The dissertation (``../shared/seed/``) on the toolkit: one sub-package per chapter, each with its
presets, the numbers it prints, its experiment and its studies, every study registered by name for
``aseismic reproduce`` (:mod:`aseismic.dissertation.registry`).

Importing the package registers the studies and imports none of them: a study's module is loaded
when it is run. It also registers the dissertation's presets (:mod:`aseismic.dissertation.presets`,
the package's ``aseismic.presets`` entry point, which an installed package registers without it).
"""

from aseismic.dissertation import (
    chapter_2,
    chapter_3,
    chapter_4,
    chapter_5,
    chapter_6,
    chapter_7_8,
    chapter_9,
    presets,
)

presets.register()

__all__ = ["chapter_2", "chapter_3", "chapter_4", "chapter_5", "chapter_6", "chapter_7_8", "chapter_9", "presets"]
