"""Rendering of study results: tables beside the seed's values, figures, output directories."""

from aseismic.report.figures import draw, save_figures
from aseismic.report.output import write_files, write_result
from aseismic.report.table import percent_difference, summary_markdown, to_csv, to_json_text, to_markdown

__all__ = ["draw", "percent_difference", "save_figures", "summary_markdown", "to_csv", "to_json_text", "to_markdown",
           "write_files", "write_result"]
