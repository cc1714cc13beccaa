"""Timing cases for ``aseismic bench``: each times a whole simulation after compilation, one
H2/LQG design with the Lyapunov rms of its closed loop, or a batch of runs through one parallel
compiled call (``ensemble/...``: also reported in runs per minute)."""

from __future__ import annotations

import statistics
import time

from aseismic._validate import integer_in
from aseismic.dissertation.benchmarks import ENSEMBLE_RUNS, cases
from aseismic.errors import InputError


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
