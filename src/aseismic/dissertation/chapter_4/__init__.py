"""Seed chapter 4, the active bracing experiment: its procedure on the laboratory's bracing rig
(:mod:`.experiment`) and Table 4.1 (:mod:`.table_4_1`)."""

from aseismic.dissertation.registry import register

register("table-4.1", "Active bracing experiment on the virtual laboratory: rms responses to broadband "
         "excitation (seed ch. 4)", "chapter_4.table_4_1", kind="experiment")
