"""The dissertation's rigs' SOURCES tell where each number comes from (issue 21, the rule): a calibrated number names
its printed target, an assumed one its physical basis, and a value a search or a fit set is tagged
calibrated, never assumed or computed."""

import re

import pytest

from aseismic.dissertation.chapter_4.rig import SOURCES as CHAPTER_4
from aseismic.dissertation.chapter_5 import rig as nceer
from aseismic.dissertation.chapter_6.rig import SOURCES as CHAPTER_6
from aseismic.dissertation.chapter_9 import tables as chapter_9
from aseismic.dissertation.chapter_9.rig import SOURCES as CHAPTER_9
from aseismic.units import CM

TAGS = ("printed", "computed", "assumed", "calibrated", "as", "unused")
SEED_PLACE = re.compile(r"\b(L\d{3,4}|Table \d+\.\d+|eq\. \d|Example \d|Fig\. \d)")
NUMBER = re.compile(r"\d")
WORD = re.compile(r"[^\W\d_]{3,}")
SOURCES = {**CHAPTER_4, **nceer.SOURCES, **CHAPTER_6, **CHAPTER_9}
ENTRIES = [(rig, name, text) for rig, entries in SOURCES.items() for name, text in entries.items()]


def tag(text):
    return re.match(r"(\w+)[: ]", text).group(1)


@pytest.mark.parametrize(("rig", "name", "text"), ENTRIES, ids=[f"{r}:{n}" for r, n, _ in ENTRIES])
def test_every_entry_has_a_tag_and_what_its_tag_asks(rig, name, text):
    kind = tag(text)
    assert kind in TAGS, text
    if kind in ("printed", "calibrated"):  # the printed value, or the printed target
        assert SEED_PLACE.search(text) and NUMBER.search(text), text
    if kind == "assumed":  # a value is not a basis: the text says why
        assert len(WORD.findall(text)) >= 4, text
    if kind == "as":
        other = text.split(",")[0].removeprefix("as ").split(":")[0]
        assert other in SOURCES or other in SOURCES[rig], text


def test_what_the_nceer_search_and_fit_set_is_tagged_calibrated():
    tendon = SOURCES["nceer-tendon"]
    for name in (*nceer.START, *nceer.FIXED, "actuator.position_feedback"):
        assert tag(tendon[name]) == "calibrated", name
    assert tag(SOURCES["notre-dame-amd"]["actuator.position_feedback"]) == "calibrated"


def test_chapter_9s_five_calibrated_numbers_are_listed_with_their_targets():
    damper = SOURCES["notre-dame-damper"]
    for design in chapter_9.DESIGNS:
        text = damper[f"design.{design.name.removeprefix('Clipped-opt. ')}.control_weight"]
        assert tag(text) == "calibrated" and f"{design.peak_force:g} N" in text
    text = damper["random.spectrum_exponent"]
    assert tag(text) == "calibrated" and f"{chapter_9.UNCONTROLLED_X3 / CM:g} cm" in text
