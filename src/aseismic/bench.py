"""Timing cases for ``aseismic bench``: each times a whole simulation after compilation."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

from aseismic._validate import integer_in
from aseismic.errors import InputError
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulate import Controller
from aseismic.studies import table_8_1
from aseismic.studies.semiactive import StrategyRunner


def _table_8_1_cases() -> dict[str, Callable[[], object]]:
    runner = StrategyRunner(table_8_1.setup(table_8_1.Options()))
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    clipped = dict(devices=[runner.damper(ClippedOptimal(runner.setup.v_max))],
                   controller=Controller(design.controller, runner.setup.sample_rate))
    return {
        "table-8.1/uncontrolled": lambda: runner.simulate(),
        "table-8.1/passive-on": lambda: runner.simulate(devices=[runner.damper(ConstantVoltage(runner.setup.v_max))]),
        "table-8.1/clipped-optimal": lambda: runner.simulate(**clipped),
    }


def cases() -> dict[str, Callable[[], object]]:
    return _table_8_1_cases()


def run(runs: int = 20, selected: list[str] | None = None):
    """Yield one dict per case: ``case``, ``runs``, ``median_ms``, ``min_ms``, ``max_ms``."""
    runs = integer_in(runs, 1, 10_000, "runs")
    available = cases()
    unknown = sorted(set(selected or []) - set(available))
    if unknown:
        raise InputError(f"unknown case(s) {unknown}; have {sorted(available)}", field="case")
    for name, case in available.items():
        if selected and name not in selected:
            continue
        case()  # compile and warm up
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            case()
            times.append(1e3 * (time.perf_counter() - start))
        yield {"case": name, "runs": runs, "median_ms": round(statistics.median(times), 2),
               "min_ms": round(min(times), 2), "max_ms": round(max(times), 2)}
