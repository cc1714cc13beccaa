"""Provenance recorded with every study and workflow result: what made it, from what, how.

>>> details = provenance(frequency_hz=2.0)
>>> details["package"], details["frequency_hz"]
('aseismic', 2.0)
"""

from __future__ import annotations

import platform

import numpy as np

import aseismic


def provenance(record=None, **settings) -> dict:
    """Package version, Python and numpy versions; the ground-motion ``record`` (a
    :class:`~aseismic.excitation.GroundMotion`: name, its own provenance, dt, samples) when the
    result was driven by one; then the result's ``settings`` (inputs, seeds, options)."""
    details = {
        "package": "aseismic",
        "version": aseismic.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
    }
    if record is not None:
        details.update(record=record.name, record_provenance=_plain(record.provenance), record_dt=record.dt,
                       record_samples=len(record.acceleration))
    return {**details, **settings}


def _plain(value):
    if isinstance(value, dict) or hasattr(value, "items"):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
