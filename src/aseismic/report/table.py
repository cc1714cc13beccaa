"""Tables beside the seed's values: Markdown, CSV and the JSON of ``reproduce --json``."""

from __future__ import annotations

import csv
import io
import json

from aseismic.results import Table


def percent_difference(value: float | None, seed: float | None) -> float | None:
    if value is None or seed is None or seed == 0:
        return None
    return 100.0 * (value - seed) / seed


def to_json_text(table: Table) -> str:
    return json.dumps(table.to_json(), indent=2)


def has_reference(table: Table) -> bool:
    """Whether any row has a reference (printed) value to compare with."""
    return any(value is not None for row in table.rows for value in row.seed)


def to_markdown(table: Table, digits: int = 3, tolerances: bool = False) -> str:
    """Each cell as ``computed (seed, ±%)``; with ``tolerances``, where the table has a seed value,
    two more columns: each row's stated tolerance (percent of the seed's value, ``_tolerance_text``)
    and its note. (The terminal prints the table without them, the written files have them.)"""
    extra = ["tolerance", "note"] if tolerances and has_reference(table) else []
    lines = [f"Table {table.name}: {table.title}", "",
             "| " + " | ".join(["response", *table.columns, *extra]) + " |",
             "|" + "---|" * (len(table.columns) + len(extra) + 1)]
    section = None
    for row in table.rows:
        if row.section and row.section != section:
            section = row.section
            lines.append(f"| **{section}** |" + " |" * (len(table.columns) + len(extra)))
        cells = [_cell(v, s, digits) for v, s in zip(row.values, row.seed)]
        if extra:
            cells += [_tolerance_text(row), " ".join((row.note or "").split()).replace("|", "\\|")]
        lines.append("| " + " | ".join([row.label, *cells]) + " |")
    return "\n".join(lines)


def _tolerance_text(row) -> str:
    """``±10%`` (or ``±10 pts``, in points) for a whole row, ``±10% / – / ±15%`` column by column
    where they differ; ``–`` where none is stated."""
    texts = [f"±{p:g} pts" if p is not None else "–" if t is None else f"±{t:g}%"
             for t, p in zip(row.tolerances(), row.points())]
    return texts[0] if len(set(texts)) == 1 else " / ".join(texts)


def to_csv(table: Table) -> str:
    """Values, then the seed's, then (where the table has a seed value) each column's stated
    tolerance in percent, in points where a row states one so, and the row's note."""
    extra = has_reference(table)
    points = extra and any(p is not None for row in table.rows for p in row.points())
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["section", "label", *table.columns, *(f"seed {c}" for c in table.columns),
                     *([f"tolerance % {c}" for c in table.columns] if extra else []),
                     *([f"tolerance pts {c}" for c in table.columns] if points else []), *(["note"] if extra else [])])
    for row in table.rows:
        tolerance = [*_blank(row.tolerances()), *(_blank(row.points()) if points else []), row.note or ""] \
            if extra else []
        writer.writerow([row.section or "", row.label, *_blank(row.values), *_blank(row.seed), *tolerance])
    return buffer.getvalue()


def _blank(values):
    return ["" if v is None else f"{v:.6g}" for v in values]


def _cell(value, seed, digits) -> str:
    if value is None:
        return "–" if seed is None else f"– (seed {seed:g})"
    text = f"{value:.{digits}g}"
    difference = percent_difference(value, seed)
    return text if difference is None else f"{text} ({seed:g}, {difference:+.0f}%)"


def summary_markdown(cases: dict) -> str:
    """Peaks by strategy (``summary.json``'s ``cases``) as a Markdown table, SI units."""
    strategies = list(cases)
    channels = list(dict.fromkeys(c for case in cases.values() for c in case["peaks"]))
    lines = ["| peak (SI) | " + " | ".join(strategies) + " |", "|" + "---|" * (len(strategies) + 1)]
    for channel in channels:
        cells = [f"{cases[s]['peaks'][channel]:.4g}" if channel in cases[s]["peaks"] else "–" for s in strategies]
        lines.append(f"| {channel} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
