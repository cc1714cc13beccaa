"""GroundMotion: validation, derived quantities, scaling, time compression, interpolation."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aseismic.errors import InputError
from aseismic.excitation import GroundMotion


def motion(**changes):
    fields = dict(name="test", dt=0.1, acceleration=[0.0, 1.0, -3.0, 2.0])
    fields["provenance"] = {"source": "unit test"}
    fields.update(changes)
    return GroundMotion(**fields)


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"name": ""}, "name"),
        ({"name": "   "}, "name"),
        ({"name": 3}, "name"),
        ({"dt": 0.0}, "dt"),
        ({"dt": -0.01}, "dt"),
        ({"dt": float("nan")}, "dt"),
        ({"dt": float("inf")}, "dt"),
        ({"dt": "fast"}, "dt"),
        ({"acceleration": []}, "acceleration"),
        ({"acceleration": [[1.0, 2.0]]}, "acceleration"),
        ({"acceleration": 1.0}, "acceleration"),
        ({"acceleration": [0.0, np.nan]}, "acceleration"),
        ({"acceleration": [0.0, np.inf]}, "acceleration"),
        ({"acceleration": ["a", "b"]}, "acceleration"),
        ({"provenance": ["not", "a", "mapping"]}, "provenance"),
    ],
)
def test_bad_construction_names_the_field(changes, field):
    with pytest.raises(InputError) as error:
        motion(**changes)
    assert error.value.field == field


def test_properties():
    m = motion()
    assert len(m) == 4
    np.testing.assert_allclose(m.time, [0.0, 0.1, 0.2, 0.3])
    assert m.duration == pytest.approx(0.3)  # the last sample's time, (n - 1) dt
    assert m.peak == 3.0
    assert m.peak_time == pytest.approx(0.2)
    assert GroundMotion("one", 0.5, [2.0]).duration == 0.0


def test_record_is_immutable_and_owns_its_samples():
    samples = np.array([0.0, 1.0, 2.0])
    m = GroundMotion("m", 0.1, samples, {"corrections": ["x"]})
    samples[0] = 99.0
    assert m.acceleration[0] == 0.0
    with pytest.raises(ValueError):
        m.acceleration[0] = 1.0
    with pytest.raises(AttributeError):
        m.dt = 0.2
    with pytest.raises(TypeError):
        m.provenance["source"] = "changed"
    assert m.provenance["corrections"] == ("x",)


def test_equality_compares_values():
    assert motion() == motion()
    assert motion() != motion(dt=0.2)
    assert motion() != motion(acceleration=[0.0, 1.0, -3.0, 2.5])
    assert "samples=4" in repr(motion())


def test_scaled():
    m = motion().scaled(2.0).scaled(0.25)
    np.testing.assert_allclose(m.acceleration, [0.0, 0.5, -1.5, 1.0])
    assert m.dt == 0.1
    assert m.provenance["amplitude"] == pytest.approx(0.5)
    assert m.provenance["source"] == "unit test"
    assert motion().provenance == {"source": "unit test"}  # the original is untouched


def test_time_compressed_keeps_the_samples():
    original = motion()
    fast = original.time_compressed(5)
    assert fast.dt == pytest.approx(0.02)
    np.testing.assert_array_equal(fast.acceleration, original.acceleration)
    assert fast.duration == pytest.approx(original.duration / 5)
    assert fast.peak_time == pytest.approx(original.peak_time / 5)
    assert fast.time_compressed(2).provenance["time_scale"] == pytest.approx(10.0)


@pytest.mark.parametrize("method, argument", [("scaled", 0.0), ("scaled", -1.0), ("scaled", "x"),
                                              ("time_compressed", 0), ("time_compressed", np.inf)])
def test_bad_factors(method, argument):
    field = "amplitude" if method == "scaled" else "factor"
    with pytest.raises(InputError) as error:
        getattr(motion(), method)(argument)
    assert error.value.field == field


def test_at_interpolates_and_is_zero_outside():
    m = motion()
    assert m.at(0.05) == pytest.approx(0.5)
    assert isinstance(m.at(0.05), float)
    assert m.at(0.25) == pytest.approx(-0.5)
    assert m.at(-0.01) == 0.0
    assert m.at(0.31) == 0.0
    assert m.at(m.duration) == 2.0
    assert m.at(0.3) == pytest.approx(2.0)
    np.testing.assert_allclose(m.at(np.array([[0.1, 0.2]])), [[1.0, -3.0]])
    with pytest.raises(InputError) as error:
        m.at(np.nan)
    assert error.value.field == "t"


@given(st.lists(st.floats(-50, 50), min_size=1, max_size=30), st.floats(1e-4, 1.0))
def test_at_reproduces_the_samples(samples, dt):
    m = GroundMotion("h", dt, samples)
    np.testing.assert_allclose(m.at(m.time), samples, atol=1e-9)
