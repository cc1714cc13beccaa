"""Seed Table 4.1: rms responses of the active bracing experiment to broadband excitation (ch. 4).

The whole procedure runs on the Notre Dame rig of :mod:`aseismic.dissertation.chapter_4.rig`
(:func:`~aseismic.dissertation.chapter_4.experiment.spec`): calibration, identification tests, the 14-state
identified model, the H2/LQG design with equal weights on ẍa1–ẍa3, the loop-gain check, the digital
controller, and the uncontrolled, zeroed-control and controlled tests at 92.2 cm/s² rms.
"""

from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np

from aseismic.dissertation.chapter_4 import experiment
from aseismic.dissertation.chapter_4.rig import SOURCES
from aseismic.dissertation.checks import design_checks, identification_figures, loop_gain_figures, test_frf_figures
from aseismic.identify.linear import response_errors
from aseismic.identify.realize import frequency_response, modal_properties
from aseismic.lab.calibrate import attached_peaks, local_maxima
from aseismic.lab.closed_loop import RigRun
from aseismic.lab.experiment import ExperimentResult
from aseismic.linear_systems import matrices
from aseismic.provenance import provenance
from aseismic.results import Row, StudyResult, Table
from aseismic.signals import GROUND_ACCELERATION, index
from aseismic.units import CM

COLUMNS = ["x_p (cm)", "ẍa1 (cm/s²)", "ẍa2 (cm/s²)", "ẍa3 (cm/s²)", "f (N)"]
CHANNELS = ("x_p", "a1", "a2", "a3", "f")
UNIT = {"x_p": CM, "a1": CM, "a2": CM, "a3": CM, "f": 1.0}

# The seed's Table 4.1 (L1262–1267), for comparison only.
SEED = {
    "Uncontrolled": [0.693e-2, 159.4, 179.5, 232.0, None],
    "Zeroed-Control": [0.197e-3, 121.9, 137.8, 168.5, 297.0],
    "Controlled": [0.310e-3, 99.80, 78.23, 90.40, 167.0],
}
SEED_REDUCTION = {"Zeroed-Control": [97.4, 23.5, 23.2, 27.4, None], "Controlled": [95.6, 37.8, 56.4, 61.0, None]}
SEED_PEAKS_HZ = (8.28, 24.9, 41.5, 47.8)
SEED_BARE_HZ = (5.7, 17.3, 28.3)
POINTS = 10.0  # the acceptance of a reduction: ±10 percentage points

X_P_NOTE = ("x_p: the seed's magnitudes look ~27× too small for the stated excitation (experiments.md §2.6); "
            "compared in percent only")


@dataclass(frozen=True)
class Options:
    """No options: the chapter 4 preset is the experiment (``aseismic experiment`` runs variations)."""


def run(options: Options = Options(), progress=None) -> StudyResult:
    result = experiment.result(progress=progress)
    return study_result(result, "table-4.1")


def experiment_tables(found: ExperimentResult) -> StudyResult:
    """Table 4.1's layout of an experiment on any bracing rig (``aseismic experiment``).

    Parameters
    ----------
    found : ExperimentResult
        The experiment.

    Returns
    -------
    StudyResult
        The table beside the seed's, the figures and the checks.
    """
    return study_result(found, "experiment")


def study_result(result: ExperimentResult, name: str) -> StudyResult:
    """Table 4.1, its figures and the experiment's checks from an experiment on the chapter 4 rig."""
    runs = {"Uncontrolled": result.uncontrolled, "Zeroed-Control": result.zeroed}
    runs.update({design.spec.name: design.run for design in result.designs if design.run is not None})
    notes = {design.spec.name: design.note for design in result.designs}
    return StudyResult(
        name=name,
        tables=[_table(runs, notes)],
        figures={**test_frf_figures(runs, {name: f"4.{18 + k}" for k, name in enumerate(CHANNELS)}, 100.0,
                                    left_out={("Uncontrolled", "f")}),
                 **loop_gain_figures(result, "4.17"), **identification_figures(result, 4, 7)},
        data=checks(result),
        provenance=provenance(None, rig=result.rig_name, drive_scale=result.drive_scale,
                              control_weights={d.spec.name: d.control_weight for d in result.designs}),
    )


def rms_row(run: RigRun, detached: bool) -> list[float | None]:
    """x_p, ẍa1–3, f of a run in the seed's units (f: none with the bracing detached)."""
    return [None if (detached and name == "f") else run.rms[name] / UNIT[name] for name in CHANNELS]


def _table(runs: dict[str, RigRun], notes: dict[str, str]) -> Table:
    """Uncontrolled, zeroed control and each design, each but the first with its reductions; the
    seed's values beside the rows it has (a design named otherwise than "Controlled" has none)."""
    values = {label: rms_row(run, detached=label == "Uncontrolled") for label, run in runs.items()}
    rows = [Row("Uncontrolled", values["Uncontrolled"], SEED["Uncontrolled"], tolerance=[None, 10.0, 10.0, 10.0, None],
                note=f"ẍa3 calibrated (the table's bandwidth); ẍa1, ẍa2 predicted. {X_P_NOTE}")]
    for label in list(values)[1:]:
        seed = SEED.get(label, [None] * len(CHANNELS))
        seed_reduction = SEED_REDUCTION.get(label, [None] * len(CHANNELS))
        if label == "Zeroed-Control":
            force_tolerance, force_note = 30.0, "f predicted"
        else:
            force_tolerance = 5.0 if label == "Controlled" else None
            force_note = "f: the design's authority" + (f" — {notes[label]}" if notes.get(label) else "")
        rows.append(Row(label, values[label], seed, tolerance=[None, None, None, None, force_tolerance],
                        note=f"{force_note}; the accelerations are compared as reductions (next row)"))
        reductions = [None if ours is None or unc is None or name == "f" else 100.0 * (1.0 - ours / unc)
                      for ours, unc, name in zip(values[label], values["Uncontrolled"], CHANNELS)]
        rows.append(Row(f"{label} (% reduction)", reductions, seed_reduction,
                        tolerance_points=_reduction_tolerances(label) if label in SEED_REDUCTION else None,
                        note=_reduction_note(label)))
    return Table("4.1", "RMS Responses of the Controlled System to Broadband Excitation (0–100 Hz)", COLUMNS, rows)


def _reduction_tolerances(label: str) -> list[float | None]:
    """In points: ±10 on ẍa1–3; for the controlled x_p, "above 90 %" (within the seed's distance above 90);
    the zeroed x_p, for which the acceptance states nothing, takes ẍa1–3's ±10 (the scheme of
    :mod:`~aseismic.dissertation.acceptance`)."""
    seeds = SEED_REDUCTION[label]
    x_p = seeds[0] - 90.0 if label == "Controlled" else POINTS
    return [x_p, POINTS, POINTS, POINTS, None]


def _reduction_note(label: str) -> str:
    if label == "Controlled":
        return "predicted; ẍa1–3 within ±10 points, x_p above 90 %"
    if label == "Zeroed-Control":
        return "predicted; ẍa1–3 within ±10 points; x_p too (the acceptance states none for it)"
    return "from the uncontrolled row; the seed has no such design"


def checks(result: ExperimentResult) -> dict:
    """Calibrations, the rig's sources, the identified model against the seed and the rig, and per
    design its loop-gain checks and its run: the numbers the acceptance names (on a laboratory's
    records, no rig: none of the rig's)."""
    found = result.identification
    model = found.reduced
    errors = {name: response_errors(model, measured, band=(found.band[0], 50.0))
              for name, measured in found.measured.items()}
    frequencies, damping = modal_properties(model)
    runs = {"Uncontrolled": result.uncontrolled, "Zeroed-Control": result.zeroed,
            **{design.spec.name: design.run for design in result.designs if design.run is not None}}
    return {
        "units": "SI unless a key says otherwise",
        "calibrations": [c.to_dict() for c in result.calibrations],
        **_rig_checks(result),
        "identified": {
            "states": model.nstates,
            "modes": [{"frequency_hz": float(f), "damping_ratio": float(z)} for f, z in zip(frequencies, damping)],
            "peaks_hz": identified_peaks(model),
            "seed_peaks_hz": list(SEED_PEAKS_HZ),
            "force_zeros_hz": force_zeros(model),
            "seed_bare_modes_hz": list(SEED_BARE_HZ),
            "errors_coherence_above_0.9_below_50_hz": errors,
        },
        "designs": {design.spec.name: design_checks(result, design, 40.0) for design in result.designs},
        "table_rms_m_s2": {label: run.rms[GROUND_ACCELERATION] for label, run in runs.items()},
    }


def _rig_checks(result: ExperimentResult) -> dict:
    """The rig's sources and attached peaks; on a laboratory's records, that there was no rig."""
    if result.rig is None:
        return {"rig": "none: the experiment ran on a laboratory's records"}
    return {"rig_sources": SOURCES.get(result.rig.name, {}),
            "rig_attached_peaks_hz": [float(f) for f in attached_peaks(result.rig)]}


def identified_peaks(model) -> list[float]:
    """Local maxima (Hz) of |ẍg → ẍa1| of the identified model, 1–100 Hz."""
    grid = np.linspace(1.0, 100.0, 9901)
    magnitude = np.abs(frequency_response(model, GROUND_ACCELERATION, grid)[index("a1", model.output_labels, "model")])
    return [float(f) for f in local_maxima(grid, magnitude)]


def force_zeros(model) -> list[float]:
    """The lightly damped zeros (Hz) of u → f of the identified model: the CSI check (they should be the
    bare structure's poles, L1172)."""
    column = model["f", "u"]
    zeros = ct.zeros(ct.ss(*matrices(column)))
    oscillatory = zeros[(zeros.imag > 0) & (np.abs(zeros.real) < 0.2 * np.abs(zeros))]
    return sorted(float(abs(z) / (2 * np.pi)) for z in oscillatory)
