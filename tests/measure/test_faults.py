"""Faults in measured records (issue 8): saturation, dropouts, spikes, records that stop early."""

from pathlib import Path

import numpy as np
import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.errors import InputError
from aseismic.io.records import read_tests, write_tests
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer
from aseismic.measure.faults import Screen, clean_spans, equal_lengths, fault_mask, find_faults

RANRAN = Path(__file__).resolve().parents[3] / "shared" / "data" / "mr-damper" / "ranran_50.csv"
OUTPUTS = ["x1", "a1", "a2", "a3", "f"]


@pytest.fixture(scope="module")
def record():
    plant = csi_bracing_plant(three_story_mr_benchmark())
    return shake_table_test(plant, "u", OUTPUTS, 60.0, 256.0, 1e-3, (0.0, 50.0), seed=3, name="command")


def faulty(record):
    """The record with a saturated a3 (2 s at +max), a dropout of f (1 s of zeros) and a spike in a1."""
    channels = {k: v.copy() for k, v in record.channels.items()}
    fs = record.fs
    a3 = channels["a3"]
    top = 1.2 * np.max(a3)
    a3[int(10 * fs):int(12 * fs)] = top
    a3[a3 > top] = top
    channels["f"][int(30 * fs):int(31 * fs)] = 0.0
    channels["a1"][int(45 * fs):int(45 * fs) + 2] = 8 * np.max(np.abs(channels["a1"]))
    return channels


def test_clean_records_have_no_faults(record):
    assert find_faults(record.channels, record.fs, record.name) == []
    for test in section_7_4_tests(preset("table-7.2"), duration=1.0).values():
        assert find_faults(test.channels, test.fs, test.name, commands=("v",)) == [], test.name


@pytest.mark.skipif(not RANRAN.is_file(), reason="shared data not present")
def test_the_measured_damper_record_is_clean():
    test = read_tests(RANRAN)["ranran_50"]
    assert find_faults(test.channels, test.fs, test.name, commands=("v",)) == []


def test_one_fault_per_stretch_naming_channel_and_time(record):
    faults = find_faults(faulty(record), record.fs, "command")
    kinds = {(f.channel, f.kind) for f in faults}
    assert kinds == {("a3", "saturated"), ("f", "dropout"), ("a1", "spike")}, [f.message() for f in faults]
    by_channel = {f.channel: f for f in faults}
    assert by_channel["a3"].span == pytest.approx((10.0, 12.0), abs=0.02)
    assert by_channel["f"].span == pytest.approx((30.0, 31.0), abs=0.02)
    assert by_channel["f"].samples == 256 and by_channel["a1"].samples == 2
    message = by_channel["a3"].message()
    assert "'a3'" in message and "saturated" in message and "10.000 s" in message and "samples" in message
    assert "\n" not in message


def test_nan_dropouts_and_a_record_that_stops(record):
    channels = {k: v.copy() for k, v in record.channels.items()}
    channels["a2"][1000:1003] = np.nan
    faults = find_faults(channels, record.fs, "t")
    assert [(f.channel, f.kind, f.start, f.stop) for f in faults] == [("a2", "dropout", 1000, 1003)]
    stopped = {k: np.concatenate([v[:5000], np.full(300, v[4999])]) for k, v in record.channels.items()}
    faults = find_faults(stopped, record.fs, "t")
    assert [(f.channel, f.kind, f.start) for f in faults] == [("*", "stops early", 4999)]  # the held value
    cut, short = equal_lengths({"a": np.ones(10), "b": np.ones(7)}, 10.0, "t")
    assert {k: v.size for k, v in cut.items()} == {"a": 7, "b": 7}
    assert [(f.channel, f.kind, f.start, f.stop) for f in short] == [("b", "stops early", 7, 10)]


def test_masks_spans_and_errors(record):
    faults = find_faults(faulty(record), record.fs, "command")
    mask = fault_mask(faults, len(record), channels=["a3"])
    assert mask.sum() == next(f for f in faults if f.channel == "a3").samples
    spans = clean_spans(fault_mask(faults, len(record)), 100)
    assert len(spans) == 4 and spans[0][0] == 0
    with pytest.raises(InputError) as error:
        find_faults({"a": np.ones(10)}, -1.0)
    assert error.value.field == "fs"
    with pytest.raises(InputError):
        fault_mask(["not a fault"], 10)


def test_the_estimate_leaves_the_faults_out(record, tmp_path):
    """A record with the three faults, read through the screen: the estimate that leaves them
    out is close to the clean record's; the one that keeps them is not."""
    channels = faulty(record)
    channels["a2"][2000:2003] = np.nan  # a NaN dropout that the file keeps
    path = tmp_path / "faulty.h5"
    import h5py

    with h5py.File(path, "w") as file:
        group = file.create_group("tests/command")
        group.attrs["fs"], group.attrs["excited"] = record.fs, "u"
        for key, values in channels.items():
            group.create_dataset(key, data=values)
    with pytest.raises(InputError) as error:
        read_tests(path)  # without a screen NaN is an error, as before
    assert error.value.field == "data" and "tests.command.a2" in error.value.message  # the file's key, then where
    screen = Screen()
    test = read_tests(path, screen)["command"]
    assert {(f.channel, f.kind) for f in screen.faults["command"]} == {
        ("a3", "saturated"), ("f", "dropout"), ("a1", "spike"), ("a2", "dropout")}
    clean = estimate_transfer(record, OUTPUTS, averages=6)
    kept = estimate_transfer(test, OUTPUTS, averages=6)
    left_out = estimate_transfer(test, OUTPUTS, averages=6, exclude=fault_mask(screen.faults["command"], len(test)))
    assert left_out.averages < clean.averages
    band = (clean.frequency > 2) & (clean.frequency < 30)

    def worst(estimate):
        return float(np.max(np.abs(np.log(np.abs(estimate.response[:, band] / clean.response[:, band])))))

    assert worst(left_out) < 0.5 * worst(kept)
    write_tests(tmp_path / "ok.h5", [record])
    assert Screen() is not None and read_tests(tmp_path / "ok.h5", Screen())["command"].channels.keys() == \
        record.channels.keys()
