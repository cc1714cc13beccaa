"""Seed Fig. 7.3: the MR damper under a 2.5 Hz, 1.5 cm sinusoid at 0, 0.75, 1.5 and 2.25 V.

The seed's figure is measured data; here the generalized model with Table 7.2 draws the same
loops (force against time, displacement and velocity) from the model alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic.devices import preset, simulate_prescribed, sinusoid
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, StudyResult
from aseismic.units import CM

VOLTAGES = (0.0, 0.75, 1.5, 2.25)


@dataclass(frozen=True)
class Options:
    """``parameters``: a damper preset name; the motion is the seed's 2.5 Hz, 1.5 cm sinusoid."""

    parameters: str = "table-7.2"
    frequency: float = 2.5
    amplitude: float = 1.5 * CM
    cycles: float = 3.0
    fs: float = 2000.0


def run(options: Options = Options(), progress=None) -> StudyResult:
    model = preset(options.parameters)
    motion = sinusoid(options.frequency, options.amplitude, options.cycles / options.frequency, options.fs)
    last_cycle = motion.time >= (options.cycles - 1) / options.frequency
    results = {}
    for voltage in VOLTAGES:
        if progress:
            progress(f"{voltage} V")
        results[voltage] = simulate_prescribed(model, motion.time, motion.displacement, voltage=voltage,
                                               velocity=motion.velocity)
    peaks = {f"{v} V": float(np.abs(r.force[last_cycle]).max()) for v, r in results.items()}

    def curves(x_of) -> list[Curve]:
        return [Curve(f"{v} V", x_of(r)[last_cycle], r.force[last_cycle]) for v, r in results.items()]

    figure = FigureSpec(f"Fig. 7.3: {options.parameters} model, {options.frequency:g} Hz, "
                        f"{options.amplitude / CM:g} cm sinusoid", [
                            Panel("force (N)", curves(lambda r: r.time), "time (s)", "a) force vs. time"),
                            Panel("force (N)", curves(lambda r: r.displacement / CM), "displacement (cm)",
                                  "b) force vs. displacement"),
                            Panel("force (N)", curves(lambda r: r.velocity / CM), "velocity (cm/s)",
                                  "c) force vs. velocity"),
                        ], share_x=False)
    return StudyResult(name="figure-7.3", figures={"figure-7.3": figure},
                       data={"units": "N", "peak_force_last_cycle": peaks},
                       provenance=provenance(parameters=options.parameters, frequency_hz=options.frequency,
                                              amplitude_m=options.amplitude, step_s=results[VOLTAGES[-1]].step))
