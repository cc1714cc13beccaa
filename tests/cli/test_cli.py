"""The installed ``aseismic`` command: outputs, and one-line errors with exit code 2."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

COMMAND = Path(sys.executable).with_name("aseismic")
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "mr-benchmark.toml"


def run(*arguments, cwd=None):
    return subprocess.run([str(COMMAND), *map(str, arguments)], capture_output=True, text=True, cwd=cwd, timeout=300)


def assert_one_line_error(result, *words):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word in lines[0]


def test_reproduce_list():
    result = run("reproduce", "--list")
    assert result.returncode == 0
    assert "table-8.1" in result.stdout


def test_reproduce_writes_json_and_tables(tmp_path):
    """The plumbing of ``reproduce`` on a cheap target (Table 8.1's own outputs are tested in tests/dissertation)."""
    result = run("reproduce", "table-3.2", "--json", tmp_path / "t.json", "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert "Table 3.2" in result.stdout and "(0.3478," in result.stdout
    table = json.loads((tmp_path / "t.json").read_text())
    assert table["table"] == "3.2" and table["rows"][0]["label"] == "Uncontrolled"
    for name in ("table-3.2.csv", "table-3.2.md", "table-3.2.json", "summary.json", "provenance.json"):
        assert (tmp_path / "out" / "table-3.2" / name).is_file(), name


def test_reproduce_figure_writes_png_and_data(tmp_path):
    result = run("reproduce", "figure-2.1", "--json", tmp_path / "f.json", "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert json.loads((tmp_path / "f.json").read_text())["figure"] == "figure-2.1"
    assert (tmp_path / "out" / "figure-2.1" / "figure-2.1.png").stat().st_size > 1000


def test_answers_without_loading_the_numerical_stack():
    """``--help``, ``--list`` and a mistyped target load neither python-control, numba nor matplotlib
    (they take seconds to import; README's start-up figure is measured, not asserted)."""
    probe = ("import sys; from aseismic.cli import main\n"
             "for argv in (['--help'], ['reproduce', '--list'], ['reproduce', 'no-such-target']):\n"
             "    try:\n        main(argv)\n    except SystemExit:\n        pass\n"
             "print(sorted({'control', 'numba', 'matplotlib', 'scipy'} & set(sys.modules)))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert result.stdout.strip().splitlines()[-1] == "[]", result.stdout + result.stderr


def test_simulate_example(tmp_path):
    config = tmp_path / "run.toml"
    config.write_text(EXAMPLE.read_text().replace('["none", "passive-off", "passive-on", "clipped-optimal", '
                                                  '"ideal-active"]', '["none", "clipped-optimal"]'))
    result = run("simulate", config, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["cases"]["clipped-optimal"]["peaks"]["x3"] < summary["cases"]["none"]["peaks"]["x3"]


def test_bench_prints_json_lines():
    result = run("bench", "--runs", "2", "--case", "table-8.1/uncontrolled")
    assert result.returncode == 0, result.stderr
    (line,) = [json.loads(text) for text in result.stdout.splitlines()]
    assert line["case"] == "table-8.1/uncontrolled" and line["runs"] == 2 and line["median_ms"] > 0


@pytest.mark.parametrize("content, words", [
    ("0.1 nan 0.2\n", ["record", "finite"]),
    ("# only a comment\n", ["record"]),
])
def test_bad_records_are_one_line_errors(tmp_path, content, words):
    record = tmp_path / "record.txt"
    record.write_text(content)
    assert_one_line_error(run("reproduce", "table-8.1", "--record", record, "--dt", "0.02", "--units", "g"), *words)


def test_bad_dt_and_unknown_target(tmp_path):
    record = tmp_path / "record.txt"
    record.write_text("0.1 0.2 0.3\n")
    assert_one_line_error(run("reproduce", "table-8.1", "--record", record, "--dt", "0", "--units", "g"), "dt")
    assert_one_line_error(run("reproduce", "table-9.9"), "target")


def test_taft_applies_only_to_the_tendon_tables(tmp_path):
    record = tmp_path / "taft.at2"
    record.write_text("header\n")
    assert_one_line_error(run("reproduce", "table-5.2", "--taft", record), "--taft")
    assert_one_line_error(run("reproduce", "table-8.1", "--taft", record), "--taft")


def test_a_malformed_taft_record_is_one_line_before_the_experiment_runs(tmp_path):
    record = tmp_path / "taft.at2"
    record.write_text("header\n")
    assert_one_line_error(run("reproduce", "table-5.4", "--taft", record, "--out", tmp_path / "out"), "--taft")
    assert not (tmp_path / "out").exists()


def test_malformed_config_is_a_one_line_error(tmp_path):
    config = tmp_path / "bad.toml"
    config.write_text(EXAMPLE.read_text().replace("floor = 1 ", "floor = 7 "))
    assert_one_line_error(run("simulate", config), "device.floor")
    assert_one_line_error(run("simulate", tmp_path / "missing.toml"), "config")


def test_version():
    result = run("--version")
    assert result.returncode == 0
    assert result.stdout.startswith("aseismic ")
