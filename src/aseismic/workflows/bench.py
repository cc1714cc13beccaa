"""Timing cases for ``aseismic bench``: each times a whole simulation after compilation, one
H2/LQG design with the Lyapunov rms of its closed loop, a batch of runs through one parallel
compiled call (``ensemble/...``: also reported in runs per minute), and, in a checkout with the
shared data beside it, the generalized MR damper model's fit to the measured test
(``identify-device/ranran-generalized``)."""

from __future__ import annotations

import functools
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from aseismic._validate import integer_in
from aseismic.dissertation.benchmarks import ENSEMBLE_RUNS
from aseismic.dissertation.benchmarks import cases as simulation_cases
from aseismic.errors import InputError

SLOW_CASE_RUNS = 3  # timed runs of a case of seconds (the damper fit), whatever --runs asks
RANRAN_CONFIG = Path(__file__).resolve().parents[3] / "examples" / "identify-device" / "ranran.toml"


def _identify_device_cases() -> dict[str, Callable[[], object]]:
    """``aseismic identify-device examples/identify-device/ranran.toml``'s fit (the generalized
    model on 60 % of the measured test of ``shared/data/mr-damper``), read at its first call; none
    where the example or the data are not there (an installed package has neither)."""
    data = RANRAN_CONFIG.parents[3] / "shared" / "data" / "mr-damper" / "ranran_50.csv"
    if not (RANRAN_CONFIG.is_file() and data.is_file()):
        return {}

    @functools.cache
    def fitter():
        from aseismic.workflows.identify_device import fit_case

        return fit_case(RANRAN_CONFIG)

    return {"identify-device/ranran-generalized": lambda: fitter()()}


def cases() -> dict[str, Callable[[], object]]:
    """Every case by name: the simulations and designs (:func:`aseismic.dissertation.benchmarks.cases`)
    and the damper fit where its data are."""
    return {**simulation_cases(), **_identify_device_cases()}


def _runs_per_call(name: str) -> int:
    return ENSEMBLE_RUNS if name.startswith("ensemble/") else 1


def _timed_runs(name: str, runs: int) -> int:
    """``runs``, or at most ``SLOW_CASE_RUNS`` for a case of seconds (``identify-device/...``)."""
    return min(runs, SLOW_CASE_RUNS) if name.startswith("identify-device/") else runs


def run(runs: int = 20, selected: list[str] | None = None):
    """Yield one dict per case: ``case``, ``runs`` (``runs``, at most ``SLOW_CASE_RUNS`` for the
    damper fit), ``median_ms``, ``min_ms``, ``max_ms`` (wall time of one call); the ``ensemble/``
    cases add ``runs_per_call``, ``runs_per_minute`` (from the median call) and ``cpu_ms_per_run``
    (process time of all threads, median call)."""
    runs = integer_in(runs, 1, 10_000, "runs")
    available = cases()
    unknown = sorted(set(selected or []) - set(available))
    if unknown:
        raise InputError(f"unknown case(s) {unknown}; have {sorted(available)}", field="case")
    for name, case in available.items():
        if selected and name not in selected:
            continue
        case()  # compile and warm up
        times, cpu, count = [], [], _timed_runs(name, runs)
        for _ in range(count):
            start, start_cpu = time.perf_counter(), time.process_time()
            case()
            times.append(1e3 * (time.perf_counter() - start))
            cpu.append(1e3 * (time.process_time() - start_cpu))
        line = {"case": name, "runs": count, "median_ms": round(statistics.median(times), 2),
                "min_ms": round(min(times), 2), "max_ms": round(max(times), 2)}
        per_call = _runs_per_call(name)
        if per_call > 1:
            line.update(runs_per_call=per_call,
                        runs_per_minute=round(per_call * 60e3 / statistics.median(times)),
                        cpu_ms_per_run=round(statistics.median(cpu) / per_call, 2))
        yield line
