"""Damper parameter sets by name: the registry :data:`~aseismic.presets.DAMPER_MODELS`, filled by the
packages that register presets (:mod:`aseismic.presets`)."""

from __future__ import annotations

from aseismic.devices.models import DamperModel
from aseismic.presets import DAMPER_MODELS

__all__ = ["DAMPER_MODELS", "preset"]


def preset(name: str) -> DamperModel:
    """The damper parameter set registered as ``name`` (case and spaces ignored).

    Parameters
    ----------
    name : str
        A name of :data:`DAMPER_MODELS`.

    Returns
    -------
    DamperModel
        The parameter set (SI).

    Raises
    ------
    InputError
        ``name`` is not registered (field ``preset``; the message lists the names).

    Examples
    --------
    >>> preset("no-such-damper")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    aseismic.errors.InputError: preset: unknown damper model preset 'no-such-damper'; choose from [...]
    """
    return DAMPER_MODELS.get(name, field="preset")
