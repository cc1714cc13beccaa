"""The drive signals of the identification tests (issue 25): what the rig's tests play, written
for a real table or actuator controller."""

import numpy as np
import pytest
import scipy.signal

from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
from aseismic.errors import InputError
from aseismic.io import read_drive, write_drive
from aseismic.lab.records import identification_drive, identification_test
from aseismic.measured import Drive

TEST = dict(rms=0.01, band=(0.0, 100.0), duration=16.0, fs=512.0)


def band_coherence(drive: Drive, record, channel: str) -> float:
    """Mean coherence of the drive (decimated to the record's rate) with a recorded channel below 80 Hz."""
    values = drive.values[::int(round(drive.fs / record.fs))]
    frequency, coherence = scipy.signal.coherence(values, record[channel], fs=record.fs, nperseg=512)
    return float(np.mean(coherence[(frequency > 2.0) & (frequency < 80.0)]))


def test_the_command_tests_drive_is_what_the_test_played():
    rig = notre_dame_bracing()
    record = identification_test(rig, "u", seed=5, **TEST)
    played = identification_drive(rig, "u", seed=5, **TEST)
    assert played.unit == "V" and played.fs == 4 * TEST["fs"] and played.values.size == 4 * len(record)
    assert band_coherence(played, record, "u") > 0.99
    assert band_coherence(identification_drive(rig, "u", seed=6, **TEST), record, "u") < 0.2  # another seed


def test_the_ground_tests_drive_is_the_tables_command_and_round_trips_as_text(tmp_path):
    rig = notre_dame_bracing()
    test = {**TEST, "rms": 0.5}
    record = identification_test(rig, "xg_dd", seed=2, **test)
    played = identification_drive(rig, "xg_dd", seed=2, **test)
    assert played.signal == "table displacement command" and played.unit == "m"
    # the measured table follows its command, less where the specimen loads it (its resonances; 0.91)
    assert band_coherence(played, record, "xg_dd") > 0.85
    assert band_coherence(identification_drive(rig, "xg_dd", seed=3, **test), record, "xg_dd") < 0.2
    path = write_drive(tmp_path / "ground.txt", played)
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# aseismic drive signal") and "fs: 2048.0 Hz" in lines[4] and lines[7] == "value"
    back = read_drive(path)
    np.testing.assert_array_equal(back.values, played.values)
    assert (back.test, back.fs, back.unit) == (played.test, played.fs, played.unit)


def test_bad_drives_are_refused(tmp_path):
    with pytest.raises(InputError) as error:
        Drive("t", "table", "m", 0.0, [0.0, 1.0])
    assert error.value.field == "drive.fs"
    with pytest.raises(InputError) as error:
        identification_drive(notre_dame_bracing(), "x1", seed=1, **TEST)
    assert error.value.field == "excited"
    (tmp_path / "drive.txt").write_text("# test: t\nvalue\n1\n2\n")
    with pytest.raises(InputError, match="lacks"):
        read_drive(tmp_path / "drive.txt")
