"""The installed command: ``identify`` and ``identify-device`` outputs and one-line errors."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.io import write_tests
from aseismic.lab import csi_bracing_plant, shake_table_test

COMMAND = Path(sys.executable).with_name("aseismic")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(*arguments):
    return subprocess.run([str(COMMAND), *map(str, arguments)], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def identify_config(tmp_path_factory):
    directory = tmp_path_factory.mktemp("cli")
    plant = csi_bracing_plant(three_story_mr_benchmark())
    outputs = ["x1", "a1", "a2", "a3", "f"]
    write_tests(directory / "tests.h5", [
        shake_table_test(plant, "xg_dd", outputs, 120.0, 256.0, 1.0, (0.0, 50.0), seed=1, name="ground"),
        shake_table_test(plant, "u", outputs, 120.0, 256.0, 1e-3, (0.0, 50.0), seed=2, name="command")])
    text = (EXAMPLES / "identify" / "identify.toml").read_text()
    text = text.replace('"../../aseismic-out/example-identify/tests.h5"', '"tests.h5"').replace("averages = 36",
                                                                                            "averages = 8")
    path = directory / "identify.toml"
    path.write_text(text)
    return path


def test_identify_prints_the_modes_and_writes_the_model(identify_config, tmp_path):
    result = run("identify", identify_config, "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    assert "| 1 | 5.77" in result.stdout
    assert (tmp_path / "model.h5").is_file() and (tmp_path / "model.mat").is_file()
    assert json.loads((tmp_path / "fit.json").read_text())["reduced_order"] == 7


def test_identify_errors_are_one_line(identify_config, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(identify_config.read_text().replace("order = 7", "order = 20")
                   .replace('"tests.h5"', f'"{identify_config.parent / "tests.h5"}"'))
    result = run("identify", bad)
    assert result.returncode == 2
    assert result.stderr.strip().count("\n") == 0 and "reduction.order" in result.stderr
    result = run("identify", tmp_path / "missing.toml")
    assert result.returncode == 2 and "config" in result.stderr


def test_identify_device(tmp_path):
    write_tests(tmp_path / "damper.h5", section_7_4_tests(preset("table-7.2"), duration=1.0))
    config = tmp_path / "device.toml"
    config.write_text('data = "damper.h5"\nmodels = ["bingham"]\nvalidation_tests = ["held-out"]\n'
                      'fit_tests = ["step", "random-motion"]\n')
    result = run("identify-device", config, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert "bingham" in result.stdout and "E_t" in result.stdout
    assert json.loads((tmp_path / "out" / "parameters-bingham.json").read_text())["model"] == "bingham"
    config.write_text('data = "damper.h5"\nmodels = ["bingham"]\n[fit.bounds.bingham]\nc0 = [1.0, 2.0]\n')
    result = run("identify-device", config)
    assert result.returncode == 2 and "fit.bounds.bingham.c0" in result.stderr
