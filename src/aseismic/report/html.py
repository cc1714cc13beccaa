"""A finished run's directory as one self-contained HTML page (``report.html``).

:func:`write_html` reads what a run wrote (``manifest.json``, the tables' ``table-*.json``, data
JSON such as ``summary.json``, the PNG figures, ``provenance.json``) and writes a page that needs
nothing else: the figures are embedded as data URIs and a content security policy forbids loading
anything from outside. Every table shows ours beside the seed's value, the difference colored
against the stated tolerance (:mod:`aseismic.report.fidelity`). Any command can call it after its
run is in place; the page is written atomically and added to the run's manifest.
"""

from __future__ import annotations

import base64
import json
import math
from html import escape
from pathlib import Path

from aseismic.atomic import MANIFEST, write_text
from aseismic.errors import InputError
from aseismic.report import fidelity

PAGE = "report.html"
PROVENANCE = "provenance.json"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
DATA_ROWS = 400  # data values shown per file; the file itself has them all

STYLE = """
:root { --within: #d9f2dc; --outside: #f8d3d0; --unstated: #fcefc7; --missing: #f1d9f5; --dash: #eceff1;
        --ink: #1d2329; --muted: #5f6b76; --line: #d5dbe0; }
* { box-sizing: border-box; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: var(--ink);
       margin: 0; background: #fafbfc; }
main { max-width: 1180px; margin: 0 auto; padding: 24px 28px 60px; background: #fff; min-height: 100vh; }
h1 { font-size: 1.6em; margin: 0 0 4px; }
h2 { font-size: 1.25em; margin: 34px 0 10px; padding-bottom: 4px; border-bottom: 1px solid var(--line); }
h3 { font-size: 1.05em; margin: 22px 0 8px; }
p.meta, .muted { color: var(--muted); }
nav a, a { color: #1f5fa8; }
nav { margin: 10px 0 0; font-size: 0.95em; }
nav a { margin-right: 14px; }
table { border-collapse: collapse; margin: 8px 0 6px; font-size: 0.9em; }
th, td { border: 1px solid var(--line); padding: 4px 8px; vertical-align: top; }
th { background: #f3f5f7; text-align: left; font-weight: 600; }
td.key { white-space: nowrap; } table.fidelity .note { max-width: 420px; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.section th { background: #e9eef3; font-style: italic; }
td.within { background: var(--within); } td.outside { background: var(--outside); }
td.unstated { background: var(--unstated); } td.missing { background: var(--missing); }
td.dash { background: var(--dash); }
.cell .ours { font-weight: 600; } .cell .seed, .cell .diff { display: block; font-size: 0.85em; color: #39434c; }
.note { display: block; font-size: 0.82em; color: var(--muted); max-width: 340px; font-weight: normal; }
.legend span { display: inline-block; padding: 1px 8px; margin: 2px 6px 2px 0; border: 1px solid var(--line);
               font-size: 0.85em; }
.legend .within { background: var(--within); } .legend .outside { background: var(--outside); }
.legend .unstated { background: var(--unstated); } .legend .missing { background: var(--missing); }
.legend .dash { background: var(--dash); }
.counts { display: flex; flex-wrap: wrap; gap: 10px; margin: 12px 0; }
.counts div { border: 1px solid var(--line); padding: 8px 14px; min-width: 120px; }
.counts b { display: block; font-size: 1.5em; }
.counts .within { background: var(--within); } .counts .outside { background: var(--outside); }
.counts .unstated { background: var(--unstated); } .counts .missing { background: var(--missing); }
figure { margin: 14px 0 22px; } figure img { max-width: 100%; width: 860px; height: auto;
                                             border: 1px solid var(--line); }
figcaption { color: var(--muted); font-size: 0.9em; }
ul.warnings li { margin: 3px 0; } .warnings-none { color: var(--muted); }
details { margin: 6px 0; } summary { cursor: pointer; }
code { font-size: 0.92em; }
"""

STATUS_CLASS = {fidelity.WITHIN: "within", fidelity.OUTSIDE: "outside", fidelity.UNSTATED: "unstated",
                fidelity.MISSING: "missing", fidelity.REFERENCE_DASH: "dash", fidelity.BOTH_DASH: "dash"}


def page(title: str, body: str) -> str:
    """A whole HTML document; the content security policy keeps it from loading anything but its own
    inline style and data-URI images."""
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
            "style-src 'unsafe-inline'\">"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<link rel=\"icon\" href=\"data:,\"><title>{escape(title)}</title><style>{STYLE}</style></head>\n"
            f"<body><main>\n{body}\n</main></body></html>\n")


def number(value: float | None, digits: int = 4) -> str:
    if value is None:
        return "–"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return escape(str(value))
    return escape(f"{value:.{digits}g}") if math.isfinite(value) else escape(str(value))


def percent(value: float | None) -> str:
    return "" if value is None else f"{value:+.1f}%"


def difference_text(difference: float | None, ours: float | None, seed: float | None,
                    points: float | None = None) -> str:
    """The difference as its tolerance reads: in points where one is stated in points, else percent."""
    if points is not None and ours is not None and seed is not None:
        return f"{ours - seed:+.1f} pts"
    return percent(difference)


def tolerance_text(value: float | None, points: float | None = None) -> str:
    """``±10%`` (percent of the seed's value), ``±10 pts`` (points, a reduction's) or none stated."""
    if points is not None:
        return f"±{points:g} pts"
    return "none stated" if value is None else f"±{value:g}%"


def legend() -> str:
    shown = [fidelity.WITHIN, fidelity.OUTSIDE, fidelity.UNSTATED, fidelity.MISSING, fidelity.REFERENCE_DASH]
    spans = "".join(f"<span class=\"{STATUS_CLASS[s]}\" title=\"{escape(fidelity.MEANING[s])}\">{escape(s)}</span>"
                    for s in shown)
    return f"<p class=\"legend\">{spans}</p>"


def table_html(table: dict, anchor: str | None = None) -> str:
    """One reproduced table: each cell ours, the seed's value and the difference, colored by its status."""
    columns = table["columns"]
    has_seed = any(value is not None for row in table["rows"] for value in row["seed"])
    title = f"Table {table['table']}" + (f": {table['title']}" if table.get("title") else "")
    head = "".join(f"<th>{escape(c)}</th>" for c in ["response", *columns])
    lines = [f"<h3 id=\"{escape(anchor or 'table-' + table['table'])}\">{escape(title)}</h3>",
             f"<table class=\"reproduced\" data-table=\"{escape(table['table'])}\"><thead><tr>{head}</tr></thead>"
             "<tbody>"]
    section = None
    for row in table["rows"]:
        if row.get("section") and row["section"] != section:
            section = row["section"]
            lines.append(f"<tr class=\"section\"><th colspan=\"{len(columns) + 1}\">{escape(section)}</th></tr>")
        note = f"<span class=\"note\">{escape(row['note'])}</span>" if row.get("note") else ""
        rendered = "".join(_cell_html(cell) if has_seed else f"<td class=\"num\">{number(cell.ours)}</td>"
                           for cell in fidelity.row_cells(table, row))
        lines.append(f"<tr><th>{escape(row['label'])}{note}</th>{rendered}</tr>")
    lines.append("</tbody></table>")
    return "\n".join(lines)


def _cell_html(cell: fidelity.Cell) -> str:
    klass = STATUS_CLASS[cell.status]
    tip = f"{cell.status}; tolerance {tolerance_text(cell.tolerance, cell.points)}"
    if cell.seed is None:
        seed = "<span class=\"seed\">seed –</span>"
    else:
        seed = f"<span class=\"seed\">seed {number(cell.seed)}</span>"
    diff = ""
    if cell.difference is not None:
        stated = cell.tolerance is not None or cell.points is not None
        bound = f" ({tolerance_text(cell.tolerance, cell.points)})" if stated else ""
        shown = difference_text(cell.difference, cell.ours, cell.seed, cell.points)
        diff = f"<span class=\"diff\">{escape(shown + bound)}</span>"
    elif cell.status == fidelity.MISSING:
        diff = "<span class=\"diff\">not reproduced</span>"
    return (f"<td class=\"num cell {klass}\" data-status=\"{escape(cell.status)}\" title=\"{escape(tip)}\">"
            f"<span class=\"ours\">{number(cell.ours)}</span>{seed}{diff}</td>")


def read_run(directory: Path, field: str = "DIR") -> dict:
    """The manifest of a finished run; refuses a directory that is not one."""
    if not directory.is_dir():
        raise InputError(f"{directory} is not a directory", field=field)
    manifest_path = directory / MANIFEST
    if not manifest_path.is_file():
        raise InputError(f"{directory} has no {MANIFEST}: not a finished aseismic run", field=field)
    try:
        manifest = json.loads(manifest_path.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {manifest_path}: {exc}", field=field) from None
    if not isinstance(manifest, dict) or manifest.get("complete") is not True:
        raise InputError(f"{manifest_path} does not mark a complete run", field=field)
    return manifest


def render(directory, field: str = "DIR", title: str | None = None) -> str:
    """The HTML page of the run in ``directory`` (see the module docstring)."""
    directory = Path(directory)
    manifest = read_run(directory, field)
    files = [name for name in manifest.get("files", []) if name != PAGE]
    warnings = [f"{name} is listed in the manifest but missing" for name in files
                if not (directory / name).is_file()]
    present = [name for name in files if (directory / name).is_file()]
    name = str(manifest.get("result") or directory.name)
    tables, data, images = [], [], []
    provenance = None
    for file in present:
        path = directory / file
        if file.endswith(".png"):
            content = path.read_bytes()
            if content.startswith(PNG_SIGNATURE):
                images.append((file, content))
            else:
                warnings.append(f"{file} is not a PNG image; left out")
        elif file.endswith(".json") and file != MANIFEST:
            try:
                content = json.loads(path.read_text())
            except ValueError as exc:
                warnings.append(f"{file} is not valid JSON ({exc}); left out")
                continue
            if file == PROVENANCE:
                provenance = content
            elif Path(file).name.startswith("table-") and _is_table(content):
                tables.append((file, content))
            else:
                data.append((file, content))
    for source, content in [(PROVENANCE, provenance), (MANIFEST, manifest), *data]:
        if isinstance(content, dict) and isinstance(content.get("warnings"), list):
            warnings += [f"{source}: {item}" for item in content["warnings"]]
    cells = [cell for _, table in tables for cell in fidelity.cells(table)]
    tally = fidelity.counts(cells)
    if tally[fidelity.OUTSIDE]:
        warnings.append(f"{tally[fidelity.OUTSIDE]} of {tally['seed numbers']} seed numbers are outside their "
                        "stated tolerance")
    if tally[fidelity.MISSING]:
        warnings.append(f"{tally[fidelity.MISSING]} seed numbers are not reproduced (see the tables)")

    sections = [("tables", "Tables"), ("figures", "Figures"), ("data", "Data"), ("provenance", "Provenance"),
                ("warnings", "Warnings"), ("files", "Files")]
    body = [f"<h1>{escape(title or name)}</h1>",
            f"<p class=\"meta\">aseismic run in <code>{escape(str(directory))}</code> — "
            f"{len(tables)} tables, {len(images)} figures, {len(present)} files</p>",
            "<nav>" + "".join(f"<a href=\"#{key}\">{label}</a>" for key, label in sections) + "</nav>"]
    body.append("<h2 id=\"tables\">Tables</h2>")
    if tables:
        if tally["seed numbers"]:
            body.append(counts_html(tally))
            body.append(legend())
        body += [table_html(table) for _, table in tables]
    else:
        body.append("<p class=\"muted\">This run has no tables.</p>")
    body.append("<h2 id=\"figures\">Figures</h2>")
    body += [_figure_html(file, content) for file, content in images] or ["<p class=\"muted\">No figures.</p>"]
    body.append("<h2 id=\"data\">Data</h2>")
    body += [_data_html(file, content) for file, content in data] or ["<p class=\"muted\">No data files.</p>"]
    body.append("<h2 id=\"provenance\">Provenance</h2>")
    body.append(_pairs_html(provenance) if provenance is not None else "<p class=\"muted\">No provenance.json.</p>")
    body.append("<h2 id=\"warnings\">Warnings</h2>")
    body.append("<ul class=\"warnings\">" + "".join(f"<li>{escape(w)}</li>" for w in warnings) + "</ul>" if warnings
                else "<p class=\"warnings-none\">None.</p>")
    body.append("<h2 id=\"files\">Files</h2>")
    body.append("<table><thead><tr><th>file</th><th>bytes</th></tr></thead><tbody>"
                + "".join(f"<tr><td><code>{escape(f)}</code></td><td class=\"num\">{(directory / f).stat().st_size}"
                          "</td></tr>" for f in present) + "</tbody></table>")
    return page(f"aseismic: {title or name}", "\n".join(body))


def write_html(directory, field: str = "DIR", title: str | None = None) -> Path:
    """Write ``report.html`` into the finished run ``directory`` (atomically) and add it to the
    run's manifest; returns the page's path."""
    directory = Path(directory)
    text = render(directory, field, title)
    path = write_text(directory / PAGE, text, field)
    manifest = read_run(directory, field)
    if PAGE not in manifest.get("files", []):
        manifest["files"] = sorted([*manifest.get("files", []), PAGE])
        write_text(directory / MANIFEST, json.dumps(manifest, indent=2, default=str), field)
    return path


def counts_html(tally: dict) -> str:
    boxes = [("seed numbers", "", tally["seed numbers"]), ("within tolerance", "within", tally[fidelity.WITHIN]),
             ("outside tolerance", "outside", tally[fidelity.OUTSIDE]),
             ("no stated tolerance", "unstated", tally[fidelity.UNSTATED]),
             ("not reproduced", "missing", tally[fidelity.MISSING])]
    return "<div class=\"counts\">" + "".join(
        f"<div class=\"{klass}\" data-count=\"{escape(label)}\"><b>{value}</b>{escape(label)}</div>"
        for label, klass, value in boxes) + "</div>"


def _is_table(content) -> bool:
    return isinstance(content, dict) and {"table", "columns", "rows"} <= set(content)


def _figure_html(file: str, content: bytes) -> str:
    encoded = base64.b64encode(content).decode("ascii")
    return (f"<figure><img src=\"data:image/png;base64,{encoded}\" alt=\"{escape(file)}\">"
            f"<figcaption>{escape(file)}</figcaption></figure>")


def _data_html(file: str, content) -> str:
    pairs = list(_flatten(content))
    shown = pairs[:DATA_ROWS]
    more = (f"<p class=\"muted\">… {len(pairs) - DATA_ROWS} more values in <code>{escape(file)}</code></p>"
            if len(pairs) > DATA_ROWS else "")
    rows = "".join(f"<tr><th>{escape(key)}</th><td class=\"num\">{_value(value)}</td></tr>" for key, value in shown)
    return (f"<details open><summary><code>{escape(file)}</code></summary>"
            f"<table><tbody>{rows}</tbody></table>{more}</details>")


def _pairs_html(content) -> str:
    rows = "".join(f"<tr><th>{escape(key)}</th><td>{_value(value, text=True)}</td></tr>"
                   for key, value in _flatten(content))
    return f"<table class=\"provenance\"><tbody>{rows}</tbody></table>"


def _flatten(value, prefix: str = ""):
    """(dotted key, leaf) pairs of nested JSON; a long list of numbers is one leaf."""
    if isinstance(value, dict):
        if not value:
            yield prefix or "(empty)", "{}"
        for key, item in value.items():
            yield from _flatten(item, f"{prefix}.{key}" if prefix else str(key))
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for index, item in enumerate(value):
            yield from _flatten(item, f"{prefix}[{index}]")
    else:
        yield prefix or "(value)", value


def _value(value, text: bool = False) -> str:
    if isinstance(value, list):
        if len(value) > 8:
            head = ", ".join(_value(v) for v in value[:4])
            return f"[{head}, … {len(value)} values]"
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return number(value, 6)
    return escape("null" if value is None else str(value))
