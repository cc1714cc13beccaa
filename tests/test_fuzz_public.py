"""Property-based tests of public functions' arguments (issue 24 §4): any array shape, nan and inf,
empty and huge values, wrong types give a result or one InputError naming the argument, never
another exception."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from aseismic.devices import preset, simulate_prescribed
from aseismic.errors import InputError
from aseismic.excitation import GroundMotion, load_record
from aseismic.measure.faults import find_faults
from aseismic.simulation import Response
from aseismic.structures import ShearBuilding

FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
ARRAYS = hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=5), elements=FLOATS)
ANYTHING = (ARRAYS | FLOATS | st.integers(-(2**70), 2**70) | st.text(max_size=5) | st.none() | st.booleans()
            | st.lists(st.one_of(FLOATS, st.text(max_size=2), st.lists(FLOATS, max_size=3)), max_size=4)
            | st.dictionaries(st.text(max_size=3), FLOATS, max_size=2))


def result_or_input_error(call, *fields):
    """Run ``call``; an InputError must name one of ``fields`` (or a field below one)."""
    try:
        return call()
    except InputError as exc:
        assert exc.field and any(exc.field == f or exc.field.startswith(f"{f}.") or exc.field.startswith(f"{f}[")
                                 for f in fields), (exc.field, fields, exc)
        return None


@FUZZ
@given(mass=ANYTHING, stiffness=ANYTHING, damping=ANYTHING)
def test_shear_building(mass, stiffness, damping):
    result_or_input_error(lambda: ShearBuilding(mass=mass, stiffness=stiffness, damping=damping),
                          "mass", "stiffness", "damping")


@FUZZ
@given(name=st.text(max_size=4) | st.none() | st.integers(), dt=ANYTHING, acceleration=ANYTHING)
def test_ground_motion(name, dt, acceleration):
    result_or_input_error(lambda: GroundMotion(name, dt, acceleration), "name", "dt", "acceleration")


@FUZZ
@given(channels=st.dictionaries(st.sampled_from(["x", "xdot", "f", "v", "a"]), ARRAYS, max_size=4), fs=ANYTHING,
       motion=st.none() | st.just(("x", "xdot", "f")) | st.lists(st.text(max_size=2), max_size=4))
def test_find_faults(channels, fs, motion):
    result_or_input_error(lambda: find_faults(channels, fs, "t", commands=("v",), motion=motion),
                          "channels", "fs", "motion", "tests")


@FUZZ
@given(time=ANYTHING, displacement=ANYTHING, voltage=ANYTHING)
def test_prescribed_motion(time, displacement, voltage):
    model = preset("bouc-wen-1.5v")
    result_or_input_error(lambda: simulate_prescribed(model, time, displacement, voltage),
                          "time", "displacement", "voltage", "velocity", "step", "model")


@FUZZ
@given(values=st.dictionaries(st.sampled_from(["x", "y"]), ARRAYS, min_size=1, max_size=2))
def test_response_summaries(values):
    length = max((np.size(v) for v in values.values()), default=0)
    response = Response(np.arange(length) * 0.1, {k: np.ravel(v) for k, v in values.items()})
    for summary in (response.peaks, response.rms):
        found = result_or_input_error(summary, "channels")
        if found is not None:
            assert all(np.isfinite(value) for value in found.values())


@FUZZ
@given(text=st.text(max_size=200) | st.lists(FLOATS, max_size=50).map(lambda v: " ".join(map(str, v))),
       dt=ANYTHING, units=st.sampled_from(["g", "m/s2", "cm/s2", "furlongs", ""]) | st.none())
def test_load_record(tmp_path, text, dt, units):
    path = tmp_path / "record.txt"
    path.write_text(text, encoding="utf-8")
    result_or_input_error(lambda: load_record(path, dt=dt, units=units), "record", "dt", "units", "acceleration")


@pytest.mark.parametrize("shape", [(0,), (1,), (3, 0)])
def test_empty_channels_are_named(shape):
    response = Response(np.arange(0) * 0.1, {"x": np.zeros(shape).ravel()})
    result_or_input_error(response.peaks, "channels")
