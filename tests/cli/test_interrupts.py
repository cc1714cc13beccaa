"""Ctrl-C (SIGINT) to the installed command at random moments (seeded): never exit 0 while the run
goes on, and never leave an output directory that looks complete but is not (issue 13).

A new output directory either does not exist or is complete (its ``manifest.json`` is written last);
a staging directory ``.NAME.incomplete-PID`` is removed or, if left, has no manifest.
"""

from __future__ import annotations

import importlib.util
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from aseismic.io import write_tests
from aseismic.measured import TestRecord

COMMAND = Path(sys.executable).with_name("aseismic")
CLI = Path(importlib.util.find_spec("aseismic.cli").origin)
HANDLER_LINE = CLI.read_text().splitlines().index("    _catch_interrupts()  # the command's start-up (the imports "
                                                  "below, the parser) ends on Ctrl-C like its run") + 1
"""The line of ``aseismic.cli`` that installs the command's SIGINT handler: a signal that arrives before
it has run meets Python's own handler, as in any Python program."""
SEED = 13

SIMULATE = """[structure]
mass = [98.3, 98.3, 98.3]
stiffness = [[1.20e6, -6.84e5, 0.0], [-6.84e5, 1.37e6, -6.84e5], [0.0, -6.84e5, 6.84e5]]
damping = [[175.0, -50.0, 0.0], [-50.0, 100.0, -50.0], [0.0, -50.0, 50.0]]

[excitation]
record = "el-centro"
time_scale = 5.0

[device]
type = "mr-damper"
floor = 1
v_max = 2.25

[device.parameters]   # a Gamota-Filisko set whose internal rate makes each step take many RK4 sub-steps
model = "gamota-filisko"
f_f = 670.0
c0 = 5.0e5
c1 = C1
k1 = 5.0e6
k2 = 2.0e8
f0 = 0.0

[control]
strategies = ["passive-off", "passive-on"]

[output]
directory = "out"
"""


def simulate_config(substeps_per_step: float) -> str:
    """The long simulate run: a small c1 raises the device's rate bound (k2 / c0 + (2 k1 + k2) / c1,
    1/s) so that each 0.2 ms step takes about ``substeps_per_step`` sub-steps in the compiled loop,
    while the device stays as soft as the seed's (the plant's step can follow it)."""
    rate = substeps_per_step / 2e-4
    c1 = (2 * 5.0e6 + 2.0e8) / (rate - 2.0e8 / 5.0e5)
    return SIMULATE.replace("C1", f"{c1:.6g}")


def _damper_tests() -> list[TestRecord]:
    fs = 2000.0
    t = np.arange(4000) / fs
    tests = []
    for k, name in enumerate(("a", "b")):
        x = 0.01 * np.sin(2 * np.pi * (2.0 + k) * t) + 0.003 * np.sin(2 * np.pi * 7.0 * t)
        xdot = np.gradient(x, t)
        v = 1.0 + np.sin(2 * np.pi * 0.5 * t)
        f = 2e3 * xdot + 500.0 * (1 + v) * np.tanh(50 * xdot)
        tests.append(TestRecord(name, fs, "v", {"x": x, "xdot": xdot, "v": v, "f": f}))
    return tests


@pytest.fixture(scope="module")
def configs(tmp_path_factory):
    from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    from aseismic.lab import csi_bracing_plant, shake_table_test

    root = tmp_path_factory.mktemp("interrupts")
    write_tests(root / "damper.h5", _damper_tests())
    plant = csi_bracing_plant(three_story_mr_benchmark())
    outputs = ["x1", "a1", "a2", "a3", "f"]
    write_tests(root / "tests.h5", [
        shake_table_test(plant, "xg_dd", outputs, 120.0, 256.0, 1.0, (0.0, 50.0), seed=1, name="ground"),
        shake_table_test(plant, "u", outputs, 120.0, 256.0, 1e-3, (0.0, 50.0), seed=2, name="command")])
    examples = Path(__file__).resolve().parents[2] / "examples"
    identify = (examples / "identify" / "identify.toml").read_text()
    identify = identify.replace('"../../aseismic-out/example-identify/tests.h5"', f'"{root / "tests.h5"}"')
    device = (f'data = "{root / "damper.h5"}"\nmodels = ["generalized", "bouc-wen", "modified-bouc-wen"]\n'
              'validation_tests = ["b"]\nfit_tests = ["a"]\n[fit]\nmax_evaluations = 200\n')
    configs = {"identify": identify, "identify-device": device, "simulate": simulate_config(1500)}
    lengths = {}  # the identify runs are short: their moments are drawn within their own measured length
    for command in ("identify", "identify-device"):
        began = time.monotonic()
        reference = subprocess.run([str(COMMAND), command, "run.toml", "--out", "out"],
                                   cwd=_write(root / f"reference-{command}", configs[command]), env=_environment(),
                                   capture_output=True, text=True, timeout=600)
        assert reference.returncode == 0, reference.stderr
        lengths[command] = time.monotonic() - began
    return configs, lengths


def _environment() -> dict:
    env = {key: value for key, value in os.environ.items() if not key.startswith("ASEISMIC_")}
    return {**env, "ASEISMIC_MAX_TOTAL_SUBSTEPS": "1e12"}


def _write(directory: Path, config: str) -> Path:
    directory.mkdir(parents=True)
    (directory / "run.toml").write_text(config)
    return directory


def _start(command: str, config: str, directory: Path) -> subprocess.Popen:
    _write(directory, config)
    return subprocess.Popen([str(COMMAND), command, "run.toml", "--out", "out"], cwd=directory, env=_environment(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint)


def _default_sigint() -> None:
    """In the child: SIGINT as a terminal delivers it (a shell starts background jobs with it ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _check_outputs(directory: Path, signalled: float, returncode: int) -> None:
    """``signalled``: the wall time (time.time()) the signal was sent."""
    out = directory / "out"
    assert not out.exists() or (out / "manifest.json").is_file(), sorted(p.name for p in out.iterdir())
    if returncode == 0:  # only a run whose outputs were complete before the signal may succeed
        manifest = out / "manifest.json"
        assert manifest.is_file() and manifest.stat().st_mtime <= signalled, "the interrupt was ignored"
    for staging in directory.glob(".out.incomplete-*"):
        assert not (staging / "manifest.json").exists(), staging


RUNS = [(command, k) for command in ("identify", "identify-device", "simulate") for k in range(4)]
"""12 runs: each command interrupted at four moments drawn from SEED."""


@pytest.mark.parametrize("command, k", RUNS, ids=[f"{c}-{k}" for c, k in RUNS])
def test_sigint_at_a_random_moment(configs, tmp_path, command, k):
    texts, lengths = configs
    rng = np.random.default_rng([SEED, RUNS.index((command, k))])
    # from start-up (imports) well into the work; the identify runs within 80 % of their measured length
    delay = float(rng.uniform(0.2, min(8.0, 0.8 * lengths.get(command, 10.0))))
    process = _start(command, texts[command], tmp_path / "run")
    deadline = time.monotonic() + delay
    while time.monotonic() < deadline:
        assert process.poll() is None, f"{command} ended before the interrupt: {process.stderr.read()}"
        time.sleep(0.02)
    assert process.poll() is None, "the run must still be going when the signal is sent"
    signalled = time.time()
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=300)
    _check_outputs(tmp_path / "run", signalled, process.returncode)
    if process.returncode == 130:
        assert stderr.strip().splitlines()[-1] == "aseismic: interrupted", stderr
    elif process.returncode != 0:  # a signal during the interpreter's own start-up: killed by it
        assert process.returncode == -signal.SIGINT, stderr


def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to see the run's CPU time")
def test_sigint_in_a_compiled_loop_ends_within_two_seconds(tmp_path):
    """The run spends all but its first seconds in one compiled loop (~3000 device sub-steps per
    step); the signal is sent once the process has used well more CPU than start-up takes."""
    process = _start("simulate", simulate_config(3000), tmp_path / "run")
    startup = 6.0  # CPU seconds: imports and the set-up take ~2-3 s
    while _cpu_seconds(process.pid) < startup:
        assert process.poll() is None, process.stderr.read()
        time.sleep(0.05)
    assert process.poll() is None
    sent = time.monotonic()
    process.send_signal(signal.SIGINT)
    try:
        _, stderr = process.communicate(timeout=2.0)
    except subprocess.TimeoutExpired:
        process.kill()
        process.communicate()
        pytest.fail("the run went on for more than 2 s after SIGINT")
    assert time.monotonic() - sent <= 2.0
    assert process.returncode == 130, stderr
    assert stderr.strip().splitlines()[-1] == "aseismic: interrupted"
    _check_outputs(tmp_path / "run", time.time(), process.returncode)


def test_main_run_again_in_one_process_keeps_one_watchdog_and_no_spinning_thread(capsys):
    """Each run installs a new wakeup socket pair; the previous watchdog must end (it used to spin on
    the closed socket's end of file, one busy thread per earlier run: tests calling main() slowed
    everything after them)."""
    import threading
    import time

    from aseismic.cli import main

    for _ in range(3):
        main(["reproduce", "--list"])
    time.sleep(0.2)
    watchdogs = [t for t in threading.enumerate() if t.name == "aseismic-interrupt"]
    assert len(watchdogs) == 1
    start = time.process_time()
    time.sleep(0.5)
    assert time.process_time() - start < 0.2  # nothing spins while the process sleeps
    assert "ResourceWarning" not in capsys.readouterr().err


def test_sigint_right_after_the_command_starts_exits_130():
    """Issue 24: from ``aseismic.cli``'s first lines on (its imports, the parser, the config), Ctrl-C
    ends the command like one during the run. The signal is raised by the process itself as soon as
    the module is imported, before ``main`` has run at all."""
    code = ("import sys; sys.argv[0] = 'aseismic'; import aseismic.cli, os, signal; "
            "os.kill(os.getpid(), signal.SIGINT); aseismic.cli.main(['reproduce', '--list'])")
    process = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                             preexec_fn=_default_sigint)
    assert process.returncode == 130, process.stderr
    assert process.stderr.strip() == "aseismic: interrupted" and process.stdout == ""


def test_sigint_during_start_up_never_leaves_a_traceback_of_aseismic(tmp_path):
    """Signals at moments through the start-up (interpreter, imports, parser, config) and into the
    run: exit 130 with one line. Only one sent before the command's handler is installed may kill it
    (the interpreter's start-up, ``import aseismic``, ``aseismic.cli``'s first lines: a window no
    Python program can close), and then its traceback holds no frame of aseismic after that point."""
    config = simulate_config(1500)
    for k, delay in enumerate(np.linspace(0.0, 0.4, 21)):
        process = _start("simulate", config, tmp_path / f"run-{k}")
        time.sleep(delay)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=120)
        if process.returncode == 130:
            assert stderr.strip().splitlines()[-1] == "aseismic: interrupted", stderr
        else:
            assert process.returncode in (-signal.SIGINT, 1), (delay, process.returncode, stderr)
            assert all(before_the_handler(path, int(line)) for path, line in
                       re.findall(r'File "([^"]*aseismic/[^"]*)", line (\d+)', stderr)), (delay, stderr)


def before_the_handler(path: str, line: int) -> bool:
    """Whether a traceback's frame of aseismic ran before the command's SIGINT handler was installed:
    the package's ``__init__`` (imported first) or ``aseismic.cli`` up to :data:`HANDLER_LINE`."""
    return path.endswith("aseismic/__init__.py") or (path.endswith("aseismic/cli.py") and line <= HANDLER_LINE)
