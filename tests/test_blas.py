"""One BLAS thread means one in every BLAS library the process has, whichever module came first."""

import subprocess
import sys

PROBE = """
from aseismic import _blas
with _blas.single_threaded_blas():
    import scipy.linalg
    from threadpoolctl import threadpool_info
    print(sorted({info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"}),
          len([info for info in threadpool_info() if info["user_api"] == "blas"]))
"""


def test_the_limit_reaches_scipys_own_openblas_when_entered_before_scipy_is_imported():
    # a fresh process, so that nothing has imported scipy.linalg before the first limit
    shown = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, check=True).stdout.split()
    threads, libraries = shown[0], int(shown[1])
    assert threads == "[1]" and libraries >= 1
