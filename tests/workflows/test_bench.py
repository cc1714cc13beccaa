"""``aseismic bench``'s cases and JSON lines (no timing is asserted: speed is a benchmark's, not a test's)."""

import time

import pytest

from aseismic.dissertation import benchmarks
from aseismic.errors import InputError
from aseismic.workflows import bench

ISSUE_CASES = ["reference/plain-rk4-clipped", "table-8.1/uncontrolled", "table-8.1/passive-on",
               "table-8.1/clipped-optimal", "ensemble/table-8.1-clipped", "fe-frame-300-dofs/uncontrolled-el-centro",
               "chapter-3/lqg+lyapunov-14"]


def test_every_case_of_the_speed_targets_is_benched():
    assert set(ISSUE_CASES) <= set(bench.cases())


def test_the_damper_fit_is_a_case_where_the_measured_test_is(monkeypatch, tmp_path):
    from tests.conftest import shared_file

    shared_file("mr-damper", "ranran_50.csv")
    assert "identify-device/ranran-generalized" in bench.cases()
    monkeypatch.setattr(bench, "RANRAN_CONFIG", tmp_path / "examples" / "identify-device" / "ranran.toml")
    assert "identify-device/ranran-generalized" not in bench.cases()  # an installed package: no example
    monkeypatch.setattr(bench, "cases", lambda: {"identify-device/x": lambda: None})
    (line,) = bench.run(20)
    assert line["runs"] == bench.SLOW_CASE_RUNS


def test_a_line_holds_the_case_and_its_times(monkeypatch):
    calls = []
    monkeypatch.setattr(bench, "cases", lambda: {"single/x": lambda: calls.append(1)})
    (line,) = bench.run(3, ["single/x"])
    assert len(calls) == 4  # one warm-up, then the timed runs
    assert line["case"] == "single/x" and line["runs"] == 3
    assert 0 <= line["min_ms"] <= line["median_ms"] <= line["max_ms"]
    assert "runs_per_minute" not in line


def test_an_ensemble_line_gives_runs_per_minute(monkeypatch):
    monkeypatch.setattr(bench, "cases", lambda: {"ensemble/x": lambda: time.sleep(0.01)})
    (line,) = bench.run(1)
    assert line["runs_per_call"] == benchmarks.ENSEMBLE_RUNS
    assert line["runs_per_minute"] == pytest.approx(benchmarks.ENSEMBLE_RUNS * 60e3 / line["median_ms"], rel=1e-2)


def test_an_unknown_case_is_named():
    with pytest.raises(InputError) as error:
        list(bench.run(1, ["no/such-case"]))
    assert error.value.field == "case"
