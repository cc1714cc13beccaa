"""The registry of ``reproduce`` targets: built from the chapters' registrations, each entry's module
a study of the one pattern (:mod:`aseismic.dissertation.study`)."""

import pytest

from aseismic.dissertation.registry import KINDS, REPRODUCIBLE, everything
from aseismic.dissertation.study import Study, TableStudy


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
