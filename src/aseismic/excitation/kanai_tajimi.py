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
    """F as a named ``StateSpace`` from white noise ``input_name`` to ``output_name`` (the ground
    acceleration); states: the filtered ground displacement-like state and its rate."""
    omega_g, zeta_g = positive(omega_g, "omega_g"), positive(zeta_g, "zeta_g")
    if input_name == output_name:
        raise InputError("must differ from output_name", field="input_name")
    a = np.array([[0.0, 1.0], [-omega_g**2, -2 * zeta_g * omega_g]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[omega_g**2, 2 * zeta_g * omega_g]])
    return ct.ss(a, b, c, [[0.0]], inputs=[input_name], outputs=[output_name], states=["kt_x", "kt_v"],
                 name="kanai-tajimi")


def kanai_tajimi_spectrum(omega, omega_g: float, zeta_g: float, s0: float = 1.0) -> np.ndarray:
    """The shaped two-sided spectral density at ``omega`` (rad/s) for white input density ``s0``."""
    omega = finite_array(omega, "omega")
    omega_g, zeta_g, s0 = positive(omega_g, "omega_g"), positive(zeta_g, "zeta_g"), positive(s0, "s0")
    cross = 4 * zeta_g**2 * omega_g**2 * omega**2
    return s0 * (omega_g**4 + cross) / ((omega_g**2 - omega**2) ** 2 + cross)
