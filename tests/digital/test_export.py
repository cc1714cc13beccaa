"""The C export compiled with the system C compiler matches the Python runtime sample for sample on a
10 s broadband run (double ≤ 1e-9 relative; single precision measured and bounded), including the
supervisory shut-off; and the ``export-controller`` command."""

import subprocess
import sys
from pathlib import Path

import control as ct
import numpy as np
import pytest
from c_export_harness import build, run_c

from aseismic.cli import build_parser
from aseismic.digital import Converter, DigitalController, export_c, tustin
from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.errors import AseismicError, InputError
from aseismic.excitation import band_limited_white_noise
from aseismic.io import write_model

FS = 1000.0
SECONDS = 10.0

def broadband(spans, seconds=SECONDS, seed=11):
    """Independent 0–200 Hz noise on each input, rms a quarter of its span."""
    return {name: band_limited_white_noise(seconds, 1 / FS, span / 4, (0.0, 200.0), seed + k).acceleration.copy()
            for k, (name, span) in enumerate(spans.items())}


def hardware(controller_system, limits=None):
    spans = {"a1": 8.0, "a2": 8.0, "a3": 8.0, "d1": 2e-3, "f": 800.0}
    adc, _ = SEED_BOARD.converters(spans, {})
    probe = DigitalController(controller_system, fs=FS, adc=adc)
    peak = np.max(np.abs(probe.run(broadband(spans)).commands["fc"]))
    _, dac = SEED_BOARD.converters({}, {"fc": 2.0 * peak})  # a span the 10 s run stays within
    return spans, DigitalController(controller_system, fs=FS, adc=adc, dac=dac, latency=SEED_BOARD.latency(FS) + 1e-3,
                                    limits=limits)


def relative(c, python):
    return float(np.max(np.abs(c - python)) / np.max(np.abs(python)))


def test_double_precision_matches_python_sample_for_sample(chapter_8, tmp_path):
    spans, controller = hardware(chapter_8)
    measurements = broadband(spans)
    python = controller.run(measurements)
    assert python.tripped_at is None and len(python.commands["fc"]) == int(SECONDS * FS) + 1
    commands, tail, rms = run_c(build(controller, "lqg", tmp_path, "double"), controller, measurements)
    difference = relative(commands[:, 0], python.commands["fc"])
    print(f"C double vs Python: max |Δu| / max |u| = {difference:.3g}")
    assert difference <= 1e-9
    assert tail[0] == -1  # no shut-off
    np.testing.assert_allclose(rms, [python.rms[name] for name in controller.inputs], rtol=1e-12)


def bare_difference(system, directory, precision) -> float:
    """max |Δu| / max |u| of the C export in ``precision`` against the Python runtime, without
    converters (no quantization to hide differences under a step)."""
    controller = DigitalController(system, fs=FS)
    measurements = broadband({"a1": 8.0, "a2": 8.0, "a3": 8.0, "d1": 2e-3, "f": 800.0})
    python = controller.run(measurements).commands["fc"]
    commands, _, _ = run_c(build(controller, f"bare_{precision}", directory, precision), controller, measurements)
    return relative(commands[:, 0], python)


def test_double_precision_without_converters(chapter_8, tmp_path):
    """The bare eqs. 2.48–2.49."""
    difference = bare_difference(chapter_8, tmp_path, "double")
    print(f"C double (no converters) vs Python: {difference:.3g}")
    assert difference <= 1e-9


def test_single_precision_agreement_is_measured(chapter_8, tmp_path):
    """float arithmetic (the TMS320C30's): the agreement measured here is stated in docs/digital.md."""
    difference = bare_difference(chapter_8, tmp_path, "single")
    print(f"C single vs Python double: max |Δu| / max |u| = {difference:.3g}")
    assert np.finfo(np.float32).eps < difference <= 1e-3


def test_c_shuts_off_where_python_does(chapter_8, tmp_path):
    spans, controller = hardware(chapter_8, limits={"f": 600.0})
    measurements = broadband(spans)
    measurements["f"] *= 0.5  # 100 N rms: 600 N is six standard deviations
    measurements["f"][6543] = 650.0
    python = controller.run(measurements)
    commands, tail, _ = run_c(build(controller, "limited", tmp_path, "double"), controller, measurements)
    (event,) = python.events
    assert event.sample == 6543 and event.channel == "f"
    assert tail[0] == event.sample and tail[1] == 1 and controller.inputs[int(tail[2])] == "f"
    assert tail[3] == event.value
    np.testing.assert_array_equal(commands[6543:, 0], 0.0)
    assert relative(commands[:, 0], python.commands["fc"]) <= 1e-9


def test_c_saturation_shut_off(tmp_path):
    system = ct.ss([[-10.0]], [[10.0]], [[1.0]], [[0.5]], inputs=["a1"], outputs=["u"])
    controller = DigitalController(system, fs=FS, dac={"u": Converter(1.0, 12)})
    y = {"a1": np.linspace(0.0, 2.0, 1000)}
    python = controller.run(y)
    commands, tail, _ = run_c(build(controller, "saturating", tmp_path, "double"), controller, y)
    (event,) = python.events
    assert event.reason == "saturation"
    assert tail[0] == event.sample and tail[1] == 2 and tail[3] == pytest.approx(event.value, rel=1e-15)
    np.testing.assert_array_equal(commands[:, 0], python.commands["u"])


def test_export_refuses_bad_names(chapter_8, tmp_path):
    controller = DigitalController(chapter_8, fs=FS)
    for name in ("2fast", "for", "a-b", ""):
        with pytest.raises(InputError) as error:
            export_c(controller, name, tmp_path)
        assert error.value.field == "name"
    with pytest.raises(InputError) as error:
        export_c(controller, "ok", tmp_path, precision="half")
    assert error.value.field == "precision"


COMMAND = Path(sys.executable).with_name("aseismic")


def run_cli(*args):
    """The installed command, as a user runs it."""
    return subprocess.run([str(COMMAND), *map(str, args)], capture_output=True, text=True, timeout=300)


def test_export_controller_command(chapter_8, tmp_path):
    model = write_model(tmp_path / "lqg.h5", chapter_8)
    out = tmp_path / "dsp"
    done = run_cli("export-controller", model, "--name", "lqg", "--rate", 1000, "--out", out,
                   "--adc", "f=800:12", "--dac", "fc=1e12:16", "--limit", "f=500", "--latency", 2e-4)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == ["lqg.c", "lqg.h"]
    header = (out / "lqg.h").read_text()
    assert "#define LQG_STATES 6" in header and "limit |value| <= 500" in header
    # the same controller through the library writes the same files
    expected = DigitalController(chapter_8, fs=FS, adc={"f": Converter(800.0, 12)}, dac={"fc": Converter(1e12, 16)},
                                 limits={"f": 500.0}, latency=2e-4, name="lqg")
    export_c(expected, "lqg", tmp_path / "library")
    assert (tmp_path / "library" / "lqg.c").read_text() == (out / "lqg.c").read_text()
    # a bad option: one line, exit 2
    bad = run_cli("export-controller", model, "--name", "lqg", "--rate", 1000, "--out", out, "--limit", "x9=1")
    assert bad.returncode == 2 and bad.stderr.startswith("aseismic: error: --limit: ") and bad.stderr.count("\n") == 1


def handle(argv):
    """Parse and run one command in this process (what ``main`` does before mapping errors)."""
    args = build_parser().parse_args(argv)
    args.handler(args)


def test_a_discrete_model_is_exported_as_is(chapter_8, tmp_path, capsys):
    discrete = tustin(chapter_8, FS)
    model = write_model(tmp_path / "discrete.h5", discrete)
    handle(["export-controller", str(model), "--name", "raw", "--rate", "1000", "--out", str(tmp_path), "--discrete"])
    as_is = DigitalController(ct.ss(discrete.A, discrete.B, discrete.C, discrete.D, 1 / FS,
                                    inputs=discrete.input_labels, outputs=discrete.output_labels), name="raw")
    export_c(as_is, "raw", tmp_path / "library")
    assert (tmp_path / "raw.c").read_text() == (tmp_path / "library" / "raw.c").read_text()
    assert "raw: 6 states" in capsys.readouterr().out


@pytest.mark.parametrize("args, field", [
    (["--rate", "-5"], "--rate"),
    (["--rate", "1000", "--limit", "f"], "--limit"),
    (["--rate", "1000", "--adc", "f=abc"], "--adc"),
    (["--rate", "1000", "--adc", "f=800:1"], "--adc"),
    (["--rate", "1000", "--dac", "q=1"], "--dac"),
    (["--rate", "1000", "--prewarp", "900"], "--prewarp"),
    (["--rate", "1000", "--latency", "-1"], "--latency"),
])
def test_export_controller_errors_name_the_option(chapter_8, tmp_path, args, field):
    model = write_model(tmp_path / "lqg.h5", chapter_8)
    with pytest.raises(AseismicError) as error:
        handle(["export-controller", str(model), "--name", "lqg", "--out", str(tmp_path / "dsp"), *args])
    assert error.value.field == field
    assert not (tmp_path / "dsp").exists()
