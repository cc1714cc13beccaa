"""Seed Fig. 2.3: spectral leakage of a finite sample of a 2 Hz sinusoid, raw (rectangular
window) and multiplied by a Hanning window (eq. 2.1, alpha = 0.5).

The record is not a whole number of periods, so 2 Hz falls between the FFT lines. Data: the
fraction of the spectrum's energy farther than two lines from the peak, for each window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.signal

from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, StudyResult


@dataclass(frozen=True)
class Options:
    """A sinusoid of ``frequency`` Hz sampled at ``fs`` Hz, ``samples`` points."""

    frequency: float = 2.0
    fs: float = 32.0
    samples: int = 50


def run(options: Options = Options(), progress=None) -> StudyResult:
    n = options.samples
    time = np.arange(n) / options.fs
    signal = np.sin(2 * math.pi * options.frequency * time)
    windows = {"raw (rectangular)": np.ones(n), "Hanning": scipy.signal.windows.hann(n, sym=True)}
    frequency = np.fft.rfftfreq(n, 1.0 / options.fs)
    spectra = {name: np.abs(np.fft.rfft(signal * w)) / np.sum(w) for name, w in windows.items()}
    leakage = {name: _leaked_fraction(s) for name, s in spectra.items()}
    figure = FigureSpec(f"Fig. 2.3: spectral leakage, {options.frequency:g} Hz, {n} samples at "
                        f"{options.fs:g} Hz", [
        Panel("signal", [Curve(name, time, signal * w, "-") for name, w in windows.items()]),
        Panel("|X(f)| (normalized)", [Curve(name, frequency, s, "o-") for name, s in spectra.items()],
              "frequency (Hz)", yscale="log"),
    ], share_x=False)
    data = {"line_spacing_hz": options.fs / n, "leaked_energy_fraction": leakage}
    return StudyResult(name="figure-2.3", figures={"figure-2.3": figure}, data=data,
                       provenance=provenance(frequency_hz=options.frequency, samples=n, fs_hz=options.fs))


def _leaked_fraction(spectrum: np.ndarray) -> float:
    energy = spectrum**2
    peak = int(np.argmax(spectrum))
    near = energy[max(peak - 2, 0) : peak + 3].sum()
    return float(1.0 - near / energy.sum())
