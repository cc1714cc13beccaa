"""Authority tuning: match a target force, or report the instability met first (the seed's dashes)."""

import math

import pytest

from aseismic.design import match_authority
from aseismic.errors import DesignError


def force(r: float) -> float:
    """A decreasing measure: 1/√r."""
    return 1.0 / math.sqrt(r)


def test_reaches_the_target_within_tolerance():
    match = match_authority(force, 1e3, start=1.0, stop=1e-12)
    assert match.reached and match.margin is None
    assert force(match.weight) == pytest.approx(1e3, rel=1e-4)


def test_reports_an_instability_met_before_the_target():
    """Unstable below r = 1e-4, where the force has reached only 100."""
    def measure(r):
        return None if r < 1e-4 else force(r)

    match = match_authority(measure, 1e3, start=1.0, stop=1e-12)
    assert not match.reached
    assert match.weight == pytest.approx(1e-4, rel=1e-9) and match.value == pytest.approx(100.0, rel=1e-6)


def test_a_force_reached_only_at_the_stability_boundary_is_not_reached():
    """The force grows without bound as the loop nears instability at r* = 1e-4: any target is met in a
    sliver of weights beside r*, narrower than the resolution."""
    def measure(r):
        return None if r <= 1e-4 else 10.0 / math.sqrt(r / 1e-4 - 1.0)

    match = match_authority(measure, 1e6, start=1.0, stop=1e-12)
    assert not match.reached and match.margin < 1e-3
    resolved = match_authority(measure, 20.0, start=1.0, stop=1e-12)
    assert resolved.reached and resolved.value == pytest.approx(20.0, rel=1e-3)
    assert resolved.margin is None or resolved.margin > 1e-3


def test_first_crossing_wins_over_a_later_dip():
    """Non-monotonic: the force rises through the target, falls again, and rises later."""
    def measure(r):
        x = -math.log10(r)
        return 50.0 + 100.0 * math.exp(-((x - 3.0) ** 2)) + (10.0 * (x - 8.0) if x > 8.0 else 0.0)

    match = match_authority(measure, 120.0, start=1.0, stop=1e-12)
    assert match.reached and 1e-3 < match.weight < 1e-1


def test_start_already_beyond_the_target_is_an_error():
    with pytest.raises(DesignError) as error:
        match_authority(force, 0.5, start=1.0, stop=1e-3)
    assert error.value.field == "start"

