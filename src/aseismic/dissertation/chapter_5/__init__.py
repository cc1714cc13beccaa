"""Seed chapter 5, the active tendon experiment: its procedure on the NCEER rig (:mod:`.experiment`),
the seed's printed tables (:mod:`.seed`) and Tables 5.2–5.5 (:mod:`.tables`)."""

from aseismic.dissertation.registry import register

for _name, _what in (("5.2", "rms responses to broadband excitation"),
                     ("5.3", "peak responses to El Centro at 1/4 intensity, 2x speed"),
                     ("5.4", "peak responses to Taft at 1/2 intensity, 2x speed (--taft FILE)"),
                     ("5.5", "damping ratios of the controlled structure")):
    register(f"table-{_name}", f"Active tendon experiment on the virtual laboratory: {_what} (seed ch. 5)",
             "chapter_5.tables", kind="experiment", table=_name, takes_taft=_name == "5.4")
register("chapter-5", "Active tendon experiment: Tables 5.2-5.5 from one run (seed ch. 5)", "chapter_5.tables",
         kind="experiment", takes_taft=True)
