"""The run page (report.html), the tolerance comparison, the fidelity dashboard and their commands,
on small hand-made runs (the browser test loads real ones)."""

import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

from aseismic.cli import main
from aseismic.dissertation.registry import REPRODUCIBLE, everything
from aseismic.errors import InputError
from aseismic.report import fidelity, write_result
from aseismic.report.dashboard import dashboard, write_index
from aseismic.report.html import PAGE, write_html
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table


def small_result() -> StudyResult:
    rows = [Row("A", [1.02, 2.5], [1.0, 2.0], "first", tolerance=5.0),
            Row("B", [None, 4.0], [3.0, None], "first", tolerance=[10.0, None], note="a documented deviation"),
            Row("C", [7.0, 1.0], [7.0, 1.0], "second")]
    figure = FigureSpec("a figure", [Panel("y", [Curve("c", np.arange(3.0), np.arange(3.0) ** 2)])])
    return StudyResult("small", tables=[Table("9.9", "A small table", ["x (cm)", "f (N)"], rows)],
                       figures={"figure-9.9": figure}, data={"answer": 42, "series": list(range(20))},
                       provenance={"package": "aseismic", "warnings": ["something to know"]})


class Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.text = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def handle_data(self, data):
        self.text.append(data)


def parse(text: str) -> Collect:
    parser = Collect()
    parser.feed(text)
    return parser


def test_status_against_the_tolerance():
    assert fidelity.status(1.049, 1.0, 5.0) == fidelity.WITHIN
    assert fidelity.status(0.949, 1.0, 5.0) == fidelity.OUTSIDE
    assert fidelity.status(-1.04, -1.0, 5.0) == fidelity.WITHIN  # relative to |seed|
    assert fidelity.status(3.0, 1.0, None) == fidelity.UNSTATED
    assert fidelity.status(None, 1.0, 5.0) == fidelity.MISSING
    assert fidelity.status(1.0, None, 5.0) == fidelity.REFERENCE_DASH
    assert fidelity.status(None, None, None) == fidelity.BOTH_DASH
    assert fidelity.difference(1.1, 1.0) == pytest.approx(10.0)


def test_table_json_carries_tolerances_and_notes():
    table = small_result().tables[0].to_json()
    assert table["title"] == "A small table"
    assert [r["tolerance_percent"] for r in table["rows"]] == [[5.0, 5.0], [10.0, None], [None, None]]
    assert table["rows"][1]["note"] == "a documented deviation"
    cells = fidelity.cells(table)
    assert [c.status for c in cells] == ["within", "outside", "not reproduced", "seed dash",
                                         "no stated tolerance", "no stated tolerance"]
    assert fidelity.counts(cells)["seed numbers"] == 5


def test_page_is_self_contained_with_tables_figures_provenance_and_warnings(tmp_path):
    run = tmp_path / "run"
    write_result(small_result(), run)
    path = write_html(run)
    assert path == run / PAGE
    text = path.read_text()
    parsed = parse(text)
    images = [attrs["src"] for tag, attrs in parsed.tags if tag == "img"]
    assert len(images) == 1 and images[0].startswith("data:image/png;base64,")
    # nothing outside the page: every src and href is a data URI or an anchor
    references = [v for _, attrs in parsed.tags for k, v in attrs.items() if k in ("src", "href")]
    assert all(v.startswith(("data:", "#")) for v in references), references
    statuses = [attrs["data-status"] for tag, attrs in parsed.tags if tag == "td" and "data-status" in attrs]
    assert statuses == ["within", "outside", "not reproduced", "seed dash", "no stated tolerance",
                        "no stated tolerance"]
    words = " ".join(parsed.text)
    for expected in ("Table 9.9: A small table", "a documented deviation", "something to know", "answer",
                     "1 of 5 seed numbers are outside their stated tolerance", "provenance.json"):
        assert expected in words, expected
    manifest = json.loads((run / "manifest.json").read_text())
    assert PAGE in manifest["files"] and manifest["complete"] is True
    write_html(run)  # again: the page is replaced, listed once
    assert json.loads((run / "manifest.json").read_text())["files"].count(PAGE) == 1


def test_page_of_a_run_without_tables(tmp_path):
    result = small_result()
    result.tables = []
    write_result(result, tmp_path / "run")
    words = " ".join(parse(write_html(tmp_path / "run").read_text()).text)
    assert "This run has no tables." in words


def test_missing_file_and_broken_image_are_warnings(tmp_path):
    run = tmp_path / "run"
    write_result(small_result(), run)
    (run / "figure-9.9.png").write_bytes(b"not a png")
    (run / "table-9.9.csv").unlink()
    words = " ".join(parse(write_html(run).read_text()).text)
    assert "figure-9.9.png is not a PNG image; left out" in words
    assert "table-9.9.csv is listed in the manifest but missing" in words


def test_refuses_a_directory_that_is_not_a_finished_run(tmp_path):
    (tmp_path / "half").mkdir()
    with pytest.raises(InputError, match="no manifest.json: not a finished aseismic run") as error:
        write_html(tmp_path / "half")
    assert error.value.field == "DIR"
    with pytest.raises(InputError, match="is not a directory"):
        write_html(tmp_path / "nothing")


def test_report_command(tmp_path, capsys):
    write_result(small_result(), tmp_path / "run")
    main(["report", str(tmp_path / "run")])
    assert capsys.readouterr().out.strip() == str(tmp_path / "run" / PAGE)
    (tmp_path / "empty").mkdir()
    with pytest.raises(SystemExit) as exit_:
        main(["report", str(tmp_path / "empty")])
    assert exit_.value.code == 2
    line = capsys.readouterr().err.strip()
    assert re.fullmatch(r"aseismic: error: DIR: .*not a finished aseismic run", line), line


def test_dashboard_counts_and_links(tmp_path):
    write_result(small_result(), tmp_path / "out" / "small")
    write_html(tmp_path / "out" / "small")
    index, board = write_index(tmp_path / "out", {"small": tmp_path / "out" / "small"}, {"small": 1.5},
                               json_path=tmp_path / "board.json")
    assert board["counts"] == {"seed numbers": 5, "within": 1, "outside": 1, "no stated tolerance": 2,
                               "not reproduced": 1, "seed dash": 1, "both dashes": 0}
    assert json.loads((tmp_path / "board.json").read_text()) == json.loads((tmp_path / "out" / "fidelity.json")
                                                                          .read_text())
    parsed = parse(index.read_text())
    links = [attrs["href"] for tag, attrs in parsed.tags if tag == "a"]
    assert "small/report.html" in links and "small/report.html#table-9.9" in links
    rows = [attrs["data-status"] for tag, attrs in parsed.tags if tag == "tr" and "data-status" in attrs]
    assert len(rows) == len(board["cells"]) == 6  # every cell with a number, ours or the seed's
    assert board["targets"][0]["seconds"] == 1.5 and board["targets"][0]["tables"] == ["9.9"]
    assert dashboard({"small": tmp_path / "out" / "small"})["counts"] == board["counts"]


def test_reproduce_all_runs_each_table_once():
    names = [entry.name for entry in everything()]
    assert "chapter-3" in names and not any(name.startswith("table-3.") for name in names)
    covered = {entry.module for entry in everything()}
    assert {entry.module for entry in REPRODUCIBLE.values()} == covered  # every study is run
    assert len(names) == len(set(names))


def test_reproduce_html_directory_and_out_must_agree(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "figure-2.2", "--html", str(tmp_path / "a"), "--out", str(tmp_path / "b")])
    assert exit_.value.code == 2
    assert "aseismic: error: --html:" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "all", "--record", str(tmp_path / "r.txt")])
    assert exit_.value.code == 2
    assert "aseismic: error: --record: does not apply to `reproduce all`" in capsys.readouterr().err


def test_simulate_html(tmp_path, capsys):
    example = Path(__file__).resolve().parents[2] / "examples" / "mr-benchmark.toml"
    config = tmp_path / "run.toml"
    config.write_text(example.read_text().replace('["none", "passive-off", "passive-on", "clipped-optimal", '
                                                  '"ideal-active"]', '["none"]'))
    main(["simulate", str(config), "--out", str(tmp_path / "out"), "--html"])
    assert f"page: {tmp_path / 'out' / PAGE}" in capsys.readouterr().err
    words = " ".join(parse((tmp_path / "out" / PAGE).read_text()).text)
    assert "summary.json" in words and "cases.none.peaks.x3" in words


def test_reproduce_all_targets_in_worker_processes_write_what_one_process_writes(tmp_path):
    """``reproduce all --workers N``: each target in a forked process writes the same tables as in this one."""
    from aseismic.cli import _run_targets

    names = ["figure-2.2", "table-8.1"]
    written = {}
    for workers in (1, 2):
        directories = {name: tmp_path / f"w{workers}" / name for name in names}
        runs = _run_targets(names, directories, False, workers)
        done = {name: (tables, figures) for name, tables, figures, _ in runs}
        assert done == {"figure-2.2": (0, 1), "table-8.1": (1, 2)}
        written[workers] = (directories["table-8.1"] / "table-8.1.csv").read_text()
    assert written[1] == written[2]


def test_reproduce_all_needs_a_worker(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["reproduce", "all", "--workers", "0", "--out", str(tmp_path / "out")])
    assert exit_.value.code == 2
    assert "aseismic: error: --workers: must be at least 1, got 0" in capsys.readouterr().err
