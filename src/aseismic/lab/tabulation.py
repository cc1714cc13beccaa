"""How an experiment's result becomes tables, by the kind of rig it ran on.

``aseismic experiment`` runs any :class:`~aseismic.lab.experiment.ExperimentSpec`; what it reports
depends on the rig: a tendon rig's tables are not a mass driver's or a bracing's. A package that
defines such tables registers one function per kind of rig (:func:`register_tables`; importing
:mod:`aseismic.dissertation.experiments` registers the seed's), and :func:`tabulate` looks it up.
"""

from __future__ import annotations

from collections.abc import Callable

from aseismic.errors import InputError
from aseismic.lab.experiment import ExperimentResult
from aseismic.lab.rig import Rig
from aseismic.results import StudyResult

__all__ = ["RIG_KINDS", "register_tables", "rig_kind", "tabulate"]

RIG_KINDS = ("bracing", "tendons", "mass-driver")
"""How a rig's actuator acts on its frame: an active bracing, tendons, a mass driver."""

_TABULATIONS: dict[str, Callable[[ExperimentResult], StudyResult]] = {}


def rig_kind(rig: Rig) -> str:
    """The kind of ``rig``: one of :data:`RIG_KINDS`.

    Parameters
    ----------
    rig : Rig
        Any rig of the laboratory.

    Returns
    -------
    str
        ``"tendons"`` with tendons, ``"mass-driver"`` with a mass driver, else ``"bracing"``.

    Examples
    --------
    >>> from aseismic.lab.presets import notre_dame_bracing
    >>> rig_kind(notre_dame_bracing())
    'bracing'
    """
    if rig.tendons is not None:
        return "tendons"
    return "mass-driver" if rig.mass_driver is not None else "bracing"


def register_tables(kind: str, tables: Callable[[ExperimentResult], StudyResult]) -> None:
    """Make ``tables`` what :func:`tabulate` gives for an experiment on a rig of ``kind`` (replacing
    any registered before).

    Parameters
    ----------
    kind : str
        One of :data:`RIG_KINDS`.
    tables : callable
        ``tables(found)``: the :class:`~aseismic.results.StudyResult` of an experiment's result.

    Raises
    ------
    InputError
        ``kind`` is not one of :data:`RIG_KINDS`.

    Examples
    --------
    >>> register_tables("crane", lambda found: None)
    Traceback (most recent call last):
    ...
    aseismic.errors.InputError: kind: must be one of ['bracing', 'tendons', 'mass-driver'], got 'crane'
    """
    if kind not in RIG_KINDS:
        raise InputError(f"must be one of {list(RIG_KINDS)}, got {kind!r}", field="kind")
    _TABULATIONS[kind] = tables


def tabulate(found: ExperimentResult) -> StudyResult:
    """The tables registered for the kind of rig ``found`` ran on, of ``found``.

    Parameters
    ----------
    found : ExperimentResult
        A run of :func:`~aseismic.lab.experiment.run_experiment`.

    Returns
    -------
    StudyResult
        Its tables, figures and checks.

    Raises
    ------
    InputError
        No tables are registered for the rig's kind (the field is ``rig``).
    """
    kind = rig_kind(found.spec.rig)
    if kind not in _TABULATIONS:
        raise InputError(f"no tables are registered for a {kind} rig (lab.tabulation.register_tables)", field="rig")
    return _TABULATIONS[kind](found)
