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
    ``1/gamma^2 - 1 = (1/gamma_y^2 - 1) + (1/gamma_f^2 - 1)``.

    Parameters
    ----------
    command : FrequencyResponse
        The responses to the actuator's command, the force among its outputs.
    force : str
        The force output.

    Returns
    -------
    FrequencyResponse
        Input ``force``, the other outputs, in their units per N; 0 where ``H_fu`` is 0.

    Raises
    ------
    InputError
        On ``outputs`` when ``force`` is not an output.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> command = asc.FrequencyResponse("u", ("f", "a1"), np.array([1.0]), np.array([[2.0], [1.0]]),
    ...                                 np.array([[1.0], [1.0]]))
    >>> ratio = asc.force_ratio(command, "f")
    >>> ratio.input, ratio.outputs, ratio.response.tolist()
    ('f', ('a1',), [[0.5]])
    """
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
    """The ``n_poles`` common poles (rad/s) of the structure's transfer functions from ``force``:
    :func:`fit_column` of :func:`force_ratio` with as many zeros as poles.

    Parameters
    ----------
    command : FrequencyResponse
        The responses to the actuator's command, the force among its outputs.
    force : str
        The force output.
    n_poles : int
        The structure's number of poles, 1 to 200.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` (Hz) of the lines fitted.

    Returns
    -------
    numpy.ndarray of complex
        The poles (rad/s), by magnitude.

    Raises
    ------
    InputError
        On ``csi.n_poles`` when out of range; as :func:`fit_column`.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})
    >>> f = np.linspace(0.2, 5.0, 49)
    >>> h = np.vstack([np.ones(f.size), asc.frequency_response(plant, "f", f)[4]])  # f/u = 1, a1/u
    >>> command = asc.FrequencyResponse("u", ("f", "a1"), f, h, np.ones(h.shape))
    >>> asc.modal_properties(asc.structure_poles(command, "f", 2)).frequency_hz.round(4).tolist()
    [1.5915]
    """
    count = _validate.integer_in(n_poles, 1, 200, "csi.n_poles")
    return fit_column(force_ratio(command, force), count, zeros=count, band=band).poles
