"""In-place damper tests on the chapter 9 rig: records in identify-device's layout, consistent with
the rig's damper, and bad input."""

import numpy as np
import pytest

from aseismic.dissertation.chapter_9.rig import notre_dame_damper
from aseismic.errors import InputError
from aseismic.identify.damper import DamperTest, damper_norms
from aseismic.io import write_tests
from aseismic.lab.in_place import in_place_test, step_command, table_drive, velocity_estimate
from aseismic.workflows import identify_device


@pytest.fixture(scope="module")
def rig():
    return notre_dame_damper()


@pytest.fixture(scope="module")
def record(rig):
    return in_place_test(rig, step_command(2000, 2000.0, 0.5, 0.0, 2.25), rms=1.0, band=(0.0, 20.0), duration=1.0,
                         fs=2000.0, seed=4, name="step")


def test_record_holds_the_damper_channels_and_the_floors(record, rig):
    assert set(record.channels) == {"x", "xdot", "v", "f", "xg_dd", "a1", "a2", "a3"}
    assert record.fs == 2000.0 and len(record) == 2000
    assert record["v"][:900] == pytest.approx(0.0, abs=0.01) and record["v"][1100:] == pytest.approx(2.25, abs=0.01)
    # the preload: floor 1 deflected, the force ring reading about -k1 x0 at rest
    assert record["x"][0] > 0 and record["f"][0] == pytest.approx(-rig.damper.k1 * rig.damper.x0, rel=0.02)


def test_the_rigs_damper_predicts_its_own_record(record, rig):
    """Sensors, converters, the velocity estimate and the current driver leave the truth's E_t small."""
    assert damper_norms(rig.damper, DamperTest.from_record(record)).E_t < 0.05


def test_identify_device_reads_the_records(record, tmp_path):
    write_tests(tmp_path / "in-place.h5", [record])
    config = tmp_path / "run.toml"
    config.write_text(f'data = "{tmp_path / "in-place.h5"}"\nmodels = ["generalized"]\n[fit]\nsplit = 0.5\n')
    setup = identify_device.load(config)
    assert [t.name for t in setup.fit_tests] == ["step[0:0.5]"]
    assert setup.fit_tests[0].velocity == pytest.approx(record["xdot"][:1000])


def test_velocity_estimate_of_a_sinusoid():
    fs, time = 2000.0, np.arange(4000) / 2000.0
    estimate = velocity_estimate(1e-3 * np.sin(2 * np.pi * 10.0 * time), fs)
    exact = 2 * np.pi * 10.0 * 1e-3 * np.cos(2 * np.pi * 10.0 * time)
    assert np.max(np.abs(estimate - exact)[100:-100]) < 1e-3 * np.max(exact)


@pytest.mark.parametrize("call, field", [
    (lambda rig: in_place_test("rig", 0.0, rms=1.0, band=(0, 20), duration=1.0, fs=2000.0, seed=0, name="t"), "rig"),
    (lambda rig: in_place_test(rig, 0.0, rms=1.0, band=(0, 20), duration=1.0, fs=3000.0, seed=0, name="t"), "fs"),
    (lambda rig: in_place_test(rig, 0.0, rms=1.0, band=(0, 20), duration=0.4, fs=2000.0, seed=0, name="t"),
     "duration"),
    (lambda rig: in_place_test(rig, np.zeros(5), rms=1.0, band=(0, 20), duration=1.0, fs=2000.0, seed=0, name="t"),
     "voltage"),
    (lambda rig: in_place_test(rig, 0.0, rms=-1.0, band=(0, 20), duration=1.0, fs=2000.0, seed=0, name="t"), "rms"),
    (lambda rig: table_drive(rig, 1.0, (0, 20), 1, 0), "samples"),
    (lambda rig: velocity_estimate(np.zeros(100), 2000.0, cutoff=1500.0), "cutoff"),
    (lambda rig: step_command(10, 2000.0, -1.0, 0.0, 2.25), "at"),
])
def test_bad_input_names_the_field(rig, call, field):
    with pytest.raises(InputError) as error:
        call(rig)
    assert error.value.field == field
