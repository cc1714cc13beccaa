"""How an experiment's result becomes tables, by the kind of rig it ran on.

``aseismic experiment`` runs any :class:`~aseismic.lab.experiment.ExperimentSpec`; what it reports
depends on the rig: a tendon rig's tables are not a mass driver's or a bracing's. A package that
defines such tables registers one function per kind of rig (:func:`register_tables`), and :func:`tabulate` looks it up.
An experiment on a laboratory's records (no rig) is tabulated by the kind its spec names, where
the tables were registered as computable from the records alone (:func:`tables_need_rig`).
"""

from __future__ import annotations

from collections.abc import Callable

from aseismic.errors import InputError
from aseismic.lab.experiment import ExperimentResult
from aseismic.lab.rig import Rig
from aseismic.results import StudyResult

__all__ = ["RIG_KINDS", "register_tables", "rig_kind", "tables_need_rig", "tabulate"]

RIG_KINDS = ("bracing", "tendons", "mass-driver")
"""How a rig's actuator acts on its frame: an active bracing, tendons, a mass driver."""

_TABULATIONS: dict[str, Callable[[ExperimentResult], StudyResult]] = {}
_NEED_RIG: set[str] = set()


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
    >>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
    >>> rig_kind(notre_dame_bracing())
    'bracing'
    """
    if rig.tendons is not None:
        return "tendons"
    return "mass-driver" if rig.mass_driver is not None else "bracing"


def register_tables(kind: str, tables: Callable[[ExperimentResult], StudyResult], needs_rig: bool = False) -> None:
    """Make ``tables`` what :func:`tabulate` gives for an experiment on a rig of ``kind`` (replacing
    any registered before).

    Parameters
    ----------
    kind : str
        One of :data:`RIG_KINDS`.
    tables : callable
        ``tables(found)``: the :class:`~aseismic.results.StudyResult` of an experiment's result.
    needs_rig : bool, optional
        The tables compute on the rig itself (its poles, further tests): an experiment on a
        laboratory's records (``found.rig`` None) cannot have them.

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
    _TABULATIONS[_known(kind)] = tables
    (_NEED_RIG.add if needs_rig else _NEED_RIG.discard)(kind)


def tables_need_rig(kind: str) -> bool:
    """Whether the tables registered for ``kind`` compute on the rig itself, so that an experiment
    on a laboratory's records cannot have them.

    Parameters
    ----------
    kind : str
        One of :data:`RIG_KINDS`.

    Returns
    -------
    bool

    Raises
    ------
    InputError
        ``kind`` is not one of :data:`RIG_KINDS`.

    Examples
    --------
    >>> import aseismic.dissertation.experiments  # registers the seed's tables
    >>> tables_need_rig("bracing"), tables_need_rig("tendons")
    (False, True)
    """
    return _known(kind) in _NEED_RIG


def _known(kind: str) -> str:
    if kind not in RIG_KINDS:
        raise InputError(f"must be one of {list(RIG_KINDS)}, got {kind!r}", field="kind")
    return kind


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
        No tables are registered for the rig's kind (the field is ``rig``), or they need the rig
        and ``found`` ran on records (the field is ``kind``).
    """
    kind = found.spec.kind if found.spec.rig is None else rig_kind(found.spec.rig)
    if kind not in _TABULATIONS:
        raise InputError(f"no tables are registered for a {kind} rig (lab.tabulation.register_tables)", field="rig")
    if found.rig is None and kind in _NEED_RIG:
        raise InputError(f"the {kind} rig's tables compute on the rig itself; run the experiment on the rig",
                         field="kind")
    return _TABULATIONS[kind](found)
