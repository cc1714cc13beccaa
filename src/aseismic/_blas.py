"""One BLAS thread for loops over small dense problems.

On the project's 2-core machines OpenBLAS's threads make the Riccati and Lyapunov solves of a
14-state plant 4–10× slower than one thread does.
"""

import numpy  # noqa: F401  (loads numpy's OpenBLAS)
import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS, a second library)
import slycot  # noqa: F401  (python-control's solvers: a third OpenBLAS of its own)
from threadpoolctl import ThreadpoolController

_controller: ThreadpoolController | None = None


def single_threaded_blas():
    """A context in which BLAS runs on one thread.

    The libraries are found once, at the first call (finding them reads the process's memory map,
    about a millisecond: a tenth of a closed-loop run), so every library that brings its own
    OpenBLAS must be loaded by then: numpy, scipy and slycot (which python-control loads on first
    use) each bring one, and this module imports all three (slycot in about 20 ms). A library loaded
    after the search is never limited: with scipy's left out, its solves ran on as many threads as
    whichever study came first left them, and with slycot's left out, python-control's ran on every
    thread, so that chapter 5's cells differed in their fifth digit between
    ``reproduce chapter-5`` and ``reproduce all``.
    """
    global _controller
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller.limit(limits=1, user_api="blas")
