"""The tolerances the laboratory tables state for their cells, by one scheme for every chapter.

A table judges what it prints (issue 21): each seed number carries a stated tolerance unless its
note says why it has none (an identified parameter the records do not determine, a suspect seed
cell). The tolerance of a cell comes from the first of these that applies:

1. **Calibrated** (the one number an unknown is fitted to): the calibration's own tolerance, so the
   table shows that the search converged (1 % for a level, 5 % for an authority or a force).
2. **An acceptance stated as a percent of the value** (an uncontrolled peak within 15 %, a passive
   peak within 25 %): that percent.
3. **An acceptance stated as a reduction in points** (controlled reductions within ±10 points):
   on a table that prints the reduction, the reduction row carries the points; on one that prints
   only the responses, the response cell carries the same band read on the seed's own baseline,
   :func:`reduction_band`: ``|ours − seed| ≤ points/100 · |seed's uncontrolled|``.
4. **A predicted cell no acceptance names** (a floor the acceptance does not list, an actuator
   stroke): the widest percent the chapter's acceptance states for a predicted response (rule 2), so
   no cell is judged more strictly than the acceptance judges its neighbours.
"""

from __future__ import annotations

import math

from aseismic.errors import InputError
from aseismic.results import Table

__all__ = ["reduction_band", "unjudged_cells"]


def reduction_band(points: float, seed_baseline: float | None, seed_value: float | None) -> float | None:
    """The percent of a response's seed value that a reduction band of ``points`` allows.

    A reduction ``R = 100 (1 − V/U)`` within ±``points`` of the seed's, with the baseline ``U`` held
    at the seed's, is ``|V − V_seed| ≤ points/100 · |U_seed|``, which as a percent of ``V_seed`` is
    ``points · |U_seed| / |V_seed|`` (rounded to 0.1 %).

    Parameters
    ----------
    points : float
        The reduction's band, in points (``10.0`` for ±10 points).
    seed_baseline : float or None
        The seed's uncontrolled value of the response ``U_seed``, any unit.
    seed_value : float or None
        The seed's value of the response in the controlled case ``V_seed``, the unit of
        ``seed_baseline``.

    Returns
    -------
    float or None
        The tolerance in percent of ``seed_value``; None where either seed value is missing or the
        controlled one is zero (no percent of it can be stated).

    Raises
    ------
    InputError
        If ``points`` is negative or not finite (field ``points``).

    Examples
    --------
    Controlled x3 of 0.318 cm against an uncontrolled 1.249 cm, ±10 points of reduction:

    >>> reduction_band(10.0, 1.249, 0.318)
    39.3
    """
    if not math.isfinite(points) or points < 0:
        raise InputError(f"points must be a finite number ≥ 0, not {points!r}", field="points")
    if seed_baseline is None or seed_value is None or seed_value == 0:
        return None
    return round(points * abs(seed_baseline) / abs(seed_value), 1)


def unjudged_cells(table: Table) -> list[tuple[str, str]]:
    """The seed numbers of ``table`` that carry no stated tolerance, as (row label, column) pairs.

    Parameters
    ----------
    table : Table
        A reproduced table.

    Returns
    -------
    list of (str, str)
        Each seed number (a printed value, not a dash) whose column states neither a percent nor a
        points tolerance, in row order.

    Examples
    --------
    >>> from aseismic.results import Row, Table
    >>> table = Table("1", "t", ["a", "b"], [Row("x", [1.0, 2.0], [1.1, 2.2], tolerance=[10.0, None])])
    >>> unjudged_cells(table)
    [('x', 'b')]
    """
    return [(row.label, column) for row in table.rows
            for column, seed, percent, points in zip(table.columns, row.seed, row.tolerances(), row.points())
            if seed is not None and percent is None and points is None]
