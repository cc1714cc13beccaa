"""Measurement: data-acquisition effects (quantization, anti-aliasing, sampling, multiplexing)
and transfer-function estimation (the H1 estimate of the seed's eqs. 2.1-2.9), plus the virtual
shake-table test that makes measured-looking records from a known linear model."""

from aseismic.measure.acquisition import (
    AntiAliasFilter,
    acquire,
    dynamic_range_db,
    multiplex_phase_bias,
    quantize,
)
from aseismic.measure.testbed import csi_bracing_plant, periodic_response, shake_table_test
from aseismic.measure.transfer import FrequencyResponse, estimate_transfer, segment_length

__all__ = [
    "AntiAliasFilter",
    "FrequencyResponse",
    "acquire",
    "csi_bracing_plant",
    "dynamic_range_db",
    "estimate_transfer",
    "multiplex_phase_bias",
    "periodic_response",
    "quantize",
    "segment_length",
    "shake_table_test",
]
