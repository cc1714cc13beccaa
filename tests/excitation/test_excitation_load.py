"""load_record: plain text and PEER NGA AT2 files, units, and every refusal naming its field."""

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aseismic.errors import InputError
from aseismic.excitation import load_record
from aseismic.units import G

# ---------------------------------------------------------------- plain text


def write(tmp_path, text, name="rec.txt"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "units, factor", [("g", G), ("m/s2", 1.0), ("cm/s2", 0.01), ("cm/s²", 0.01), ("G", G)]
)
def test_text_units(tmp_path, units, factor):
    path = write(tmp_path, "1.5 -2\n0.25\n")
    record = load_record(path, dt=0.02, units=units)
    np.testing.assert_allclose(record.acceleration, np.array([1.5, -2.0, 0.25]) * factor)
    assert record.dt == 0.02
    assert record.name == "rec"
    assert record.provenance["units_in_file"] == units
    assert record.provenance["format"] == "text"


def test_text_comments_blank_lines_commas_and_name(tmp_path):
    path = write(tmp_path, "# header\n\n  1 2 3   # trailing note\n#\n4,5\n\n", name="motion.dat")
    record = load_record(path, dt=0.1, units="m/s2", name="my record")
    np.testing.assert_array_equal(record.acceleration, [1, 2, 3, 4, 5])
    assert record.name == "my record"
    assert record.provenance["source"] == str(path.resolve())


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.lists(st.floats(-10, 10), max_size=9), min_size=1, max_size=15),
    st.sampled_from(["", "# note", "   "]),
)
def test_text_any_values_per_line(rows, filler):
    if not any(rows):
        rows = rows + [[0.5]]
    lines = []
    for row in rows:
        lines.append("  ".join(repr(v) for v in row))
        lines.append(filler)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "h.txt"
        path.write_text("\n".join(lines))
        record = load_record(path, dt=0.01, units="m/s2")
    np.testing.assert_array_equal(record.acceleration, [v for row in rows for v in row])


@pytest.mark.parametrize(
    "text, options, field, words",
    [
        ("1 2 3", {"units": "g"}, "dt", "required"),
        ("1 2 3", {"dt": 0.01}, "units", "required"),
        ("1 2 3", {"dt": 0.0, "units": "g"}, "dt", "> 0"),
        ("1 2 3", {"dt": -1, "units": "g"}, "dt", "> 0"),
        ("1 2 3", {"dt": 0.01, "units": "ft/s2"}, "units", "unknown"),
        ("1 2 3", {"dt": 0.01, "units": 9.81}, "units", "unit name"),
        ("1 2 3", {"dt": 0.01, "units": "g", "format": "csv"}, "format", "unknown"),
        ("1 2\n3 4\n5 x6\n", {"dt": 0.01, "units": "g"}, "record", "line 3"),
        ("1 2\n3 nan\n", {"dt": 0.01, "units": "g"}, "record", "line 2"),
        ("1 2\n\n-inf\n", {"dt": 0.01, "units": "g"}, "record", "line 3"),
        ("", {"dt": 0.01, "units": "g"}, "record", "no values"),
        ("# only\n# comments\n\n", {"dt": 0.01, "units": "g"}, "record", "no values"),
    ],
)
def test_text_refusals(tmp_path, text, options, field, words):
    with pytest.raises(InputError) as error:
        load_record(write(tmp_path, text), **options)
    assert error.value.field == field
    assert words in str(error.value)


@pytest.mark.parametrize("path", ["missing.txt", "folder", 42])
def test_missing_file(tmp_path, path):
    (tmp_path / "folder").mkdir()
    with pytest.raises(InputError) as error:
        load_record(tmp_path / path if isinstance(path, str) else path, dt=0.01, units="g")
    assert error.value.field == "record"


def test_undecodable_file(tmp_path):
    path = tmp_path / "binary.txt"
    path.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(InputError) as error:
        load_record(path, dt=0.01, units="g")
    assert error.value.field == "record"


def test_peknold_file(peknold_path):
    record = load_record(peknold_path, dt=0.02, units="g")
    header = peknold_path.read_text().splitlines()[1]
    assert "1559 points" in header
    # The file holds 195 full rows of 8 (8F10.5): 1560 values, one more than its header says; the
    # last two are 0.00000, so the extra one is the zero that pads the last row.
    assert len(record) == 1560
    assert record.acceleration[-1] == 0.0
    assert record.dt == 0.02
    assert record.duration == pytest.approx(31.18)
    assert record.peak / G == pytest.approx(0.31882)
    assert record.peak_time == pytest.approx(2.02)
    assert record.name == "elcentro_peknold"


# ---------------------------------------------------------------- AT2


def rounded(values):
    return np.array([float(f"{v:15.7E}") for v in values])


@pytest.mark.parametrize("count", [1, 4, 5, 6, 20, 23, 1003])
def test_at2_round_trip(write_at2, count):
    values = np.sin(np.arange(count) * 0.37) * 0.3
    record = load_record(write_at2(values, dt=0.005))
    assert len(record) == count
    np.testing.assert_allclose(record.acceleration, rounded(values) * G, rtol=1e-15)
    assert record.dt == 0.005
    assert record.name == "rec"
    assert record.provenance["format"] == "at2"
    assert record.provenance["units_in_file"] == "g"
    assert record.provenance["npts_in_file"] == count


@pytest.mark.parametrize("count", [23, 20, 6, 5])
def test_at2_last_line_of_values_is_read(write_at2, count):
    # A reader that skips the last line (quakeio 0.1.21's read_nga did: genfromtxt skip_footer=1)
    # would keep 20, 15, 5 and 0 of these samples; ours keeps all, and corrects nothing.
    values = np.arange(1, count + 1) * 1e-3
    record = load_record(write_at2(values))
    np.testing.assert_allclose(record.acceleration, values * G, rtol=1e-15)
    assert record.acceleration[-1] == pytest.approx(count * 1e-3 * G, rel=1e-15)
    assert record.provenance["corrections"] == ()


def test_at2_header_without_a_space_after_dt(write_at2):
    path = write_at2([0.1, 0.2, 0.3], dt=0.02)
    path.write_text(path.read_text().replace("DT= ", "DT="))
    record = load_record(path)
    assert record.dt == 0.02
    assert len(record) == 3
    assert record.provenance["corrections"] == ()


def test_at2_format_from_extension_or_argument(write_at2):
    values = [0.1, -0.2, 0.3]
    lower = load_record(write_at2(values, name="a.at2"))
    named = load_record(write_at2(values, name="a.dat"), format="at2")
    np.testing.assert_array_equal(lower.acceleration, named.acceleration)
    assert lower.dt == named.dt == 0.01
    with pytest.raises(InputError) as error:  # a .dat file is text by default, needing dt and units
        load_record(write_at2(values, name="b.dat"))
    assert error.value.field == "dt"


def test_at2_dt_override_is_recorded(write_at2):
    record = load_record(write_at2([0.1, 0.2, 0.3], dt=0.02), dt=0.01)
    assert record.dt == 0.01
    assert record.provenance["dt_in_file"] == 0.02
    assert "overridden" in " ".join(record.provenance["corrections"])
    same = load_record(write_at2([0.1], dt=0.02), dt=0.02)
    assert "overridden" not in " ".join(same.provenance["corrections"])


@pytest.mark.parametrize(
    "options, load_options, field, words",
    [
        ({"npts": 7}, {}, "record", "NPTS=7"),
        ({"dt_text": "0.0000"}, {}, "dt", "> 0"),
        ({"dt_text": "x.y"}, {}, "record", "DT"),
        ({}, {"units": "cm/s2"}, "units", "disagrees"),
        ({}, {"units": "furlongs"}, "units", "unknown"),
        ({}, {"dt": -0.01}, "dt", "> 0"),
    ],
)
def test_at2_refusals(write_at2, options, load_options, field, words):
    with pytest.raises(InputError) as error:
        load_record(write_at2([0.1, 0.2, 0.3, 0.4, 0.5, 0.6], **options), **load_options)
    assert error.value.field == field
    assert words in str(error.value)


def test_at2_matching_units_accepted(write_at2):
    assert len(load_record(write_at2([0.1, 0.2]), units="g")) == 2


@pytest.mark.parametrize(
    "edit, words",
    [
        (lambda text: text.replace("NPTS=", "POINTS="), "NPTS"),
        (lambda text: text.replace("ACCELERATION", "VELOCITY"), "acceleration"),
        (lambda text: text.replace("UNITS OF G", "UNITS OF FURLONGS"), "unknown units"),
        (lambda text: text + "  1.0E-01  oops\n", "line 6"),
        (lambda text: text.replace("2.0000000E-01", "NAN"), "not finite"),
    ],
)
def test_at2_bad_files(write_at2, edit, words):
    path = write_at2([0.1, 0.2, 0.3])
    path.write_text(edit(path.read_text()))
    with pytest.raises(InputError) as error:
        load_record(path)
    assert error.value.field == "record"
    assert words in str(error.value)


def test_at2_header_of_five_lines_is_read_after_its_npts_line(write_at2):
    # The values are those after the NPTS line, wherever it is, and there must still be NPTS of them.
    path = write_at2([0.1, 0.2, 0.3])
    path.write_text(path.read_text().replace("TEST RECORD", "EXTRA LINE\nTEST RECORD"))
    record = load_record(path)
    np.testing.assert_allclose(record.acceleration, np.array([0.1, 0.2, 0.3]) * G, rtol=1e-15)
    assert record.provenance["npts_in_file"] == 3


def test_at2_text_after_the_npts_line_is_refused(write_at2):
    path = write_at2([0.1, 0.2, 0.3])
    path.write_text(path.read_text().replace(" SEC\n", " SEC\nAN EXTRA HEADER LINE\n"))
    with pytest.raises(InputError) as error:
        load_record(path)
    assert error.value.field == "record"
    assert "line 5" in str(error.value) and "'AN'" in str(error.value)
