"""Identification from measured data. For now: the error norms of the seed's eqs. 7.12-7.16."""

from aseismic.identify.error_norms import ErrorNorms, error_norms

__all__ = ["ErrorNorms", "error_norms"]
