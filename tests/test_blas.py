"""One BLAS thread means one in every BLAS library the process has, whichever module came first."""

import subprocess
import sys

PROBE = """
from aseismic import _blas
with _blas.single_threaded_blas():
    import control  # python-control, which loads slycot and its own OpenBLAS
    import scipy.linalg
    from threadpoolctl import threadpool_info
    blas = [info for info in threadpool_info() if info["user_api"] == "blas"]
    print(sorted({info["num_threads"] for info in blas}), len(blas),
          sum("slycot" in info["filepath"] for info in blas))
"""


def test_the_limit_reaches_scipys_and_slycots_openblas_when_entered_before_they_are_imported():
    # a fresh process, so that nothing has imported scipy.linalg or control before the first limit
    shown = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, check=True).stdout.split()
    threads, libraries, slycots = shown[0], int(shown[1]), int(shown[2])
    assert threads == "[1]" and libraries >= 1
    assert slycots <= 1  # where slycot's wheel bundles its own OpenBLAS, that one is limited too
