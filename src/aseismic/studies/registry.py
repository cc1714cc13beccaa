"""The seed results ``aseismic reproduce`` knows, by name."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from aseismic.errors import InputError
from aseismic.studies import chapter_3, figure_2_1, figure_2_2, figure_2_3, figure_7_3, table_8_1


@dataclass(frozen=True)
class Reproducible:
    name: str
    description: str
    run: Callable  # run(options, progress) -> StudyResult
    options: type  # the study's Options dataclass
    takes_record: bool = False  # whether ``reproduce --record`` applies (Options(record=...))


_CHAPTER_3_TABLES = {
    "3.2": "Active bracing, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.3": "Active bracing, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
    "3.4": "Active tendon, displacement weighting: rms responses of controllers 1A–3A, Figs. 3.11–3.12 (seed ch. 3)",
    "3.5": "Active tendon, acceleration weighting: rms responses of controllers 1B–3B, Figs. 3.11–3.12 (seed ch. 3)",
    "3.6": "Active mass driver, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.7": "Active mass driver, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
}

REPRODUCIBLE = {
    "figure-2.1": Reproducible("figure-2.1", "Quantization of a sinusoid to ten levels; 8/12/16-bit dynamic range "
                               "(seed ch. 2)", figure_2_1.run, figure_2_1.Options),
    "figure-2.2": Reproducible("figure-2.2", "Aliasing: 1 Hz and 9 Hz sampled at 10 Hz (seed ch. 2)", figure_2_2.run,
                               figure_2_2.Options),
    "figure-2.3": Reproducible("figure-2.3", "Spectral leakage of a 2 Hz sinusoid, raw and Hanning window (seed ch. 2)",
                               figure_2_3.run, figure_2_3.Options),
    "figure-7.3": Reproducible("figure-7.3", "MR damper loops at 0/0.75/1.5/2.25 V, generalized model of Table 7.2 "
                               "(seed ch. 7)", figure_7_3.run, figure_7_3.Options),
    "table-8.1": Reproducible("table-8.1", "Peak responses to El Centro: passive, clipped-optimal, ideal active "
                              "(seed ch. 8)", table_8_1.run, table_8_1.Options, takes_record=True),
    **{f"table-{name}": Reproducible(f"table-{name}", description, chapter_3.table_runner(name), chapter_3.Options)
       for name, description in _CHAPTER_3_TABLES.items()},
    "chapter-3": Reproducible("chapter-3", "Control-structure interaction: Tables 3.2-3.7 and Figs. 3.11-3.12 "
                              "(seed ch. 3)", chapter_3.run, chapter_3.Options),
}


def reproducible(name: str) -> Reproducible:
    if name not in REPRODUCIBLE:
        raise InputError(f"unknown target {name!r}; `aseismic reproduce --list` lists {sorted(REPRODUCIBLE)}",
                         field="target")
    return REPRODUCIBLE[name]
