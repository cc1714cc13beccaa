"""Seed Tables 6.2 and 6.3: the active mass driver experiment on the virtual laboratory (ch. 6).

The procedure runs on the Notre Dame rig with the mass driver
(:func:`~aseismic.dissertation.chapter_6.experiment.spec`): identification tests 0–100 Hz, the 14-state model,
controllers A and B (B with its effort rolled off above 35 Hz), the loop-gain checks, the digital controllers, the
0–50 Hz broadband test (Table 6.2) and El Centro at 5× speed (Table 6.3). One experiment serves both tables; a run
that asks for both computes it once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic.dissertation.chapter_6 import experiment
from aseismic.dissertation.chapter_6.rig import SOURCES
from aseismic.dissertation.checks import design_checks, identification_figures, loop_gain_figures, test_frf_figures
from aseismic.dissertation.study import result_name
from aseismic.identify.linear import response_errors
from aseismic.identify.realize import modal_properties
from aseismic.lab.closed_loop import RigRun
from aseismic.lab.experiment import ExperimentResult
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.units import INCH

__all__ = ["COLUMNS", "Options", "TABLES", "experiment_tables", "run", "run_tables", "study_result"]

CHANNELS = ("a1", "a2", "a3", "x_a", "a_m", "u")
COLUMNS = ["ẍa1 (in/s²)", "ẍa2 (in/s²)", "ẍa3 (in/s²)", "x_a (in)", "ẍam (in/s²)", "u (V)"]
UNIT = {"a1": INCH, "a2": INCH, "a3": INCH, "x_a": INCH, "a_m": INCH, "u": 1.0}
DESIGNS = ("Controller A", "Controller B")
RULE_HZ = 35.0
POINTS = {"6.2": 10.0, "6.3": 12.0}  # the acceptance of a reduction, ± percentage points
PREDICTED_PERCENT = 20.0
"""The acceptance's band for Table 6.3's uncontrolled peaks, and for every predicted cell it names no band for."""

# The seed's tables (L1888–1893, L1987–1992), for comparison only.
SEED = {
    "6.2": {"Uncontrolled": [51.4, 61.6, 76.0, None, 75.6, None],
            "Controller A": [11.6, 12.0, 13.2, 0.0903, 202.0, 0.057],
            "Controller B": [14.0, 14.5, 15.1, 0.0808, 101.0, 0.055]},
    "6.3": {"Uncontrolled": [192.0, 258.0, 297.0, None, 298.0, None],
            "Controller A": [113.0, 123.0, 96.0, 0.720, 3060.0, 0.444],
            "Controller B": [99.3, 103.0, 123.0, 0.606, 890.0, 0.373]},
}
SEED_REDUCTION = {
    "6.2": {"Controller A": [77.4, 80.5, 82.6], "Controller B": [72.7, 76.5, 80.1]},
    "6.3": {"Controller A": [39.3, 49.9, 65.0], "Controller B": [46.7, 58.2, 55.2]},
}
IMPLIED_UNCONTROLLED_PEAKS = [186.0, 246.0, 274.0]  # what Table 6.3's percentages imply (experiments.md §4.7)
TITLES = {"6.2": "RMS Responses for Broadband Disturbance Tests (0–50 Hz)",
          "6.3": "Peak Responses for Earthquake Excitation Tests"}
TABLES = tuple(TITLES)


@dataclass(frozen=True)
class Options:
    """No options: the chapter 6 preset is the experiment (``aseismic experiment`` runs variations)."""


def run_tables(names, options: Options = Options(), progress=None) -> StudyResult:
    """The tables ``names`` (of :data:`TABLES`) from the one experiment."""
    return study_result(experiment.result(progress=progress), result_name("6", names), tables=tuple(names))


def run(options: Options = Options(), progress=None) -> StudyResult:
    """Both tables from one experiment."""
    return run_tables(TABLES, options, progress)


def experiment_tables(found: ExperimentResult) -> StudyResult:
    """Tables 6.2 and (with an earthquake test) 6.3 of an experiment on any mass-driver rig
    (``aseismic experiment``).

    Parameters
    ----------
    found : ExperimentResult
        The experiment.

    Returns
    -------
    StudyResult
        The tables beside the seed's, the figures and the checks.
    """
    return study_result(found, "experiment")


def study_result(result: ExperimentResult, name: str, tables=TABLES) -> StudyResult:
    """Tables 6.2 and (with an earthquake test) 6.3, their figures and the experiment's checks."""
    broadband = {"Uncontrolled": result.uncontrolled,
                 **{design.spec.name: design.run for design in result.designs if design.run is not None}}
    notes = {design.spec.name: design.note for design in result.designs}
    built = [_table("6.2", _values(broadband, "rms"), notes)] if "6.2" in tables else []
    if "6.3" in tables and result.earthquake is not None:
        built.append(_table("6.3", _values(result.earthquake, "peak"), notes))
    return StudyResult(
        name=name,
        tables=built,
        figures={**test_frf_figures(broadband, {"a1": "6.21", "a2": "6.22", "a3": "6.23"}, 50.0),
                 **loop_gain_figures(result, "6.18"), **_earthquake_figures(result),
                 **identification_figures(result, 6, 10)},
        data=checks(result),
        provenance=provenance(None, rig=result.rig.name, drive_scale=result.drive_scale,
                              earthquake_scale=result.earthquake_scale,
                              control_weights={d.spec.name: d.control_weight for d in result.designs}),
    )


def _values(runs: dict[str, RigRun], statistic: str) -> dict[str, list[float | None]]:
    """Each run's columns in the seed's units; x_a and u of the uncontrolled run are left blank (the
    command is zero), as the seed's are."""
    return {label: [None if label == "Uncontrolled" and name in ("x_a", "u") else
                    getattr(run, statistic)[name] / UNIT[name] for name in CHANNELS]
            for label, run in runs.items()}


def _table(number: str, values: dict[str, list[float | None]], notes: dict[str, str]) -> Table:
    uncontrolled = values["Uncontrolled"]
    rows = [Row("Uncontrolled", uncontrolled, SEED[number]["Uncontrolled"], tolerance=_uncontrolled_tolerance(number),
                note=_uncontrolled_note(number))]
    for label in list(values)[1:]:
        seed = SEED[number].get(label, [None] * len(CHANNELS))
        rows.append(Row(label, values[label], seed, tolerance=_design_tolerance(number, label),
                        note=_design_note(number, label, notes.get(label, ""))))
        reductions = [100.0 * (1.0 - ours / unc) for ours, unc in zip(values[label][:3], uncontrolled[:3])]
        seed_reduction = SEED_REDUCTION[number].get(label)
        rows.append(Row(f"{label} (% reduction)", reductions + [None] * 3,
                        (seed_reduction or [None] * 3) + [None] * 3,
                        tolerance_points=None if seed_reduction is None else [POINTS[number]] * 3 + [None] * 3,
                        note=f"predicted; ẍa1–3 within ±{POINTS[number]:g} points" if seed_reduction else
                        "from the uncontrolled row; the seed has no such design"))
    return Table(number, TITLES[number], COLUMNS, rows)


def _uncontrolled_tolerance(number: str) -> list[float | None]:
    """Issue 10's acceptance (scheme of :mod:`~aseismic.dissertation.acceptance`): Table 6.2's level ẍa3
    calibrated (1 %); the other responses within 10 % (6.2) and 20 % (6.3); Table 6.3's ẍa3 is
    calibrated to a value the seed does not print (its note), so it states none."""
    if number == "6.2":
        return [10.0, 10.0, 1.0, None, 10.0, None]
    return [PREDICTED_PERCENT, PREDICTED_PERCENT, None, None, PREDICTED_PERCENT, None]


def _uncontrolled_note(number: str) -> str:
    if number == "6.2":
        return "mass driver in place, u = 0 (L1886); ẍa3 calibrated (the test's level); ẍa1, ẍa2, ẍam predicted"
    implied = "/".join(f"{value:g}" for value in IMPLIED_UNCONTROLLED_PEAKS)
    return (f"El Centro at 5× speed; amplitude calibrated to the peak ẍa3 that the seed's percentages imply "
            f"({implied} in/s², not the printed row); ẍa1, ẍa2 predicted within 20 % of the printed row")


def _design_tolerance(number: str, label: str) -> list[float | None] | None:
    """A design's ẍa1–3 are judged as their reductions (the next row, in points); x_a and ẍam within
    20 %, the widest the acceptance states (B's x_a within 20 % of A's); u calibrated in Table 6.2
    (5 %), 20 % in Table 6.3."""
    if label not in DESIGNS:
        return None
    command = 5.0 if number == "6.2" else PREDICTED_PERCENT
    return [None, None, None, PREDICTED_PERCENT, PREDICTED_PERCENT, command]


def _design_note(number: str, label: str, note: str) -> str:
    if label not in DESIGNS:
        return ""
    judged = "ẍa1–3 compared as reductions (next row); x_a, ẍam predicted"
    if number == "6.2":
        return f"u: the design's authority; {judged}" + (f" — {note}" if note else "")
    return f"predicted; {judged}"


def checks(result: ExperimentResult) -> dict:
    """The rig's sources, the levels, the identified model, per design its loop gains and run, and the
    comparisons of B with A that the acceptance names."""
    found = result.identification
    frequencies, damping = modal_properties(found.reduced)
    errors = {name: response_errors(found.reduced, measured, band=(found.band[0], RULE_HZ))
              for name, measured in found.measured.items()}
    data = {
        "units": "SI unless a key says otherwise",
        "rig_sources": SOURCES.get(result.rig.name, {}),
        "table_bandwidth_hz": result.rig.table.bandwidth_hz,
        "broadband_drive_scale": result.drive_scale,
        "broadband_table_rms_m_s2": result.uncontrolled.rms["xg_dd"],
        "earthquake_amplitude": result.earthquake_scale,
        "identified": {
            "states": found.reduced.nstates,
            "full_states": found.full.nstates,
            "modes": [{"frequency_hz": float(f), "damping_ratio": float(z)} for f, z in zip(frequencies, damping)],
            f"errors_coherence_above_0.9_below_{RULE_HZ:g}_hz": errors,
        },
        "designs": {design.spec.name: design_checks(result, design, RULE_HZ) for design in result.designs},
    }
    runs = {design.spec.name: design.run for design in result.designs if design.run is not None}
    if all(name in runs for name in DESIGNS):
        a, b = (runs[name] for name in DESIGNS)
        data["b_over_a"] = {"rms_a_m": b.rms["a_m"] / a.rms["a_m"], "rms_x_a": b.rms["x_a"] / a.rms["x_a"],
                            "seed_rms_a_m": 101.0 / 202.0, "seed_rms_x_a": 0.0808 / 0.0903}
    return data


def _earthquake_figures(result: ExperimentResult) -> dict[str, FigureSpec]:
    """Figs. 6.31–6.36: ẍa3 and ẍam under the earthquake, uncontrolled and each design."""
    if result.earthquake is None:
        return {}
    panels = []
    for name, label in (("a3", "ẍa3 (in/s²)"), ("a_m", "ẍam (in/s²)"), ("x_a", "x_a (in)")):
        curves = []
        for k, (run_label, run) in enumerate(result.earthquake.items()):
            series = run.measured.get(name, run.truth.get(name))
            curves.append(Curve(run_label, np.arange(series.size) / run.fs, series / INCH, f"C{k}"))
        panels.append(Panel(label, curves))
    return {"figure-6.31": FigureSpec("Figs. 6.31–6.36: earthquake test on the rig", panels)}
