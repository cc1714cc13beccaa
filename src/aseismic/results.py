"""What a study returns: tables, figure specifications, raw data and provenance.

Plain data only: ``report`` renders it (Markdown, CSV, JSON, PNG), the CLI prints it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Row:
    """One row: ``values`` computed, ``seed`` the seed's printed values (None for a dash).

    ``tolerance`` is the stated acceptance in percent of the seed's value (|ours − seed| ≤
    tolerance/100 · |seed|), one for the whole row or one per column; None where no acceptance is
    stated (a documented deviation, a seed misprint: ``note`` says which and why).
    ``tolerance_points`` is one in points, for a row of percentages (a reduction: |ours − seed| ≤
    points), the same way; a column has one or the other."""

    label: str
    values: list[float | None]
    seed: list[float | None]
    section: str | None = None
    tolerance: float | list[float | None] | None = None
    note: str | None = None
    tolerance_points: float | list[float | None] | None = None

    def tolerances(self) -> list[float | None]:
        """The stated tolerance of each column (percent), None where none is stated."""
        return self._per_column(self.tolerance)

    def points(self) -> list[float | None]:
        """The stated tolerance of each column in points, None where none is stated so."""
        return self._per_column(self.tolerance_points)

    def _per_column(self, stated) -> list[float | None]:
        if isinstance(stated, (list, tuple)):
            return list(stated)
        return [stated] * len(self.values)


@dataclass(frozen=True)
class Table:
    """A reproduced table: ``name`` is the seed's number (e.g. "8.1"), ``columns`` its column heads,
    each row's ``values`` computed and ``seed`` the seed's printed values, for comparison."""

    name: str
    title: str
    columns: list[str]
    rows: list[Row] = field(default_factory=list)

    def to_json(self) -> dict:
        """The ``reproduce --json`` layout."""
        return {
            "table": self.name,
            "title": self.title,
            "columns": list(self.columns),
            "rows": [{"section": r.section, "label": r.label, "values": list(r.values), "seed": list(r.seed),
                      "tolerance_percent": r.tolerances(), "tolerance_points": r.points(), "note": r.note}
                     for r in self.rows],
        }


@dataclass(frozen=True)
class Curve:
    label: str
    x: np.ndarray
    y: np.ndarray
    style: str = "-"


@dataclass(frozen=True)
class Panel:
    ylabel: str
    curves: list[Curve]
    xlabel: str = "time (s)"
    title: str | None = None
    xscale: str = "linear"  # or "log", as matplotlib's set_xscale
    yscale: str = "linear"


@dataclass(frozen=True)
class FigureSpec:
    """Panels stacked vertically; with ``share_x`` they share one x axis, limited to ``window``."""

    title: str
    panels: list[Panel]
    window: tuple[float, float] | None = None
    share_x: bool = True


@dataclass
class StudyResult:
    name: str
    tables: list[Table] = field(default_factory=list)
    figures: dict[str, FigureSpec] = field(default_factory=dict)
    data: dict = field(default_factory=dict)  # JSON-ready numbers (e.g. summaries)
    provenance: dict = field(default_factory=dict)
