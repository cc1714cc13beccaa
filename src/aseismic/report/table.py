"""Tables beside the seed's values: Markdown, CSV and the JSON of ``reproduce --json``."""

from __future__ import annotations

import csv
import io
import json

from aseismic.studies.result import Table


def percent_difference(value: float | None, seed: float | None) -> float | None:
    if value is None or seed is None or seed == 0:
        return None
    return 100.0 * (value - seed) / seed


def to_json_text(table: Table) -> str:
    return json.dumps(table.to_json(), indent=2)


def to_markdown(table: Table, digits: int = 3) -> str:
    """Each cell as ``computed (seed, ±%)``."""
    lines = [f"Table {table.name}: {table.title}", "",
             "| " + " | ".join(["response", *table.columns]) + " |",
             "|" + "---|" * (len(table.columns) + 1)]
    section = None
    for row in table.rows:
        if row.section and row.section != section:
            section = row.section
            lines.append(f"| **{section}** |" + " |" * len(table.columns))
        cells = [_cell(v, s, digits) for v, s in zip(row.values, row.seed)]
        lines.append("| " + " | ".join([row.label, *cells]) + " |")
    return "\n".join(lines)


def to_csv(table: Table) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["section", "label", *table.columns, *(f"seed {c}" for c in table.columns)])
    for row in table.rows:
        writer.writerow([row.section or "", row.label, *_blank(row.values), *_blank(row.seed)])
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
