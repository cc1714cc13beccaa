"""One BLAS thread for loops over small dense problems.

On the project's 2-core machines OpenBLAS's threads make the Riccati and Lyapunov solves of a
14-state plant 4–10× slower than one thread does.
"""

import numpy  # noqa: F401  (loads numpy's OpenBLAS)
import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS, a second library)
from threadpoolctl import ThreadpoolController

_controller: ThreadpoolController | None = None


def single_threaded_blas():
    """A context in which BLAS runs on one thread.

    The libraries are found once, at the first call (finding them reads the process's memory map,
    about a millisecond: a tenth of a closed-loop run). numpy and scipy each bring their own
    OpenBLAS, and both are loaded by then: this module imports them. A controller made before
    ``scipy.linalg`` was imported would limit numpy's alone, and scipy's solves would run on as many
    threads as whichever study came first left them, so that a table's last digits (and chapter 6's
    authority search at the loop-gain rule's knife edge) depended on which targets ran before it.
    """
    global _controller
    if _controller is None:
        _controller = ThreadpoolController()
    return _controller.limit(limits=1, user_api="blas")
