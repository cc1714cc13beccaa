"""The fidelity dashboard of ``aseismic reproduce all``: every seed number we reproduce, ours, the
difference and whether it is within its stated tolerance, read back from the targets' finished run
directories; an ``index.html`` that links each target's page, and the same as JSON.
"""

from __future__ import annotations

import json
import os
from html import escape
from pathlib import Path

from aseismic.atomic import write_text
from aseismic.report import fidelity
from aseismic.report.html import (
    PAGE,
    STATUS_CLASS,
    counts_html,
    difference_text,
    legend,
    number,
    page,
    read_run,
    tolerance_text,
)

INDEX = "index.html"
DASHBOARD_JSON = "fidelity.json"


def dashboard(runs: dict[str, Path], seconds: dict[str, float] | None = None) -> dict:
    """The dashboard of the finished runs ``runs`` (target → directory): counts over all and by
    target, each target's tables and files, and every cell where the seed or we have a number."""
    targets, found = [], []
    for target, directory in runs.items():
        directory = Path(directory)
        manifest = read_run(directory, target)
        files = manifest.get("files", [])
        tables = [json.loads((directory / name).read_text()) for name in files
                  if Path(name).name.startswith("table-") and name.endswith(".json")]
        cells = [cell for table in tables for cell in fidelity.cells(table, target)]
        found += cells
        targets.append({"target": target, "directory": str(directory), "tables": [t["table"] for t in tables],
                        "figures": sorted(name for name in files if name.endswith(".png")),
                        "page": PAGE if PAGE in files else None, "seconds": (seconds or {}).get(target),
                        "counts": fidelity.counts(cells)})
    return {"counts": fidelity.counts(found), "meaning": fidelity.MEANING, "targets": targets,
            "cells": [cell.to_json() for cell in found if cell.status != fidelity.BOTH_DASH]}


def write_index(out, runs: dict[str, Path], seconds: dict[str, float] | None = None,
                json_path=None, field: str = "--out") -> tuple[Path, dict]:
    """Write ``OUT/index.html`` and ``OUT/fidelity.json`` (and the JSON to ``json_path`` too);
    returns the index's path and the dashboard."""
    out = Path(out)
    board = dashboard(runs, seconds)
    text = json.dumps(board, indent=2)
    write_text(out / DASHBOARD_JSON, text, field)
    if json_path is not None:
        write_text(json_path, text, "--json")
    return write_text(out / INDEX, render_index(board, out), field), board


def render_index(board: dict, out: Path) -> str:
    body = ["<h1>aseismic: the seed reproduced</h1>",
            "<p class=\"meta\">Every number of the seed's tables that the package reproduces, ours beside it, and "
            "whether the difference is within the tolerance stated for it. Tolerances are percent of the seed's "
            "value, a reduction's in points (pts). The same data: <code>{DASHBOARD_JSON}</code>.</p>",
            counts_html(board["counts"]), legend(), "<h2 id=\"targets\">Targets</h2>", _targets_html(board, out),
            "<h2 id=\"numbers\">Every seed number</h2>", _cells_html(board["cells"])]
    return page("aseismic: fidelity dashboard", "\n".join(body))


def _targets_html(board: dict, out: Path) -> str:
    head = ("<tr><th>target</th><th>tables</th><th>figures</th><th>seed numbers</th><th>within</th>"
            "<th>outside</th><th>no stated tolerance</th><th>not reproduced</th><th>time (s)</th></tr>")
    rows = []
    for entry in board["targets"]:
        directory = Path(entry["directory"])
        link = _relative(directory / entry["page"] if entry["page"] else directory, out)
        counts = entry["counts"]
        cells = [f"<td><a href=\"{escape(link)}\">{escape(entry['target'])}</a></td>",
                 f"<td>{_table_links(entry, link) or '–'}</td>",
                 f"<td class=\"num\">{len(entry['figures'])}</td>",
                 *(f"<td class=\"num\">{counts[key]}</td>" for key in
                   ("seed numbers", fidelity.WITHIN, fidelity.OUTSIDE, fidelity.UNSTATED, fidelity.MISSING)),
                 f"<td class=\"num\">{_seconds(entry['seconds'])}</td>"]
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table class=\"targets\"><thead>{head}</thead><tbody>{''.join(rows)}</tbody></table>"


def _cells_html(cells: list[dict]) -> str:
    head = ("<tr><th>target</th><th>table</th><th>row</th><th>column</th><th>ours</th><th>seed</th>"
            "<th>difference</th><th>tolerance</th><th>within?</th><th>note</th></tr>")
    rows, table, noted = [], None, set()
    for cell in cells:
        if (cell["target"], cell["table"]) != table:
            table = cell["target"], cell["table"]
            rows.append(f"<tr class=\"section\"><th colspan=\"10\">{escape(cell['target'] or '')}: Table "
                        f"{escape(cell['table'])}</th></tr>")
        row = cell["row"] if not cell["section"] else f"{cell['row']} — {cell['section']}"
        shown = difference_text(cell["difference"], cell["ours"], cell["seed"], cell.get("points"))
        verdict = {fidelity.WITHIN: "yes", fidelity.OUTSIDE: "no"}.get(cell["status"], cell["status"])
        note = "" if cell["status"] in (fidelity.WITHIN, fidelity.OUTSIDE) else cell["note"] or ""
        key = (cell["target"], cell["table"], cell["section"], cell["row"])
        if note and key in noted:
            note = "(the row's note, above)"
        elif note:
            noted.add(key)
        rows.append(
            f"<tr data-status=\"{escape(cell['status'])}\"><td class=\"key\">{escape(cell['target'] or '')}</td>"
            f"<td class=\"key\">{escape(cell['table'])}</td><td>{escape(row)}</td>"
            f"<td class=\"key\">{escape(cell['column'])}</td>"
            f"<td class=\"num\">{number(cell['ours'])}</td><td class=\"num\">{number(cell['seed'])}</td>"
            f"<td class=\"num\">{escape(shown)}</td>"
            f"<td class=\"num\">{escape(tolerance_text(cell['tolerance'], cell.get('points')))}</td>"
            f"<td class=\"{STATUS_CLASS[cell['status']]}\">{escape(verdict)}</td>"
            f"<td><span class=\"note\">{escape(note)}</span></td></tr>")
    return f"<table class=\"fidelity\"><thead>{head}</thead><tbody>{''.join(rows)}</tbody></table>"


def _table_links(entry: dict, link: str) -> str:
    if not entry["page"]:
        return escape(", ".join(entry["tables"]))
    return ", ".join(f"<a href=\"{escape(link)}#table-{escape(name)}\">{escape(name)}</a>" for name in entry["tables"])


def _seconds(value: float | None) -> str:
    return "" if value is None else f"{value:.1f}"


def _relative(path: Path, start: Path) -> str:
    return Path(os.path.relpath(path.absolute(), start.absolute())).as_posix()
