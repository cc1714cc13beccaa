"""Emulation: a continuous controller approximated by a discrete one through the
bilinear (Tustin) transform ``s = α (z − 1)/(z + 1)`` at the loop's sample period T, with
``α = 2/T``, or, pre-warped at ω₀, ``α = ω₀ / tan(ω₀ T/2)`` so that the discrete frequency
response equals the continuous one exactly at ω₀.

The realization is the one ``scipy.signal.cont2discrete(..., method="bilinear")`` gives (for
α = 2/T), in the form x(k+1) = A x(k) + B y(k), u(k) = C x(k) + D y(k):
with ``M = (I − A_c/α)⁻¹``, ``A = M (I + A_c/α)``, ``B = (2/α) M B_c``, ``C = C_c M``,
``D = D_c + C_c B/2``.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError
from aseismic.linear_systems import matrices

__all__ = ["tustin"]


def tustin(system: ct.StateSpace, fs: float, prewarp_hz: float | None = None) -> ct.StateSpace:
    """The discrete equivalent of the continuous ``system`` at ``fs`` (Hz) by the bilinear
    transform, pre-warped at ``prewarp_hz`` if given (0 < prewarp_hz < fs/2); the signal names are
    kept and the result has ``dt = 1/fs``.

    ``s = α (z − 1)/(z + 1)`` with ``α = 2 fs``, or ``α = ω_p / tan(ω_p T / 2)`` pre-warped at
    ``ω_p = 2π prewarp_hz``: with ``L = I − A/α``, ``A_d = L⁻¹ (I + A/α)``, ``B_d = (2/α) L⁻¹ B``,
    ``C_d = C L⁻¹``, ``D_d = D + C B_d / 2``.

    Parameters
    ----------
    system : control.StateSpace
        A continuous system.
    fs : float
        The sampling rate (Hz), positive.
    prewarp_hz : float, optional
        The frequency (Hz) where the discrete response matches the continuous one exactly.

    Returns
    -------
    control.StateSpace
        The discrete system, named ``"<name>_tustin"``.

    Raises
    ------
    InputError
        On ``system`` when not a continuous ``StateSpace`` or with a pole at ``s = α``; on ``fs``
        when not positive; on ``prewarp_hz`` when not in (0, fs/2).

    Examples
    --------
    >>> import control as ct, aseismic as asc
    >>> lowpass = ct.ss([[-10.0]], [[10.0]], [[1.0]], [[0.0]], inputs=["a1"], outputs=["u"], name="lowpass")
    >>> discrete = asc.tustin(lowpass, 100.0)
    >>> discrete.dt, discrete.name, round(float(discrete.dcgain()), 9)
    (0.01, 'lowpass_tustin', 1.0)
    """
    if not isinstance(system, ct.StateSpace):
        raise InputTypeError(f"must be a control.StateSpace, got {type(system).__name__}", field="system")
    if system.dt not in (0, None):
        raise InputError(f"is already discrete (dt = {system.dt}); Tustin applies to a continuous system",
                         field="system")
    rate = _validate.positive(fs, "fs")
    period = 1.0 / rate
    if prewarp_hz is None:
        alpha = 2.0 / period
    else:
        warp = _validate.positive(prewarp_hz, "prewarp_hz")
        if warp >= rate / 2:
            raise InputError(f"must be below half the sample rate ({rate / 2:g} Hz), got {warp:g}",
                             field="prewarp_hz")
        omega = 2.0 * math.pi * warp
        alpha = omega / math.tan(omega * period / 2.0)
    a_c, b_c, c_c, d_c = matrices(system)
    n = a_c.shape[0]
    if n:
        _validate.finite_array(a_c, "system.A")
        left = np.eye(n) - a_c / alpha
        if np.linalg.cond(left) > 1e14:
            raise InputError(f"has a pole at s = {alpha:g} rad/s, where the bilinear map is singular",
                             field="system")
        a = np.linalg.solve(left, np.eye(n) + a_c / alpha)
        b = (2.0 / alpha) * np.linalg.solve(left, b_c)
        c = np.linalg.solve(left.T, c_c.T).T
        d = d_c + 0.5 * c_c @ b
    else:
        a, b, c, d = a_c, b_c, c_c, d_c
    return ct.ss(a, b, c, d, period, inputs=list(system.input_labels), outputs=list(system.output_labels),
                 name=f"{system.name}_tustin")
