"""Seed chapters 7 and 8, the MR damper and semi-active control: the prescribed-motion tests of
section 7.4 (:mod:`.damper_tests`), Fig. 7.3 (:mod:`.figure_7_3`) and Table 8.1 (:mod:`.table_8_1`)."""

from aseismic.dissertation.registry import register

register("figure-7.3", "MR damper loops at 0/0.75/1.5/2.25 V, generalized model of Table 7.2 (seed ch. 7)",
         "chapter_7_8.figure_7_3", kind="figure")
register("table-8.1", "Peak responses to El Centro: passive, clipped-optimal, ideal active (seed ch. 8)",
         "chapter_7_8.table_8_1", kind="simulation", takes_record=True)
