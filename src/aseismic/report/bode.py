"""Bode figures of an identification: measured (H1), full (stacked) and reduced models, one figure
per transfer function (``aseismic identify`` and the experiments write them)."""

from __future__ import annotations

import numpy as np

from aseismic.identify.linear import LinearIdentification
from aseismic.identify.realize import frequency_response
from aseismic.results import Curve, FigureSpec, Panel
from aseismic.signals import index

__all__ = ["bode_figures"]


def bode_figures(found: LinearIdentification) -> dict[str, FigureSpec]:
    """One figure per transfer function: magnitude (dB) and phase (deg), measured, full, reduced."""
    figures = {}
    for name, measured in found.measured.items():
        data = measured.select(band=(found.band[0], found.band[1]))
        f = data.frequency
        full = frequency_response(found.full, name, f)
        reduced = frequency_response(found.reduced, name, f)
        for i, output in enumerate(data.outputs):
            row = index(output, found.full.output_labels, "outputs")
            curves = [(f"measured (H1, {measured.averages} averages)", data.response[i], "."),
                      (f"full ({found.full.nstates} states)", full[row], "-"),
                      (f"reduced ({found.reduced.nstates} states)", reduced[row], "--")]
            magnitude = [Curve(label, f, 20 * np.log10(np.abs(h)), style) for label, h, style in curves]
            phase = [Curve(label, f, np.degrees(np.unwrap(np.angle(h))), style) for label, h, style in curves]
            figures[f"bode-{name}-{output}"] = FigureSpec(
                f"{name} -> {output}",
                [Panel("magnitude (dB)", magnitude, "frequency (Hz)", xscale="log"),
                 Panel("phase (deg)", phase, "frequency (Hz)", xscale="log")])
    return figures
