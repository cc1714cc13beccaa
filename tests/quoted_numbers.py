"""What a strict xfail's reason quotes, held to the test module's own run (issue 21, finding 8).

A strict xfail asserts the seed's acceptance and its reason quotes what the run measured. Each quoted
number lives in the module's ``QUOTED`` mapping, is written into the reason by :func:`written`, and
is held by the module's companion test through :func:`assert_holds`, so a reason cannot go stale.
A key whose last element ends in ``" %"`` is a percentage (a reduction, a damping ratio) and holds in
points; every other quoted number holds relative to itself.
"""

import pytest

RELATIVE = 0.03
"""A quoted value holds within 3 % of the run's."""

POINTS = 1.5
"""A quoted percentage holds within 1.5 points of the run's."""


def in_points(key):
    """Whether the quoted number under ``key`` (a tuple) is a percentage, held in points."""
    return key[-1].endswith(" %")


def written(value):
    """``value`` as a reason writes it: whole numbers from 100 up, three significant digits below."""
    return f"{value:.0f}" if abs(value) >= 100 else f"{value:#.3g}"


def assert_holds(measured, quoted, key):
    """Assert that the run's ``measured`` value is the ``quoted`` one, within its band."""
    if in_points(key):
        assert measured == pytest.approx(quoted, abs=POINTS), key
    else:
        assert measured == pytest.approx(quoted, rel=RELATIVE), key
