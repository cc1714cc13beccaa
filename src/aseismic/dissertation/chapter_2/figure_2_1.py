"""Seed Fig. 2.1: the effect of quantization on a sinusoid (values rounded to ten levels).

Data: the rms quantization error beside its uniform-noise value ``q / sqrt(12)``, and the dynamic
ranges of 8-, 12- and 16-bit converters (48, 72, 96 dB in the seed's section 2.1.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aseismic.measure import dynamic_range_db, quantize
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, StudyResult


@dataclass(frozen=True)
class Options:
    """A sinusoid of ``frequency`` (Hz), unit amplitude, over ``duration`` s, quantized to ``levels``
    over ±``full_scale``."""

    frequency: float = 1.0
    duration: float = 2.0
    levels: int = 10
    full_scale: float = 1.0
    samples: int = 2000


def run(options: Options = Options(), progress=None) -> StudyResult:
    time = np.linspace(0.0, options.duration, options.samples)
    signal = np.sin(2 * math.pi * options.frequency * time)
    quantized = quantize(signal, options.full_scale, levels=options.levels)
    step = 2 * options.full_scale / options.levels
    figure = FigureSpec(f"Fig. 2.1: the effect of quantization ({options.levels} levels)", [
        Panel("signal", [Curve("actual", time, signal, ":"), Curve("quantized", time, quantized, "-")]),
        Panel("error", [Curve("quantized - actual", time, quantized - signal, "-")]),
    ])
    data = {
        "levels": options.levels,
        "step": step,
        "rms_error": float(np.sqrt(np.mean((quantized - signal) ** 2))),
        "rms_error_uniform_model": step / math.sqrt(12),
        "dynamic_range_db": {f"{bits} bits": dynamic_range_db(bits) for bits in (8, 12, 16)},
    }
    return StudyResult(name="figure-2.1", figures={"figure-2.1": figure}, data=data,
                       provenance=provenance(frequency_hz=options.frequency, levels=options.levels))
