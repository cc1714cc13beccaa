"""What every experiment on a rig reports per design: the weight and how it was set, the loop
gains against the rule (analytical on the identified model, experimental on the rig) and the
closed-loop run's command, events and stability; and the figures every experiment draws: the
identified model against the measured FRFs, the loop gains, the rig's FRFs in each test."""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic.design.analysis import loop_gain
from aseismic.lab.closed_loop import RigRun
from aseismic.lab.experiment import DesignOutcome, ExperimentResult
from aseismic.measure.transfer import estimate_transfer
from aseismic.measured import TestRecord
from aseismic.report.bode import bode_figures
from aseismic.results import Curve, FigureSpec, Panel
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["design_checks", "identification_figures", "loop_gain_agreement", "loop_gain_figures", "test_frf_figures"]


def design_checks(result: ExperimentResult, design: DesignOutcome, below_hz: float) -> dict:
    """A design's weight (and how it was set), its loop gains against the rule (compared below
    ``below_hz``) and its run on the rig."""
    data = {
        "control_weight": design.control_weight,
        "rule_limit_weight": design.rule_weight,
        "note": design.note,
        "passed_rule": design.passed,
        "analytical_last_above_minus_5_db_hz": design.analytical.last_frequency_above(),
    }
    if design.experimental is not None:
        data["loop_gain"] = loop_gain_agreement(result, design, below_hz)
    if design.run is not None:
        data["events"] = [dataclasses.asdict(event) for event in design.run.events]
        data["rms_command_v"] = design.run.rms["u"]
        data["rig_closed_loop_spectral_radius"] = design.run.spectral_radius
    return data


def loop_gain_agreement(result: ExperimentResult, design: DesignOutcome, below_hz: float) -> dict:
    """Experimental against analytical (identified model) loop gain: the largest difference below
    ``below_hz`` over every line and over lines with coherence > 0.9 (None where there are none), and
    each one's last frequency at or above −5 dB."""
    test = design.experimental
    frequency = test.frequency_hz
    analytical = loop_gain(result.design_model, design.controller, frequency)
    difference = test.experimental.magnitude_db - analytical.magnitude_db
    phase = np.degrees(np.angle(test.experimental.response / analytical.response))
    below = frequency <= below_hz
    coherent = below & (test.coherence > 0.9)
    band = f"below_{below_hz:g}_hz"
    def largest(values):  # None where no line qualifies
        return float(np.max(np.abs(values))) if values.size else None

    return {
        f"max_difference_db_{band}": largest(difference[below]),
        f"max_difference_db_{band}_coherent": largest(difference[coherent]),
        f"max_phase_difference_deg_{band}_coherent": largest(phase[coherent]),
        "experimental_last_above_minus_5_db_hz": test.experimental.last_frequency_above(),
        "analytical_last_above_minus_5_db_hz": analytical.last_frequency_above(),
    }


def loop_gain_figures(result: ExperimentResult, number: str) -> dict[str, FigureSpec]:
    """Fig. ``number`` for each design (the first without a suffix): the analytical and the
    experimental loop gain, and the −5 dB line."""
    figures = {}
    for k, design in enumerate(result.designs):
        analytical = design.analytical
        curves = [Curve("analytical (identified model)", analytical.frequency_hz, analytical.magnitude_db, "-")]
        if design.experimental is not None:
            curves.append(Curve("experimental (rig, digital controller)", design.experimental.frequency_hz,
                                design.experimental.experimental.magnitude_db, "."))
        curves.append(Curve("−5 dB", analytical.frequency_hz, np.full(analytical.frequency_hz.size, -5.0), "k:"))
        key = f"figure-{number}" if k == 0 else f"figure-{number}-{design.spec.name}"
        figures[key] = FigureSpec(f"Fig. {number}: loop gain of {design.spec.name}, analytical and experimental",
                                  [Panel("loop gain (dB)", curves, "frequency (Hz)", xscale="log")])
    return figures


def identification_figures(result: ExperimentResult, chapter: int, first: int) -> dict[str, FigureSpec]:
    """Figs. ``chapter.first`` on: the identified model against the rig's measured FRFs, one per
    transfer function."""
    return {f"figure-{chapter}.{first + k}-{key}": figure
            for k, (key, figure) in enumerate(bode_figures(result.identification).items())}


def test_frf_figures(runs: dict[str, RigRun], numbers: dict[str, str], band_hz: float,
                     left_out=()) -> dict[str, FigureSpec]:
    """Fig. ``numbers[channel]`` for each channel: ẍg → channel on the rig in each run (H1 from the
    run's last drive period, 8 Hanning averages) up to ``band_hz``; the (run, channel) pairs in
    ``left_out`` (a sensor that reads only its noise: the force with the bracing detached) are not drawn."""
    estimates = {}
    for label, run in runs.items():
        last = slice(len(run.u) - run.period_samples, len(run.u))
        channels = {name: run.measured[name][last] for name in (GROUND_ACCELERATION, *numbers)}
        record = TestRecord(label, run.fs, GROUND_ACCELERATION, channels)
        estimates[label] = estimate_transfer(record, list(numbers), averages=8)
    designs = [label for label in estimates if label not in ("Uncontrolled", "Zeroed-Control")]
    styles = {"Uncontrolled": "0.6", "Zeroed-Control": "C1--",
              **{label: f"C{2 * k}" if k else "C0" for k, label in enumerate(designs)}}
    figures = {}
    for name, number in numbers.items():
        curves = []
        for label, estimate in estimates.items():
            keep = (estimate.frequency > 0) & (estimate.frequency <= band_hz)
            if (label, name) in left_out:
                continue
            h = estimate.response[estimate.index(name), keep]
            curves.append(Curve(label, estimate.frequency[keep], 20 * np.log10(np.abs(h)), styles[label]))
        figures[f"figure-{number}"] = FigureSpec(f"Fig. {number}: ẍg → {name} on the rig",
                                                 [Panel("magnitude (dB)", curves, "frequency (Hz)")])
    return figures
