"""Writing a study result to a directory: JSON data, tables, figures."""

from __future__ import annotations

import json
from pathlib import Path

from aseismic.report.figures import save_figures
from aseismic.report.table import to_csv, to_json_text, to_markdown
from aseismic.studies.result import StudyResult


def write_result(result: StudyResult, directory, data_name: str = "summary.json") -> list[Path]:
    """Write ``result`` into ``directory``: its data as ``data_name``, each table as Markdown, CSV
    and JSON, each figure as PNG. Returns the paths written."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    if result.data:
        paths.append(_write(directory / data_name, json.dumps(result.data, indent=2)))
    for table in result.tables:
        stem = f"table-{table.name}"
        paths += [_write(directory / f"{stem}.md", to_markdown(table) + "\n"),
                  _write(directory / f"{stem}.csv", to_csv(table)),
                  _write(directory / f"{stem}.json", to_json_text(table))]
    if result.provenance:
        paths.append(_write(directory / "provenance.json", json.dumps(result.provenance, indent=2, default=str)))
    return paths + save_figures(result.figures, directory)


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
