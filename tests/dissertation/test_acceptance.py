"""The tolerance scheme of the laboratory tables: a reduction's band read on a response's value."""

import pytest

from aseismic.dissertation.acceptance import reduction_band, unjudged_cells
from aseismic.errors import InputError
from aseismic.results import Row, Table


def test_a_response_at_the_band_edge_is_the_reduction_band_off_the_seeds():
    baseline, seed = 1.249, 0.318
    tolerance = reduction_band(10.0, baseline, seed)
    edge = seed * (1.0 + tolerance / 100.0)
    reduction = 100.0 * (1.0 - seed / baseline)
    at_edge = 100.0 * (1.0 - edge / baseline)
    assert reduction - at_edge == pytest.approx(10.0, abs=0.01)  # 0.1 % rounding of the tolerance


def test_no_band_without_both_seed_values_or_for_a_zero_value():
    assert reduction_band(10.0, None, 0.3) is None
    assert reduction_band(10.0, 1.0, None) is None
    assert reduction_band(10.0, 1.0, 0.0) is None


@pytest.mark.parametrize("points", [-1.0, float("nan"), float("inf")])
def test_a_band_must_be_finite_and_not_negative(points):
    with pytest.raises(InputError) as raised:
        reduction_band(points, 1.0, 0.5)
    assert raised.value.field == "points"


def test_unjudged_cells_are_the_seed_numbers_with_neither_tolerance():
    table = Table("1", "t", ["a", "b", "c"], [Row("x", [1.0, 2.0, 3.0], [1.1, None, 3.3], tolerance=[5.0, None, None]),
                                              Row("y", [1.0, 2.0, 3.0], [1.0, 2.0, 3.0],
                                                  tolerance_points=[None, 3.0, None])])
    assert unjudged_cells(table) == [("x", "c"), ("y", "a"), ("y", "c")]
