"""One BLAS thread for loops over small dense problems.

On the project's 2-core machines OpenBLAS's threads make the Riccati and Lyapunov solves of a
14-state plant 4–10× slower than one thread does.
"""

from threadpoolctl import threadpool_limits


def single_threaded_blas():
    """A context in which BLAS runs on one thread (entering costs about a millisecond)."""
    return threadpool_limits(1, user_api="blas")
