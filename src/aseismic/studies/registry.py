"""The seed results ``aseismic reproduce`` knows, by name.

Entries name their study module and import it only when run, so listing the targets, ``--help``
and a mistyped target answer without loading the numerical stack.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from aseismic.errors import InputError


@dataclass(frozen=True)
class Reproducible:
    name: str
    description: str
    module: str  # the study's module under aseismic.studies
    table: str | None = None  # one table of a study that computes several (chapter 3)
    takes_record: bool = False  # whether ``reproduce --record`` applies (Options(record=...))
    takes_taft: bool = False  # whether ``reproduce --taft`` applies (Options(taft=...))

    def study(self):
        return importlib.import_module(f"aseismic.studies.{self.module}")

    def options(self, **values):
        """The study's Options with ``values`` set."""
        return self.study().Options(**values)

    def run(self, options, progress=None):
        """The StudyResult of the study (of its one table, for a table entry)."""
        study = self.study()
        runner = study.table_runner(self.table) if self.table else study.run
        return runner(options, progress)


_CHAPTER_3_TABLES = {
    "3.2": "Active bracing, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.3": "Active bracing, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
    "3.4": "Active tendon, displacement weighting: rms responses of controllers 1A–3A, Figs. 3.11–3.12 (seed ch. 3)",
    "3.5": "Active tendon, acceleration weighting: rms responses of controllers 1B–3B, Figs. 3.11–3.12 (seed ch. 3)",
    "3.6": "Active mass driver, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.7": "Active mass driver, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
}

_ENTRIES = [
    Reproducible("figure-2.1", "Quantization of a sinusoid to ten levels; 8/12/16-bit dynamic range (seed ch. 2)",
                 "figure_2_1"),
    Reproducible("figure-2.2", "Aliasing: 1 Hz and 9 Hz sampled at 10 Hz (seed ch. 2)", "figure_2_2"),
    Reproducible("figure-2.3", "Spectral leakage of a 2 Hz sinusoid, raw and Hanning window (seed ch. 2)",
                 "figure_2_3"),
    Reproducible("figure-7.3", "MR damper loops at 0/0.75/1.5/2.25 V, generalized model of Table 7.2 (seed ch. 7)",
                 "figure_7_3"),
    Reproducible("table-4.1", "Active bracing experiment on the virtual laboratory: rms responses to broadband "
                 "excitation (seed ch. 4)", "table_4_1"),
    *(Reproducible(f"table-{name}", f"Active tendon experiment on the virtual laboratory: {what} (seed ch. 5)",
                   "chapter_5", table=name, takes_taft=name == "5.4")
      for name, what in (("5.2", "rms responses to broadband excitation"),
                         ("5.3", "peak responses to El Centro at 1/4 intensity, 2x speed"),
                         ("5.4", "peak responses to Taft at 1/2 intensity, 2x speed (--taft FILE)"),
                         ("5.5", "damping ratios of the controlled structure"))),
    Reproducible("chapter-5", "Active tendon experiment: Tables 5.2-5.5 from one run (seed ch. 5)", "chapter_5",
                 takes_taft=True),
    Reproducible("table-6.2", "Active mass driver experiment on the virtual laboratory: rms responses to broadband "
                 "excitation (seed ch. 6)", "chapter_6", table="6.2"),
    Reproducible("table-6.3", "Active mass driver experiment on the virtual laboratory: peak responses to El Centro "
                 "at 5x speed (seed ch. 6)", "chapter_6", table="6.3"),
    Reproducible("chapter-6", "Active mass driver experiment: Tables 6.2-6.3 from one run (seed ch. 6)", "chapter_6"),
    Reproducible("table-9.1", "MR damper experiment on the virtual laboratory: the generalized model identified in "
                 "place, beside Table 9.1 (seed ch. 9)", "table_9_1"),
    *(Reproducible(f"table-{name}", f"MR damper experiment on the virtual laboratory: {description} (seed ch. 9)",
                   "chapter_9", table=name) for name, description in (
        ("9.3", "peak responses to 120% El Centro at 5x speed"),
        ("9.4", "peak responses to 80% El Centro at 5x speed"),
        ("9.5", "rms responses to 0.20 g rms broadband 0-20 Hz"),
        ("9.6", "rms responses to 0.13 g rms broadband 0-20 Hz"),
        ("9.7", "rms responses to 0.06 g rms broadband 0-20 Hz"))),
    Reproducible("chapter-9", "MR damper experiment: Tables 9.3-9.7 from one run (seed ch. 9)", "chapter_9"),
    Reproducible("table-8.1", "Peak responses to El Centro: passive, clipped-optimal, ideal active (seed ch. 8)",
                 "table_8_1", takes_record=True),
    *(Reproducible(f"table-{name}", description, "chapter_3", table=name)
      for name, description in _CHAPTER_3_TABLES.items()),
    Reproducible("chapter-3", "Control-structure interaction: Tables 3.2-3.7 and Figs. 3.11-3.12 (seed ch. 3)",
                 "chapter_3"),
]

REPRODUCIBLE = {entry.name: entry for entry in _ENTRIES}
ALL = "all"  # ``reproduce all``: every target once (see everything)


def everything() -> list[Reproducible]:
    """What ``reproduce all`` runs: every target once. A table entry (``table-3.4``) is left out when
    its study has a whole entry (``chapter-3``), which computes the same table with the rest."""
    whole = {entry.module for entry in _ENTRIES if entry.table is None}
    return [entry for entry in _ENTRIES if entry.table is None or entry.module not in whole]


def reproducible(name: str) -> Reproducible:
    if name not in REPRODUCIBLE:
        raise InputError(f"unknown target {name!r}; `aseismic reproduce --list` lists {sorted(REPRODUCIBLE)}",
                         field="target")
    return REPRODUCIBLE[name]
