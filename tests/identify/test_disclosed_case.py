"""The identification issue's rig "a", measured and judged exactly as its maintainers do (issue 26):
``shared/cases/identify_rig_a.py`` writes the records (600 s at 1 kHz per input, both inputs played
through a zero-order hold) and an ``identify.toml``; ``aseismic identify`` runs on them with equal
weights and with ``u`` weighted x10; ``--judge`` holds the model against the truth (1 dB, 10
degrees, modes within 0.2 %). Before the identification took the hold out it missed by 1.01 dB /
7.7 degrees at u -> f near 7.62 Hz, with its modes 0.07 % off; now 0.10 dB / 0.6 degrees, 0.010 %.
Skipped when the shared folder is absent."""

import subprocess
import sys

import pytest

from aseismic.io import write_model
from aseismic.workflows import identify as workflow


@pytest.fixture(scope="module")
def case(tmp_path_factory, rig_a_script):
    script = rig_a_script
    directory = tmp_path_factory.mktemp("rig-a")
    subprocess.run([sys.executable, str(script), str(directory)], check=True)
    return script, directory


@pytest.mark.parametrize("u_weight", [1.0, 10.0])
def test_the_disclosed_rig_passes_its_judge(case, u_weight):
    script, directory = case
    config = directory / "identify.toml"
    text = config.read_text()
    assert "weights = { xg_dd = 1.0, u = 1.0 }" in text
    run = directory / f"u-weighted-{u_weight:g}"
    run.mkdir()
    (run / "records.h5").symlink_to(directory / "records.h5")
    (run / "identify.toml").write_text(text.replace("u = 1.0 }", f"u = {u_weight} }}"))
    setup = workflow.load(run / "identify.toml")
    found, result = workflow.run(setup)
    assert result.data["hold"] == {"xg_dd": "zoh", "u": "zoh"}
    (run / "out").mkdir()
    write_model(run / "out" / "model.h5", found.reduced)  # what the judge reads of the run's outputs
    judged = subprocess.run([sys.executable, str(script), "--judge", str(run)], capture_output=True, text=True)
    assert judged.returncode == 0, judged.stdout + judged.stderr
