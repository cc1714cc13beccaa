"""Timing cases for ``aseismic bench``: each times a whole simulation after compilation, one
H2/LQG design with the Lyapunov rms of its closed loop, or a batch of runs through one parallel
compiled call (``ensemble/...``: also reported in runs per minute)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

from aseismic._blas import single_threaded_blas
from aseismic._validate import integer_in
from aseismic.errors import InputError
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulation.engine import simulate_many
from aseismic.simulation.strategies import StrategyRunner
from aseismic.studies import chapter_3, table_8_1
from aseismic.studies.chapter_3_examples import bracing

ENSEMBLE_RUNS = 64  # clipped-optimal runs per batched call


def _table_8_1_cases() -> dict[str, Callable[[], object]]:
    runner = StrategyRunner(table_8_1.setup(table_8_1.Options()))
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    clipped = dict(devices=[runner.damper(ClippedOptimal(runner.setup.v_max))],
                   controller=runner.controller(design))
    s = runner.setup
    common = dict(plant=runner.plant, step=s.step, sensor_noise=s.sensor_noise, seed=s.seed,
                  output_rate=runner.output_rate(), **clipped)
    calls = iter(range(10**9))

    def ensemble():
        """The El Centro record at amplitudes 1 ± a few per mille, new ones at every call, so each
        run is assembled and integrated afresh."""
        call = next(calls)
        amplitudes = [1.0 + 1e-3 * ((call * ENSEMBLE_RUNS + k) % 97 - 48) / 48 for k in range(ENSEMBLE_RUNS)]
        return simulate_many([dict(excitation=s.excitation.scaled(a)) for a in amplitudes], **common)

    return {
        "table-8.1/uncontrolled": lambda: runner.simulate(),
        "table-8.1/passive-on": lambda: runner.simulate(devices=[runner.damper(ConstantVoltage(runner.setup.v_max))]),
        "table-8.1/clipped-optimal": lambda: runner.simulate(**clipped),
        "ensemble/table-8.1-clipped": ensemble,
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


def _runs_per_call(name: str) -> int:
    return ENSEMBLE_RUNS if name.startswith("ensemble/") else 1


def run(runs: int = 20, selected: list[str] | None = None):
    """Yield one dict per case: ``case``, ``runs``, ``median_ms``, ``min_ms``, ``max_ms`` (wall
    time of one call); the ``ensemble/`` cases add ``runs_per_call``, ``runs_per_minute`` (from the
    median call) and ``cpu_ms_per_run`` (process time of all threads, median call)."""
    runs = integer_in(runs, 1, 10_000, "runs")
    available = cases()
    unknown = sorted(set(selected or []) - set(available))
    if unknown:
        raise InputError(f"unknown case(s) {unknown}; have {sorted(available)}", field="case")
    for name, case in available.items():
        if selected and name not in selected:
            continue
        case()  # compile and warm up
        times, cpu = [], []
        for _ in range(runs):
            start, start_cpu = time.perf_counter(), time.process_time()
            case()
            times.append(1e3 * (time.perf_counter() - start))
            cpu.append(1e3 * (time.process_time() - start_cpu))
        line = {"case": name, "runs": runs, "median_ms": round(statistics.median(times), 2),
                "min_ms": round(min(times), 2), "max_ms": round(max(times), 2)}
        per_call = _runs_per_call(name)
        if per_call > 1:
            line.update(runs_per_call=per_call,
                        runs_per_minute=round(per_call * 60e3 / statistics.median(times)),
                        cpu_ms_per_run=round(statistics.median(cpu) / per_call, 2))
        yield line
