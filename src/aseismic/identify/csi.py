"""Control-structure interaction in the fit (the seed's chapter 3, eqs. 3.9-3.16).

With an actuator in the loop, the transfer function from the command ``u`` to the actuator force
``f`` has zeros at the poles of the structure alone (eq. 3.11: ``G_fc = k_q n_h d_xf / ...``). The
structure's transfer functions from the force follow from one command test as ``G_yf = H_yu / H_fu``
(``= S_uy / S_uf``, the instrumental-variable estimate with the command as the instrument), whose
common poles are the structure's. :func:`structure_poles` fits them; passing them as the force
output's ``fixed_zeros`` to :func:`~aseismic.identify.rational.fit_column` makes the identified
u -> f zeros exactly the structure's poles, where the measured force is smallest and worst known.
"""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.identify.rational import fit_column
from aseismic.measure.transfer import FrequencyResponse

__all__ = ["force_ratio", "structure_poles"]


def force_ratio(command: FrequencyResponse, force: str) -> FrequencyResponse:
    """``H_yu / H_fu`` for every output y other than ``force``: the structure's transfer functions
    from the force. Its coherence combines both estimates' relative variances,
    ``1/gamma^2 - 1 = (1/gamma_y^2 - 1) + (1/gamma_f^2 - 1)``."""
    k = command.index(force)
    others = [o for o in command.outputs if o != force]
    rows = [command.index(o) for o in others]
    h_f = command.response[k]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(h_f != 0, command.response[rows] / h_f, 0.0)
        variance = (1.0 / command.coherence[rows] - 1.0) + (1.0 / command.coherence[k] - 1.0)
        coherence = np.where(np.isfinite(variance), 1.0 / (1.0 + variance), 0.0)
    return FrequencyResponse(force, tuple(others), command.frequency, ratio, coherence, command.averages)


def structure_poles(command: FrequencyResponse, force: str, n_poles: int, band=None) -> np.ndarray:
    """The ``n_poles`` common poles (rad/s) of the structure's transfer functions from ``force``."""
    count = _validate.integer_in(n_poles, 1, 200, "csi.n_poles")
    return fit_column(force_ratio(command, force), count, zeros=count, band=band).poles
