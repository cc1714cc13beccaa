"""Seed chapter 9, the MR damper experiment: its identification plan (:mod:`.experiment`), Table 9.1
(:mod:`.table_9_1`) and Tables 9.3–9.7 (:mod:`.tables`)."""

from aseismic.dissertation.registry import register

register("table-9.1", "MR damper experiment on the virtual laboratory: the generalized model identified in "
         "place, beside Table 9.1 (seed ch. 9)", "chapter_9.table_9_1", kind="experiment")
for _name, _description in (("9.3", "peak responses to 120% El Centro at 5x speed"),
                            ("9.4", "peak responses to 80% El Centro at 5x speed"),
                            ("9.5", "rms responses to 0.20 g rms broadband 0-20 Hz"),
                            ("9.6", "rms responses to 0.13 g rms broadband 0-20 Hz"),
                            ("9.7", "rms responses to 0.06 g rms broadband 0-20 Hz")):
    register(f"table-{_name}", f"MR damper experiment on the virtual laboratory: {_description} (seed ch. 9)",
             "chapter_9.tables", kind="experiment", table=_name)
register("chapter-9", "MR damper experiment: Tables 9.3-9.7 from one run (seed ch. 9)", "chapter_9.tables",
         kind="experiment")
