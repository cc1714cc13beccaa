"""One BLAS thread for loops over small dense problems.

On the project's 2-core machines OpenBLAS's threads make the Riccati and Lyapunov solves of a
14-state plant 4–10× slower than one thread does.
"""

from threadpoolctl import ThreadpoolController

_controller: ThreadpoolController | None = None


def single_threaded_blas():
    """A context in which BLAS runs on one thread.

    The libraries are found once, at the first call (finding them reads the process's memory map,
    about a millisecond: a tenth of a closed-loop run); every BLAS this package uses is loaded by
    then (numpy and scipy are imported with it).
    """
    global _controller
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller.limit(limits=1, user_api="blas")
