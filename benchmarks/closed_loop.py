"""Timings of ``aseismic bench``: the Table 8.1 runs after compilation, their ensemble, the plain
RK4 loop they are measured against, a 300-DOF frame and chapter 3's design.

Run: ``python benchmarks/closed_loop.py [RUNS]`` (or ``aseismic bench``). Prints one JSON line per
case. Figures, the work per case and the limits are in docs/performance.md; nothing here passes or
fails on time.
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
