"""Writing a study result to a directory: JSON data, tables, figures, and the run's manifest.

:func:`write_result` writes a whole run: into a staged directory that replaces ``directory`` only
when everything is written (see :mod:`aseismic.atomic`). :func:`write_files` writes the same
files into a directory that a caller stages itself (a workflow adding its own files).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

from aseismic.atomic import staged_directory
from aseismic.report.figures import save_figures
from aseismic.report.table import to_csv, to_json_text, to_markdown
from aseismic.results import StudyResult


def write_result(result: StudyResult, directory, data_name: str = "summary.json",
                 extra: Callable[[Path], list[Path]] | None = None) -> list[Path]:
    """Write ``result`` as a complete run in ``directory``: its data as ``data_name``, each table
    as Markdown, CSV and JSON, each figure as PNG, the provenance, and ``extra(staging)``'s files
    (a workflow's model files, say). Returns the final paths."""
    directory = Path(directory)
    with staged_directory(directory, manifest={"result": result.name}) as staging:
        written = (extra(staging) if extra else []) + write_files(result, staging, data_name)
    return [directory / path.relative_to(staging) for path in written]


def write_files(result: StudyResult, directory: Path, data_name: str = "summary.json") -> list[Path]:
    """Write ``result``'s files into the existing ``directory``; returns their paths."""
    paths = []
    if result.data:
        paths.append(_write(directory / data_name, json.dumps(json_safe(result.data), indent=2, allow_nan=False)))
    for table in result.tables:
        stem = f"table-{table.name}"
        paths += [_write(directory / f"{stem}.md", to_markdown(table, tolerances=True) + "\n"),
                  _write(directory / f"{stem}.csv", to_csv(table)),
                  _write(directory / f"{stem}.json", to_json_text(table))]
    if result.provenance:
        paths.append(_write(directory / "provenance.json", json.dumps(result.provenance, indent=2, default=str)))
    return paths + save_figures(result.figures, directory)


def json_safe(value):
    """``value`` with every NaN or infinity replaced by None (JSON's null): JSON has no NaN."""
    if isinstance(value, dict):
        return {key: json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
