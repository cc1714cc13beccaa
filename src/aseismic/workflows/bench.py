"""Timing cases for ``aseismic bench``: each times a whole simulation after compilation, or one
H2/LQG design with the Lyapunov rms of its closed loop."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

from aseismic._blas import single_threaded_blas
from aseismic._validate import integer_in
from aseismic.errors import InputError
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulate import Controller
from aseismic.simulate.strategies import StrategyRunner
from aseismic.studies import chapter_3, table_8_1
from aseismic.studies.chapter_3_examples import bracing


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


def _lqg_lyapunov_cases() -> dict[str, Callable[[], object]]:
    """Controller 1A of Table 3.2: the H2/LQG design on the 7-state active-bracing Model 1 (two
    Riccati equations) and the rms responses of the 14-state closed loop (one Lyapunov equation),
    with OpenBLAS's default threads and with one thread (what the authority tuning uses)."""
    designer = chapter_3.Designer(bracing(), chapter_3.Options())
    channels = designer.example.channels

    def design_and_rms():
        return designer.responses(designer.closed_loop(1, "A", 1e-5), channels)

    def single_threaded():
        with single_threaded_blas():
            return design_and_rms()

    return {"chapter-3/lqg+lyapunov-14": design_and_rms, "chapter-3/lqg+lyapunov-14/one-blas-thread": single_threaded}


def cases() -> dict[str, Callable[[], object]]:
    return {**_table_8_1_cases(), **_lqg_lyapunov_cases()}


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
