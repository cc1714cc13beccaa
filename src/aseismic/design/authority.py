"""Authority tuning: find the control weight that makes a design reach a target."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic._validate import integer_in, positive
from aseismic.errors import DesignError, InputError


@dataclass(frozen=True)
class AuthorityMatch:
    """The outcome of :func:`match_authority`.

    ``reached``: a stable design meets the target, at control weight ``weight`` with ``value``.
    Otherwise the designs went unstable first: ``weight`` is the last stable weight found before the
    instability and ``value`` what it gave. ``margin`` is the relative distance in weight from
    ``weight`` to the nearest unstable design met (None when none was met).

    Parameters
    ----------
    reached : bool
        Whether a stable design met the target.
    weight : float
        The control weight r found (in the unit the caller's ``measure`` takes).
    value : float
        What ``measure`` gave at ``weight``.
    target : float
        The target sought.
    margin : float, optional
        ``weight / r_unstable − 1`` for the nearest unstable weight met; None when none was.

    Examples
    --------
    >>> import aseismic as asc
    >>> match = asc.match_authority(lambda r: r ** -0.5, 10.0, start=1.0, stop=1e-4)
    >>> match.reached, round(match.weight, 4), match.margin
    (True, 0.01, None)
    """

    reached: bool
    weight: float
    value: float
    target: float
    margin: float | None = None


def match_authority(measure: Callable[[float], float | None], target: float, *, start: float, stop: float,
                    steps_per_decade: int = 2, relative_tolerance: float = 1e-4,
                    boundary_resolution: float = 1e-3) -> AuthorityMatch:
    """Lower the control weight r from ``start`` towards ``stop`` until ``measure(r)`` reaches ``target``.

    ``measure`` returns the quantity to match (an rms force) of the design at weight r, or None when
    that design's closed loop is unstable. Authority grows as r falls, but not always monotonically,
    and designs based on poor models go unstable on the way: the search scans r downwards in
    ``steps_per_decade`` steps, and at the first step that reaches the target or goes unstable it
    bisects (log r) between that step and the previous one. An instability met before the target is
    reported, not skipped (the seed's dashes). Near an instability the rms force grows without
    bound, so any target is "met" in a thin band of weights next to it: a match closer than
    ``boundary_resolution`` (relative, in r) to an unstable design counts as not reached.

    Parameters
    ----------
    measure : callable
        ``measure(r) -> float or None``: the quantity to match at weight r (None: unstable).
    target : float
        The value to reach, positive (in ``measure``'s unit).
    start, stop : float
        The weights to scan from and down to, positive, ``stop < start``.
    steps_per_decade : int, optional
        Scan steps per decade of r, 1 to 100.
    relative_tolerance : float, optional
        A match is within ``relative_tolerance · target`` of the target.
    boundary_resolution : float, optional
        The relative distance in r from an unstable design below which a match does not count,
        positive.

    Returns
    -------
    AuthorityMatch
        The weight found and whether it reached the target.

    Raises
    ------
    InputError
        On ``target``, ``start``, ``stop``, ``steps_per_decade`` or ``boundary_resolution`` when out
        of range.
    DesignError
        On ``start`` when the first design is already at or beyond the target or unstable; on
        ``stop`` when the target is not reached down to ``stop``.

    Examples
    --------
    >>> import aseismic as asc
    >>> match = asc.match_authority(lambda r: r ** -0.5, 10.0, start=1.0, stop=1e-4)  # rms ∝ r^-½
    >>> match.reached, round(match.weight, 4), round(match.value, 3)
    (True, 0.01, 9.999)
    """
    target = positive(target, "target")
    start, stop = positive(start, "start"), positive(stop, "stop")
    if stop >= start:
        raise InputError(f"must be below start ({start:g})", field="stop")
    steps_per_decade = integer_in(steps_per_decade, 1, 100, "steps_per_decade")
    resolution = positive(boundary_resolution, "boundary_resolution")
    with single_threaded_blas():
        return _search(measure, target, start, stop, steps_per_decade, relative_tolerance, resolution)


def _search(measure, target, start, stop, steps_per_decade, relative_tolerance, resolution) -> AuthorityMatch:
    previous, previous_value = start, measure(start)
    if previous_value is None or previous_value >= target:
        raise DesignError(f"the design at r = {start:g} already gives {previous_value} (unstable if None), at or "
                          f"beyond the target {target:g}: start from a larger weight", field="start")
    for weight in np.logspace(math.log10(start), math.log10(stop), _steps(start, stop, steps_per_decade))[1:]:
        value = measure(weight)
        if value is None or value >= target:
            match = _bisect(measure, target, weight, previous, previous_value, value is None, relative_tolerance)
            resolved = match.margin is None or match.margin >= resolution
            return match if resolved else AuthorityMatch(False, match.weight, match.value, target, match.margin)
        previous, previous_value = weight, value
    raise DesignError(f"the target {target:g} is not reached down to r = {stop:g} (last {previous_value:g})",
                      field="stop")


def _steps(start: float, stop: float, per_decade: int) -> int:
    return 1 + max(1, math.ceil(per_decade * math.log10(start / stop)))


def _bisect(measure, target, low, high, high_value, low_unstable, relative_tolerance) -> AuthorityMatch:
    """Between ``low`` (at or beyond the target, or unstable) and ``high`` (stable, below it)."""
    unstable = low if low_unstable else None
    for _ in range(200):
        middle = math.sqrt(low * high)
        value = measure(middle)
        if value is None:
            unstable = middle
        elif abs(value - target) <= relative_tolerance * target:
            return AuthorityMatch(True, middle, value, target, _margin(middle, unstable))
        if value is None or value > target:
            low = middle
        else:
            high, high_value = middle, value
        if high / low - 1.0 < 1e-12:
            break
    return AuthorityMatch(False, high, high_value, target, _margin(high, unstable))


def _margin(weight: float, unstable: float | None) -> float | None:
    return None if unstable is None else weight / unstable - 1.0
