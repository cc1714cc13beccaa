"""Authority tuning: find the control weight that makes a design reach a target."""

from __future__ import annotations

import math
from collections.abc import Callable

from aseismic._validate import positive
from aseismic.errors import DesignError


def weight_for_target(measure: Callable[[float], float], target: float, low: float, high: float,
                      relative_tolerance: float = 1e-3, max_iterations: int = 60) -> float:
    """The control weight r in [low, high] at which ``measure(r)`` equals ``target``.

    ``measure`` must decrease with r (a heavier weight on the control force gives less force);
    the search bisects in log r.
    """
    target = positive(target, "target")
    low, high = positive(low, "low"), positive(high, "high")
    at_low, at_high = measure(low), measure(high)
    if not at_high <= target <= at_low:
        raise DesignError(f"target {target:g} is outside [{at_high:g}, {at_low:g}] reached for r in "
                          f"[{low:g}, {high:g}]", field="target")
    for _ in range(max_iterations):
        middle = math.sqrt(low * high)
        value = measure(middle)
        if abs(value - target) <= relative_tolerance * target:
            return middle
        low, high = (middle, high) if value > target else (low, middle)
    return math.sqrt(low * high)
