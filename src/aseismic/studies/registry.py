"""The seed results ``aseismic reproduce`` knows, by name."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from aseismic.errors import InputError
from aseismic.studies import figure_7_3, table_8_1


@dataclass(frozen=True)
class Reproducible:
    name: str
    description: str
    run: Callable  # run(options, progress) -> StudyResult
    options: type  # the study's Options dataclass; takes ``record`` for --record


REPRODUCIBLE = {
    "figure-7.3": Reproducible("figure-7.3", "MR damper loops at 0/0.75/1.5/2.25 V, generalized model of Table 7.2 "
                               "(seed ch. 7)", figure_7_3.run, figure_7_3.Options),
    "table-8.1": Reproducible("table-8.1", "Peak responses to El Centro: passive, clipped-optimal, ideal active "
                              "(seed ch. 8)", table_8_1.run, table_8_1.Options),
}


def reproducible(name: str) -> Reproducible:
    if name not in REPRODUCIBLE:
        raise InputError(f"unknown target {name!r}; `aseismic reproduce --list` lists {sorted(REPRODUCIBLE)}",
                         field="target")
    return REPRODUCIBLE[name]
