"""Ground motions: records (loading, scaling, time compression), the El Centro record, white noise,
the Kanai–Tajimi filter.

Accelerations are in m/s², times in s. Every record is an immutable
:class:`~aseismic.excitation.records.GroundMotion` carrying its provenance.
"""

from aseismic.excitation.kanai_tajimi import kanai_tajimi, kanai_tajimi_spectrum
from aseismic.excitation.load import load_record
from aseismic.excitation.noise import band_limited_white_noise
from aseismic.excitation.records import GroundMotion, el_centro

__all__ = ["GroundMotion", "band_limited_white_noise", "el_centro", "kanai_tajimi", "kanai_tajimi_spectrum",
           "load_record"]
