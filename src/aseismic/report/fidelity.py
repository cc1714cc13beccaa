"""How each computed value of a reproduced table compares with the seed's, against its stated tolerance.

Works on the JSON layout of :meth:`aseismic.results.Table.to_json` (what ``table-*.json``
holds), so a finished run's directory is enough: the HTML page and the fidelity dashboard of
``reproduce all`` read it back from there.

>>> table = {"table": "9.9", "columns": ["x (cm)", "f (N)"], "rows": [
...     {"section": None, "label": "A", "values": [1.04, None], "seed": [1.0, 2.0],
...      "tolerance_percent": [3.0, 3.0], "note": None}]}
>>> [(c.column, c.status) for c in cells(table)]
[('x (cm)', 'outside'), ('f (N)', 'not reproduced')]
"""

from __future__ import annotations

from collections import Counter
from dataclasses import asdict, dataclass

WITHIN, OUTSIDE, UNSTATED, MISSING, REFERENCE_DASH, BOTH_DASH = (
    "within", "outside", "no stated tolerance", "not reproduced", "seed dash", "both dashes")
# What each status means, for a legend.
MEANING = {
    WITHIN: "within the stated tolerance of the seed's value",
    OUTSIDE: "outside the stated tolerance",
    UNSTATED: "no acceptance stated: a documented deviation or seed misprint (see the note)",
    MISSING: "the seed prints a value, we compute none (an unstable or unreached design)",
    REFERENCE_DASH: "the seed prints a dash, we compute a value",
    BOTH_DASH: "a dash in both",
}
REFERENCE_NUMBER_STATUSES = (WITHIN, OUTSIDE, UNSTATED, MISSING)  # the statuses of a cell where the seed has a number


@dataclass(frozen=True)
class Cell:
    """One value beside the seed's: ``difference`` in percent of the seed's value, ``tolerance`` in
    percent of it or ``points`` in points (a reduction's), whichever is stated."""

    target: str | None
    table: str
    section: str | None
    row: str
    column: str
    ours: float | None
    seed: float | None
    difference: float | None
    tolerance: float | None
    status: str
    note: str | None
    points: float | None = None

    def to_json(self) -> dict:
        return asdict(self)


def status(ours: float | None, seed: float | None, tolerance: float | None, points: float | None = None) -> str:
    """The comparison of one value: within (|ours − seed| ≤ tolerance/100 · |seed|, or ≤ ``points``
    for a tolerance in points), outside, no stated tolerance, not reproduced, or a dash of the seed's."""
    if seed is None:
        return BOTH_DASH if ours is None else REFERENCE_DASH
    if ours is None:
        return MISSING
    if points is not None:
        return WITHIN if abs(ours - seed) <= points else OUTSIDE
    if tolerance is None:
        return UNSTATED
    return WITHIN if abs(ours - seed) <= tolerance / 100.0 * abs(seed) else OUTSIDE


def difference(ours: float | None, seed: float | None) -> float | None:
    """``ours`` minus ``seed``, in percent of ``seed``; None where either is a dash or the seed is 0."""
    if ours is None or seed is None or seed == 0:
        return None
    return 100.0 * (ours - seed) / seed


def cells(table: dict, target: str | None = None) -> list[Cell]:
    """Every cell of a table's JSON (``table-*.json``), row by row."""
    return [cell for row in table["rows"] for cell in row_cells(table, row, target)]


def row_cells(table: dict, row: dict, target: str | None = None) -> list[Cell]:
    """The cells of one row of a table's JSON, column by column."""
    tolerances = row.get("tolerance_percent") or [None] * len(row["values"])
    points = row.get("tolerance_points") or [None] * len(row["values"])
    return [Cell(target, table["table"], row.get("section"), row["label"], column, ours, seed,
                 difference(ours, seed), tolerance, status(ours, seed, tolerance, point), row.get("note"), point)
            for column, ours, seed, tolerance, point in zip(table["columns"], row["values"], row["seed"], tolerances,
                                                             points)]


def counts(found: list[Cell]) -> dict[str, int]:
    """How many cells of each status, and ``seed numbers``: the cells where the seed prints a number."""
    tally = Counter(cell.status for cell in found)
    return {"seed numbers": sum(tally[s] for s in REFERENCE_NUMBER_STATUSES),
            **{name: tally[name] for name in MEANING}}
