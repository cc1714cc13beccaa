"""A fault is flagged from its onset (issue 24 §1): bursts, steps and channels inconsistent with each
other, on the measured damper test with the second test's fault appended (``fault_patterns.with_fault``)."""

import numpy as np
import pytest
from fault_patterns import with_fault

from aseismic.errors import InputError
from aseismic.io.records import read_tests
from aseismic.measure import faults as module
from aseismic.measure.faults import GUARD, ONSETS, clean_spans, fault_mask, find_faults

MOTION = ("x", "xdot", "f")


@pytest.fixture(scope="module")
def measured(ranran_csv):
    return read_tests(ranran_csv)["ranran_50"]


def faults_of(channels, fs):
    return find_faults(channels, fs, "faulty", commands=("v",), motion=MOTION)


def test_the_clean_measured_test_stays_clean_with_thresholds_two_or_three_times_as_strict(measured, monkeypatch):
    """The margins the module docstring states: the clean record has no onset with the burst and
    step thresholds halved and the flat and derivative ones a third as strict."""
    for name, value in (("BURST", module.BURST / 2), ("STEP_RANGE", module.STEP_RANGE / 2),
                        ("FLAT", module.FLAT * 3), ("DERIVATIVE", module.DERIVATIVE / 3)):
        monkeypatch.setattr(module, name, value)
    assert faults_of(measured.channels, measured.fs) == []


@pytest.mark.parametrize("classes, expected", [
    (("burst",), {("xdot", "burst")}),
    (("step",), {("x", "step")}),
    (("flat",), {("f", "inconsistent")}),
    (("derivative",), {("xdot", "inconsistent")}),
])
def test_each_onset_class_is_flagged_from_its_first_sample(measured, classes, expected):
    onset = int(3.0 * measured.fs)
    channels = with_fault(measured.channels, onset, classes)
    found = [f for f in faults_of(channels, measured.fs) if f.kind in ONSETS]
    assert expected <= {(f.channel, f.kind) for f in found}, [f.message() for f in found]
    guard = int(np.ceil(GUARD * measured.fs))
    first = min(found, key=lambda f: f.start)
    assert onset - guard - int(0.03 * measured.fs) <= first.start <= onset, first.message()  # from its first sample
    assert f"channel {first.channel!r}: {first.kind} from " in first.message() and first.test == "faulty"
    assert all(onset - guard - int(0.03 * measured.fs) <= f.start < onset + 250 for f in found)


def test_the_whole_fault_is_left_out_from_its_onset_to_its_end(measured):
    """Burst, step, the flat displacement under a swinging force, then the saturation: the stretch
    left out starts at or before the onset and runs to the end; before it the record is as it was."""
    onset = int(20.0 * measured.fs)
    channels = with_fault(measured.channels, onset)
    found = faults_of(channels, measured.fs)
    kinds = {(f.channel, f.kind) for f in found}
    assert {("xdot", "burst"), ("x", "step"), ("f", "inconsistent"), ("f", "saturated")} <= kinds, kinds
    size = channels["x"].size
    spans = clean_spans(fault_mask(found, size), int(0.1 * measured.fs))
    assert len(spans) == 1 and spans[0][0] == 0
    assert onset - int(0.03 * measured.fs) <= spans[0][1] <= onset
    assert min(f.start for f in found) == spans[0][1]


def test_a_fault_in_the_middle_leaves_the_record_on_either_side(measured):
    """The onset's 250 samples at 10 s, then the record again (the displacement back on its sensor)."""
    onset = int(10.0 * measured.fs)
    faulty = with_fault(measured.channels, onset, ("burst", "step", "flat"))
    channels = {name: np.concatenate([faulty[name][:onset + 250], measured.channels[name][onset + 250:]])
                for name in measured.channels}
    found = [f for f in faults_of(channels, measured.fs) if f.kind in ONSETS]
    spans = clean_spans(fault_mask(found, channels["x"].size), int(0.1 * measured.fs))
    assert len(spans) == 2 and spans[0][1] <= onset and spans[1][0] >= onset + 250
    assert spans[1][0] <= onset + 250 + int(0.35 * measured.fs)  # the running level forgets the step


def test_motion_must_name_three_channels(measured):
    with pytest.raises(InputError) as error:
        find_faults(measured.channels, measured.fs, motion=("x", "f"))
    assert error.value.field == "motion"
    assert find_faults(measured.channels, measured.fs, commands=("v",), motion=("x", None, "missing")) == []
