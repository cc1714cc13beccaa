"""Seed chapter 6, the active mass driver experiment: its procedure on the laboratory's mass-driver
rig (:mod:`.experiment`) and Tables 6.2–6.3 (:mod:`.tables`)."""

from aseismic.dissertation.registry import register

register("table-6.2", "Active mass driver experiment on the virtual laboratory: rms responses to broadband "
         "excitation (seed ch. 6)", "chapter_6.tables", kind="experiment", table="6.2")
register("table-6.3", "Active mass driver experiment on the virtual laboratory: peak responses to El Centro "
         "at 5x speed (seed ch. 6)", "chapter_6.tables", kind="experiment", table="6.3")
register("chapter-6", "Active mass driver experiment: Tables 6.2-6.3 from one run (seed ch. 6)", "chapter_6.tables",
         kind="experiment")
