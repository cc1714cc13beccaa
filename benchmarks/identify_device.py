"""Damper identification timing: the generalized model fitted to the first 60 % of the measured
prototype test (``examples/identify-device/ranran.toml``, as ``aseismic identify-device`` fits it),
after compilation, the record read once (:func:`aseismic.workflows.identify_device.fit_case`).

Run: ``python benchmarks/identify_device.py [RUNS] [CONFIG]`` (default 3 runs of ranran.toml; the
config's ``data`` path is relative to it). Prints one JSON line with the median and range of the
fit's wall time, the model runs it took and the wall time per run. Nothing here passes or fails on
time.
"""

import json
import platform
import statistics
import sys
import time
from pathlib import Path

from aseismic.workflows.identify_device import fit_case

CONFIG = Path(__file__).resolve().parents[1] / "examples" / "identify-device" / "ranran.toml"


def main(runs: int, config: Path) -> None:
    case = fit_case(config)
    case()  # compile and warm up
    times, fits = [], {}
    for _ in range(runs):
        start = time.perf_counter()
        fits = case()
        times.append(time.perf_counter() - start)
    median = statistics.median(times)
    evaluations = sum(fit.evaluations for fit in fits.values())
    print(json.dumps({"machine": platform.processor() or platform.machine(), "python": platform.python_version()}))
    print(json.dumps({"case": f"identify-device/{config.stem}", "runs": runs, "median_s": round(median, 3),
                      "min_s": round(min(times), 3), "max_s": round(max(times), 3), "model_runs": evaluations,
                      "ms_per_model_run": round(1e3 * median / evaluations, 2),
                      "E_t": {name: {test: round(n.E_t, 6) for test, n in fit.norms.items()}
                              for name, fit in fits.items()}}))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3, Path(sys.argv[2]) if len(sys.argv) > 2 else CONFIG)
