"""Ensembles survive their workers and their disks (issue 24 §3), through the installed command: a
Dask worker killed mid-ensemble, a truncated or corrupt run file in the store, and two runs started
at once on one output directory. Each ends with the ``summary.json`` of an uninterrupted run."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

COMMAND = Path(sys.executable).with_name("aseismic")
STUDY = Path(__file__).resolve().parents[2] / "examples" / "mr-benchmark.toml"
CONFIG = f"""
study = "{STUDY.as_posix()}"
strategies = ["none", "passive-on", "clipped-optimal"]
seed = 3
samples = 4
amplitudes = [1.0, 0.5, 0.25]
[records]
synthetic = {{ count = 2, band = [0.5, 20.0], duration = 2.0, pga = 0.3 }}
[[uncertain]]
parameter = "structure.stiffness"
spread = 0.1
[output]
directory = "out"
"""
RUNS = 72  # 2 records x 3 amplitudes x 4 samples x 3 strategies
pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to find the workers")


def _environment() -> dict:
    return {key: value for key, value in os.environ.items() if not key.startswith("ASEISMIC_")}


def _start(directory: Path) -> subprocess.Popen:
    return subprocess.Popen([str(COMMAND), "ensemble", "ensemble.toml", "--workers", "2"], cwd=directory,
                            env=_environment(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _fresh(directory: Path) -> Path:
    shutil.rmtree(directory, ignore_errors=True)
    directory.mkdir(parents=True)
    (directory / "ensemble.toml").write_text(CONFIG)
    return directory


def _summary(directory: Path) -> dict:
    return json.loads((directory / "out" / "summary.json").read_text())


def _stored(directory: Path) -> int:
    runs = directory / "out.store" / "runs"
    return len(list(runs.glob("r*.json"))) if runs.is_dir() else 0


def _wait_for_runs(process: subprocess.Popen, directory: Path, count: int) -> None:
    deadline = time.monotonic() + 240
    while _stored(directory) < count:
        assert process.poll() is None, process.communicate()[1]
        assert time.monotonic() < deadline, "the ensemble stored no runs"
        time.sleep(0.05)


def _workers(pid: int) -> list[int]:
    """The Dask worker processes the command started (its children running multiprocessing's spawn)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            parent = int(Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[1])
            command = Path(f"/proc/{entry}/cmdline").read_bytes()
        except (OSError, IndexError, ValueError):
            continue
        if parent == pid and b"spawn_main" in command:
            found.append(int(entry))
    return found


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> dict:
    """The summary of an uninterrupted run, in a directory of the same name as the tests' (the
    summary names its store and config by path)."""
    directory = _fresh(tmp_path_factory.mktemp("reference") / "run")
    process = _start(directory)
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 0, stderr
    summary = _summary(directory)
    assert summary["runs"] == RUNS and summary["computed"] == RUNS
    return summary


def _comparable(summary: dict) -> dict:
    """The summary without the paths of its store and config (the runs are in other directories)."""
    out = dict(summary, store=None)
    out["provenance"] = dict(summary["provenance"], store=None, config=None)
    return out


def test_a_worker_killed_mid_ensemble_is_replaced_and_the_summary_is_an_uninterrupted_runs(reference, tmp_path):
    directory = _fresh(tmp_path / "run")
    process = _start(directory)
    _wait_for_runs(process, directory, 10)
    workers = _workers(process.pid)
    assert len(workers) == 2, workers
    os.kill(workers[0], signal.SIGKILL)
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 0, stderr
    summary = _summary(directory)
    assert (summary["runs"], summary["computed"], summary["failed"]) == (RUNS, RUNS, 0)  # none counted twice
    assert _comparable(summary) == _comparable(reference)
    assert _stored(directory) == RUNS


def test_a_corrupt_store_file_is_reported_and_redone_on_resume(reference, tmp_path):
    directory = _fresh(tmp_path / "run")
    first = subprocess.run([str(COMMAND), "ensemble", "ensemble.toml", "--workers", "2"], cwd=directory,
                           env=_environment(), capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    files = sorted((directory / "out.store" / "runs").glob("r*.json"))
    files[3].write_text(files[3].read_text()[: len(files[3].read_text()) // 2])  # truncated
    files[40].write_bytes(os.urandom(64))  # garbage
    again = subprocess.run([str(COMMAND), "ensemble", "ensemble.toml", "--workers", "2"], cwd=directory,
                           env=_environment(), capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    warnings = [line for line in again.stderr.splitlines() if "CorruptRun" in line]
    assert len(warnings) == 2 and all(line.startswith("aseismic: warning: CorruptRun: output.store: the stored run ")
                                      for line in warnings), again.stderr
    assert any(files[3].name in line for line in warnings) and any(files[40].name in line for line in warnings)
    summary = _summary(directory)
    assert summary["computed"] == 2 and summary["statistics"] == reference["statistics"]
    assert _comparable(dict(summary, computed=RUNS)) == _comparable(reference)


def test_two_runs_started_at_once_on_one_output_directory_one_proceeds_the_other_exits_2(reference, tmp_path):
    directory = _fresh(tmp_path / "run")
    processes = [_start(directory), _start(directory)]
    outcomes = [(process.pid, process.returncode, stderr) for process in processes
                for _, stderr in [process.communicate(timeout=600)]]
    assert sorted(code for _, code, _ in outcomes) == [0, 2], outcomes
    (winner, _, _), = [o for o in outcomes if o[1] == 0]
    (_, _, refused), = [o for o in outcomes if o[1] == 2]
    line = refused.strip()
    assert "\n" not in line and line.startswith("aseismic: error: output.directory: "), refused
    assert f"{directory / 'out'} is in use by another aseismic run (process {winner})" in line
    summary = _summary(directory)
    assert (summary["runs"], summary["computed"]) == (RUNS, RUNS)  # nothing mixed, nothing twice
    assert _comparable(summary) == _comparable(reference)
