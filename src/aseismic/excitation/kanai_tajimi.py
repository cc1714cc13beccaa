"""The Kanai–Tajimi filter: white noise shaped into a ground acceleration (disturbance filter F).

    F(s) = (2 ζg ωg s + ωg²) / (s² + 2 ζg ωg s + ωg²)

so a white input of two-sided density S0 gives the Kanai–Tajimi spectrum
``S(ω) = S0 (ωg⁴ + 4ζg²ωg²ω²) / ((ωg² − ω²)² + 4ζg²ωg²ω²)``. The seed designs with this filter in
chapters 5 and 6 without printing ωg and ζg; they are the caller's (Kanai's firm-ground values,
ωg = 15.6 rad/s and ζg = 0.6, are a common choice; scale ωg by the model's time scale).
"""

from __future__ import annotations

import control as ct
import numpy as np

from aseismic._validate import finite_array, positive
from aseismic.errors import InputError
from aseismic.signals import GROUND_ACCELERATION


def kanai_tajimi(omega_g: float, zeta_g: float, *, input_name: str = "w", output_name: str = GROUND_ACCELERATION,
                 ) -> ct.StateSpace:
    """The Kanai–Tajimi filter ``F(s) = (2 ζg ωg s + ωg²) / (s² + 2 ζg ωg s + ωg²)`` as a named
    ``StateSpace`` from white noise ``input_name`` to ``output_name`` (the ground acceleration).

    Its states are ``kt_x``, the filtered displacement-like state, and ``kt_v``, its rate:
    ``kt_x'' = w − 2 ζg ωg kt_x' − ωg² kt_x`` and ``ẍg = ωg² kt_x + 2 ζg ωg kt_x'``.

    Parameters
    ----------
    omega_g : float
        The ground's natural frequency ωg (rad/s), positive.
    zeta_g : float
        The ground's damping ratio ζg, positive.
    input_name : str, optional
        The name of the white-noise input.
    output_name : str, optional
        The name of the output, the ground acceleration (m/s² per unit of the input).

    Returns
    -------
    control.StateSpace
        One input, one output, two states, named ``"kanai-tajimi"``.

    Raises
    ------
    InputError
        On ``omega_g`` or ``zeta_g`` when not positive; on ``input_name`` when it is ``output_name``.

    Examples
    --------
    >>> f = kanai_tajimi(15.6, 0.6)
    >>> f.input_labels, f.output_labels, round(float(f.dcgain()), 12)
    (['w'], ['xg_dd'], 1.0)
    """
    omega_g, zeta_g = positive(omega_g, "omega_g"), positive(zeta_g, "zeta_g")
    if input_name == output_name:
        raise InputError("must differ from output_name", field="input_name")
    a = np.array([[0.0, 1.0], [-omega_g**2, -2 * zeta_g * omega_g]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[omega_g**2, 2 * zeta_g * omega_g]])
    return ct.ss(a, b, c, [[0.0]], inputs=[input_name], outputs=[output_name], states=["kt_x", "kt_v"],
                 name="kanai-tajimi")


def kanai_tajimi_spectrum(omega, omega_g: float, zeta_g: float, s0: float = 1.0) -> np.ndarray:
    """The Kanai–Tajimi spectrum ``S(ω) = S0 (ωg⁴ + 4ζg²ωg²ω²) / ((ωg² − ω²)² + 4ζg²ωg²ω²)``: the
    two-sided spectral density of :func:`kanai_tajimi`'s output for a white input of density ``s0``.

    Parameters
    ----------
    omega : array_like of float
        The frequencies ω (rad/s).
    omega_g : float
        The ground's natural frequency ωg (rad/s), positive.
    zeta_g : float
        The ground's damping ratio ζg, positive.
    s0 : float, optional
        The white input's two-sided spectral density S0 ((m/s²)²·s/rad), positive.

    Returns
    -------
    numpy.ndarray
        S(ω) at each of ``omega``, in the unit of ``s0``, shaped like ``omega``.

    Raises
    ------
    InputError
        On ``omega`` when not finite; on ``omega_g``, ``zeta_g`` or ``s0`` when not positive.

    Examples
    --------
    >>> kanai_tajimi_spectrum([0.0, 15.6], 15.6, 0.6).round(4).tolist()
    [1.0, 1.6944]
    """
    omega = finite_array(omega, "omega")
    omega_g, zeta_g, s0 = positive(omega_g, "omega_g"), positive(zeta_g, "zeta_g"), positive(s0, "s0")
    cross = 4 * zeta_g**2 * omega_g**2 * omega**2
    return s0 * (omega_g**4 + cross) / ((omega_g**2 - omega**2) ** 2 + cross)
