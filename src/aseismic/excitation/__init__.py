"""Ground motions: records (loading, scaling, time compression), the El Centro record, white noise.

Accelerations are in m/s², times in s. Every record is an immutable
:class:`~aseismic.excitation.records.GroundMotion` carrying its provenance.
"""

from aseismic.excitation.load import load_record
from aseismic.excitation.noise import band_limited_white_noise
from aseismic.excitation.records import GroundMotion, el_centro

__all__ = ["GroundMotion", "el_centro", "load_record", "band_limited_white_noise"]
