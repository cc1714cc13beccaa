"""Closed-loop timings: one whole El Centro run of the Table 8.1 model, after compilation.

Run: ``python benchmarks/closed_loop.py [RUNS]`` (or ``aseismic bench``). Prints one JSON line per
case. Figures are reported in the README; nothing here passes or fails on time.
"""

import json
import platform
import sys

from aseismic.workflows import bench

if __name__ == "__main__":
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    print(json.dumps({"machine": platform.processor() or platform.machine(), "python": platform.python_version()}))
    for line in bench.run(runs):
        print(json.dumps(line))
