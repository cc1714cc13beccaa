"""Seed Fig. 2.2: aliasing. Sinusoids of 1 Hz and 9 Hz sampled at 10 Hz take the same values at
the sampling instants, and the spectra of the sampled signals are identical.

Cosines are used: sampled at 10 Hz, cos(2 pi 9 t) equals cos(2 pi 1 t) exactly (a sine would come
back with its sign flipped, an alias all the same).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, StudyResult


@dataclass(frozen=True)
class Options:
    """Two cosines of ``low`` and ``high`` Hz sampled at ``fs`` Hz for ``duration`` s."""

    low: float = 1.0
    high: float = 9.0
    fs: float = 10.0
    duration: float = 2.0


def run(options: Options = Options(), progress=None) -> StudyResult:
    fine = np.linspace(0.0, options.duration, 2000)
    samples = np.arange(int(round(options.duration * options.fs))) / options.fs
    waves = {f: (np.cos(2 * math.pi * f * fine), np.cos(2 * math.pi * f * samples))
             for f in (options.low, options.high)}
    frequency = np.fft.rfftfreq(samples.size, 1.0 / options.fs)
    spectra = {f: np.abs(np.fft.rfft(sampled)) / samples.size for f, (_, sampled) in waves.items()}
    alias = abs(((options.high + options.fs / 2) % options.fs) - options.fs / 2)
    figure = FigureSpec(f"Fig. 2.2: aliasing of {options.low:g} Hz and {options.high:g} Hz sampled at "
                        f"{options.fs:g} Hz", [
        Panel("signal", [*(Curve(f"{f:g} Hz", fine, analog, "-") for f, (analog, _) in waves.items()),
                         *(Curve(f"{f:g} Hz sampled", samples, sampled, "o") for f, (_, sampled) in waves.items())]),
        Panel("|X(f)|", [Curve(f"{f:g} Hz sampled", frequency, s, style) for (f, s), style in zip(spectra.items(),
                                                                                                   ("o-", "x--"))],
              "frequency (Hz)"),
    ], share_x=False)
    low, high = (waves[f][1] for f in (options.low, options.high))
    data = {
        "nyquist_hz": options.fs / 2,
        "alias_of_high_hz": alias,
        "max_sample_difference": float(np.max(np.abs(low - high))),
        "max_spectrum_difference": float(np.max(np.abs(spectra[options.low] - spectra[options.high]))),
    }
    return StudyResult(name="figure-2.2", figures={"figure-2.2": figure}, data=data,
                       provenance=provenance(low_hz=options.low, high_hz=options.high, fs_hz=options.fs))
