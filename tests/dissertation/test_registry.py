"""The registry of ``reproduce`` targets: built from the chapters' registrations, each entry's module
a study of the one pattern (:mod:`aseismic.dissertation.study`)."""

import pytest
from threadpoolctl import threadpool_info

from aseismic.dissertation.registry import KINDS, REPRODUCIBLE, Reproducible, everything
from aseismic.dissertation.study import Study, TableStudy, shared


@pytest.mark.parametrize("name", sorted(REPRODUCIBLE))
def test_every_target_is_a_study_of_the_pattern(name):
    entry = REPRODUCIBLE[name]
    study = entry.study()
    assert isinstance(study, Study)
    if entry.table is not None:
        assert isinstance(study, TableStudy) and entry.table in study.TABLES


def test_targets_are_listed_by_kind():
    kinds = [entry.kind for entry in REPRODUCIBLE.values()]
    assert kinds == sorted(kinds, key=KINDS.index)


def test_every_study_is_run_once_by_all():
    modules = [entry.module for entry in everything()]
    assert len(modules) == len(set(modules)) == len({entry.module for entry in REPRODUCIBLE.values()})


def _blas_threads() -> set[int]:
    return {info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"}


def test_studies_and_shared_experiments_run_on_one_blas_thread(monkeypatch):
    """OpenBLAS's threads sum in a schedule-dependent order; a study's numbers must not depend on it."""
    seen = []

    class Module:
        @staticmethod
        def run(options, progress=None):
            seen.append(_blas_threads())

    monkeypatch.setattr(Reproducible, "study", lambda self: Module)
    REPRODUCIBLE["figure-2.1"].run(None)

    @shared
    def experiment(progress=None):
        return _blas_threads()

    assert seen == [{1}] and experiment() == {1}
