"""Provenance recorded with every study result."""

from __future__ import annotations

import platform

import numpy as np

import aseismic
from aseismic.excitation import GroundMotion


def provenance(excitation: GroundMotion, **settings) -> dict:
    """Package version, record and its provenance, and the study's settings."""
    return {
        "package": "aseismic",
        "version": aseismic.__version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "record": excitation.name,
        "record_provenance": _plain(excitation.provenance),
        "record_dt": excitation.dt,
        "record_samples": len(excitation.acceleration),
        **settings,
    }


def _plain(value):
    if isinstance(value, dict) or hasattr(value, "items"):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
