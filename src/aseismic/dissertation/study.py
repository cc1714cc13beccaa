"""The pattern every study of the dissertation follows, stated once.

A study is a module: its ``Options`` (a frozen dataclass of what a user may change, all defaulted)
and ``run(options, progress) -> StudyResult``. A study that computes several of the seed's tables
from one experiment (:class:`TableStudy`) also names them (``TABLES``) and computes any of them
(``run_tables``); its ``run`` is all of them. An experiment that several tables share runs once per
process (:func:`shared`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from aseismic.results import StudyResult

__all__ = ["Study", "TableStudy", "one_blas_thread", "result_name", "shared", "shared_experiment"]


@runtime_checkable
class Study(Protocol):
    """A study module: ``Options`` and ``run``.

    Examples
    --------
    >>> from aseismic.dissertation.chapter_2 import figure_2_1
    >>> isinstance(figure_2_1, Study)
    True
    """

    Options: type

    def run(self, options, progress: Callable[[str], None] | None = None) -> StudyResult:
        """The study's result for ``options``; ``progress`` is told each step as it starts."""


@runtime_checkable
class TableStudy(Study, Protocol):
    """A study of several tables from one experiment: ``TABLES`` (the seed's numbers, e.g. "5.2")
    and ``run_tables``; ``run(options, progress)`` is ``run_tables(TABLES, options, progress)``."""

    TABLES: Sequence[str]

    def run_tables(self, names: Sequence[str], options, progress: Callable[[str], None] | None = None
                   ) -> StudyResult:
        """The tables ``names`` (each one of ``TABLES``), named by :func:`result_name`."""


def result_name(chapter: str, names: Sequence[str]) -> str:
    """What a table study's result is called: ``table-<n>`` for one table, ``chapter-<chapter>`` for
    several.

    Parameters
    ----------
    chapter : str
        The chapter's number, e.g. ``"5"``.
    names : sequence of str
        The tables computed, e.g. ``("5.2",)``.

    Returns
    -------
    str
        The result's (and the ``reproduce`` target's) name.

    Examples
    --------
    >>> result_name("5", ["5.2"]), result_name("5", ["5.2", "5.3"])
    ('table-5.2', 'chapter-5')
    """
    return f"table-{names[0]}" if len(names) == 1 else f"chapter-{chapter}"


def one_blas_thread():
    """A context in which BLAS runs on one thread, so that a study's numbers are the same at every run.

    OpenBLAS on several threads sums in an order that depends on how its threads are scheduled: the
    same identification gave a realization differing in its third digit (one element of its A
    matrix, −0.12147 against −0.12167) from one run to the next, and chapter 6's authority search,
    at the loop-gain rule's knife edge, carried that into its controlled rows' fourth digit. On one
    thread every run is bit for bit the same, and on two cores no slower (the problems are small).

    Returns
    -------
    contextlib.AbstractContextManager
        :func:`aseismic._blas.single_threaded_blas`, imported here so that importing this module
        (and listing the studies) loads no scipy.

    Examples
    --------
    >>> from threadpoolctl import threadpool_info
    >>> with one_blas_thread():
    ...     {info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"}
    {1}
    """
    from aseismic._blas import single_threaded_blas

    return single_threaded_blas()


def shared(compute: Callable) -> Callable:
    """``compute(*key, progress=None)``, run once per process and ``key``: an experiment that several
    tables (and the tests) share.

    Parameters
    ----------
    compute : callable
        ``compute(*key, progress=None)``; ``key`` must be hashable.

    Returns
    -------
    callable
        The same call, computed the first time for each ``key`` (``progress`` is told only then),
        and the same object returned after; ``cache_clear()`` forgets every result.

    Examples
    --------
    >>> calls = []
    >>> @shared
    ... def experiment(progress=None):
    ...     calls.append(1)
    ...     return object()
    >>> experiment() is experiment(progress=print), len(calls)
    (True, 1)
    """
    results: dict = {}

    @functools.wraps(compute)
    def once(*key, progress: Callable[[str], None] | None = None):
        if key not in results:
            with one_blas_thread():
                results[key] = compute(*key, progress=progress)
        return results[key]

    once.cache_clear = results.clear
    return once


def shared_experiment(spec: Callable) -> Callable:
    """``result(progress=None)``: the experiment ``spec()`` describes, run once per process
    (:func:`shared`), the one run every table of its chapter and the tests read.

    Parameters
    ----------
    spec : callable
        ``spec() -> ExperimentSpec``, the chapter's procedure.

    Returns
    -------
    callable
        ``result(progress=None) -> ExperimentResult``: the same object at every call (``progress``,
        told each step as it starts, only the first time; ``result.cache_clear()`` forgets it).

    Examples
    --------
    >>> from aseismic.dissertation.chapter_4 import experiment
    >>> experiment.result.__name__
    'result'
    """

    @shared
    def result(progress: Callable[[str], None] | None = None):
        from aseismic.lab.experiment import run_experiment  # not at import: the registry lists studies fast

        return run_experiment(spec(), progress)

    result.__doc__ = f"The experiment of :func:`{spec.__module__}.spec`, run once per process (``progress``: " \
                     "told each step the first time only; ``result.cache_clear()`` forgets it)."
    return result

