"""The written tables show each row's stated tolerance and note where the table has seed values;
the table printed on the terminal does not."""

import csv
import io

from aseismic.report.table import to_csv, to_markdown
from aseismic.results import Row, Table

SEEDED = Table("9.9", "A test", ["A", "B"], [
    Row("x (cm)", [1.0, 2.0], [1.1, 2.1], tolerance=10.0),
    Row("y (cm)", [3.0, None], [3.3, None], tolerance=[15.0, None], note="B: a seed misprint | see README"),
])
UNSEEDED = Table("9.8", "No seed", ["A"], [Row("x (cm)", [1.0], [None])])


def test_markdown_files_show_tolerance_and_note_columns():
    lines = to_markdown(SEEDED, tolerances=True).splitlines()
    assert lines[2] == "| response | A | B | tolerance | note |"
    assert lines[3] == "|---|---|---|---|---|"
    assert lines[4].endswith("| ±10% |  |")
    assert lines[5].endswith("| ±15% / – | B: a seed misprint \\| see README |")


def test_the_printed_table_and_tables_without_seed_values_have_no_such_columns():
    assert "tolerance" not in to_markdown(SEEDED)
    assert to_markdown(UNSEEDED, tolerances=True) == to_markdown(UNSEEDED)
    assert "tolerance" not in to_csv(UNSEEDED)


def test_csv_has_a_tolerance_per_column_and_the_note():
    rows = list(csv.reader(io.StringIO(to_csv(SEEDED))))
    assert rows[0][-3:] == ["tolerance % A", "tolerance % B", "note"]
    assert rows[1][-3:] == ["10", "10", ""]
    assert rows[2][-3:] == ["15", "", "B: a seed misprint | see README"]


REDUCTION = Table("9.7", "Reductions", ["A", "B"], [
    Row("x (cm)", [1.0, 2.0], [1.1, 2.1], tolerance=10.0),
    Row("x (% reduction)", [70.0, 50.0], [80.0, 75.0], tolerance_points=[10.0, None], note="±10 points on A"),
])


def test_a_reduction_states_its_tolerance_in_points():
    lines = to_markdown(REDUCTION, tolerances=True).splitlines()
    assert lines[5].endswith("| ±10 pts / – | ±10 points on A |")
    rows = list(csv.reader(io.StringIO(to_csv(REDUCTION))))
    assert rows[0][-5:] == ["tolerance % A", "tolerance % B", "tolerance pts A", "tolerance pts B", "note"]
    assert rows[2][-5:] == ["", "", "10", "", "±10 points on A"]
    assert REDUCTION.to_json()["rows"][1]["tolerance_points"] == [10.0, None]


def test_points_judge_the_difference_in_points_not_in_percent_of_the_seed():
    from aseismic.report import fidelity

    cells = fidelity.cells(REDUCTION.to_json())
    assert [cell.status for cell in cells[2:]] == [fidelity.WITHIN, fidelity.UNSTATED]  # 10 points: 12.5 % of 80
    assert fidelity.status(69.0, 80.0, None, 10.0) == fidelity.OUTSIDE


def test_the_pages_show_a_reduction_and_its_difference_in_points():
    from aseismic.report import dashboard, fidelity, html

    page = html.table_html(REDUCTION.to_json())
    assert "-10.0 pts (±10 pts)" in page and "title=\"within; tolerance ±10 pts\"" in page
    board = dashboard._cells_html([cell.to_json() for cell in fidelity.cells(REDUCTION.to_json(), "t")])
    assert "<td class=\"num\">-10.0 pts</td><td class=\"num\">±10 pts</td>" in board
