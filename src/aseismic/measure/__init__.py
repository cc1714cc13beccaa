"""Measurement: data-acquisition effects (quantization, anti-aliasing, sampling, multiplexing)
and transfer-function estimation (the H1 estimate of the seed's eqs. 2.1-2.9). Signals and spectra
only: the tests that make measured-looking records from known models are in :mod:`aseismic.lab`."""

from aseismic.measure.acquisition import (
    AntiAliasFilter,
    acquire,
    dynamic_range_db,
    multiplex_phase_bias,
    quantize,
)
from aseismic.measure.transfer import (
    HOLDS,
    FrequencyResponse,
    estimate_transfer,
    hold_factor,
    segment_length,
    without_hold,
)

__all__ = [
    "HOLDS",
    "AntiAliasFilter",
    "FrequencyResponse",
    "acquire",
    "dynamic_range_db",
    "estimate_transfer",
    "hold_factor",
    "multiplex_phase_bias",
    "quantize",
    "segment_length",
    "without_hold",
]
