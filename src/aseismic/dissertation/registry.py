"""The seed results ``aseismic reproduce`` knows, by name, as each chapter registers them.

Each chapter's package registers its studies (:func:`register`) when :mod:`aseismic.dissertation`
is imported; an entry names its study module and imports it only when run, so listing the targets,
``--help`` and a mistyped target answer without loading the numerical stack. ``--list`` shows the
figures first, then the experiments on the virtual laboratory, the simulations, the design studies
(:data:`KINDS`), each kind in the order its chapters registered them.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from aseismic.dissertation.study import Study, one_blas_thread
from aseismic.errors import InputError

__all__ = ["ALL", "KINDS", "REPRODUCIBLE", "Reproducible", "everything", "register", "reproducible"]

KINDS = ("figure", "experiment", "simulation", "design")
"""What a target reproduces: a figure; an experiment on the virtual laboratory; a simulation of a
model in time; controllers designed on a model and compared by their rms responses."""


@dataclass(frozen=True)
class Reproducible:
    """One ``reproduce`` target: the study in ``module`` (a module path under
    :mod:`aseismic.dissertation`), or one ``table`` of a :class:`~aseismic.dissertation.study.TableStudy`.

    ``takes_record``: whether ``reproduce --record`` applies (``Options(record=...)``);
    ``takes_taft``: whether ``reproduce --taft`` applies (``Options(taft=...)``)."""

    name: str
    description: str
    module: str
    kind: str
    table: str | None = None
    takes_record: bool = False
    takes_taft: bool = False

    def study(self) -> Study:
        """The study module (imported on first use)."""
        return importlib.import_module(f"aseismic.dissertation.{self.module}")

    def options(self, **values):
        """The study's Options with ``values`` set."""
        return self.study().Options(**values)

    def run(self, options, progress=None):
        """The StudyResult of the study (of its one table, for a table entry), on one BLAS thread
        (:func:`~aseismic.dissertation.study.one_blas_thread`)."""
        study = self.study()
        with one_blas_thread():
            if self.table is None:
                return study.run(options, progress)
            return study.run_tables((self.table,), options, progress)


_REGISTERED: list[Reproducible] = []


def register(name: str, description: str, module: str, *, kind: str, table: str | None = None,
             takes_record: bool = False, takes_taft: bool = False) -> None:
    """Make ``name`` a ``reproduce`` target.

    Parameters
    ----------
    name : str
        The target, e.g. ``"table-5.2"``; unique.
    description : str
        What ``reproduce --list`` says of it.
    module : str
        The study's module under :mod:`aseismic.dissertation`, e.g. ``"chapter_5.tables"``.
    kind : str
        One of :data:`KINDS`.
    table : str, optional
        One table of a table study (``"5.2"``); None for the whole study.
    takes_record, takes_taft : bool
        Whether ``--record`` (``--taft``) applies.

    Raises
    ------
    InputError
        ``name`` is registered already, or ``kind`` is not one of :data:`KINDS`.

    Examples
    --------
    >>> register("figure-2.1", "again", "chapter_2.figure_2_1", kind="figure")
    Traceback (most recent call last):
    ...
    aseismic.errors.InputError: name: 'figure-2.1' is registered already
    """
    if any(entry.name == name for entry in _REGISTERED):
        raise InputError(f"{name!r} is registered already", field="name")
    if kind not in KINDS:
        raise InputError(f"must be one of {list(KINDS)}, got {kind!r}", field="kind")
    _REGISTERED.append(Reproducible(name, description, module, kind, table, takes_record, takes_taft))
    REPRODUCIBLE.clear()
    REPRODUCIBLE.update((entry.name, entry) for kind in KINDS for entry in _REGISTERED if entry.kind == kind)


REPRODUCIBLE: dict[str, Reproducible] = {}
"""Every target by name, in ``--list`` order."""
ALL = "all"  # ``reproduce all``: every target once (see everything)


def everything() -> list[Reproducible]:
    """What ``reproduce all`` runs: every target once. A table entry (``table-3.4``) is left out when
    its study has a whole entry (``chapter-3``), which computes the same table with the rest."""
    entries = list(REPRODUCIBLE.values())
    whole = {entry.module for entry in entries if entry.table is None}
    return [entry for entry in entries if entry.table is None or entry.module not in whole]


def reproducible(name: str) -> Reproducible:
    """The target ``name``.

    Raises
    ------
    InputError
        No such target (the field is ``target``).
    """
    if name not in REPRODUCIBLE:
        raise InputError(f"unknown target {name!r}; `aseismic reproduce --list` lists {sorted(REPRODUCIBLE)}",
                         field="target")
    return REPRODUCIBLE[name]
