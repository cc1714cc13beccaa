"""Error norms between measured and predicted damper forces (seed eqs. 7.12-7.16).

    E_t = eps_t / sigma_f,   E_x = eps_x / sigma_f,   E_xdot = eps_xdot / sigma_f

    eps_t^2    = 1/T int (f_exp - f_pre)^2 dt
    eps_x^2    = 1/T int (f_exp - f_pre)^2 |dx/dt| dt
    eps_xdot^2 = 1/T int (f_exp - f_pre)^2 |dxdot/dt| dt
    sigma_f^2  = 1/T int (f_exp - mu_f)^2 dt,   mu_f = 1/T int f_exp dt

Integrals by the trapezoidal rule; dx/dt and dxdot/dt by ``numpy.gradient`` (central differences).
E_t is dimensionless; E_x and E_xdot carry sqrt(m/s) and sqrt(m/s²) as the seed defines them, so they
are meant in SI (which reproduces the magnitudes of the seed's Table 7.1).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError

__all__ = ["ErrorNorms", "error_norms"]


class ErrorNorms(NamedTuple):
    """The three normalized errors of eq. 7.12 (dimensionless), as :func:`error_norms` computes them.

    Parameters
    ----------
    E_t : float
        The error as a function of time.
    E_x : float
        The error as a function of displacement.
    E_xdot : float
        The error as a function of velocity.

    Examples
    --------
    >>> ErrorNorms(0.1, 0.2, 0.3).E_x
    0.2
    """

    E_t: float
    E_x: float
    E_xdot: float


def error_norms(time, f_measured, f_predicted, displacement, velocity) -> ErrorNorms:
    """(E_t, E_x, E_xdot) of eq. 7.12 over the whole record given (SI: s, N, N, m, m/s).

    With ``e = F_measured − F_predicted`` and ``σ_F²`` the measured force's variance over the
    record of length T, ``E_t² = (1/T) ∫ e² dt / σ_F²``, ``E_x² = (1/T) ∫ e² |dx/dt| dt / σ_F²``
    and ``E_xdot² = (1/T) ∫ e² |dv/dt| dt / σ_F²`` (trapezoids; the derivatives by central
    differences).

    Parameters
    ----------
    time : array_like of float
        The sample times (s), strictly increasing.
    f_measured : array_like of float
        The measured force (N), not constant.
    f_predicted : array_like of float
        The model's force (N).
    displacement : array_like of float
        The piston displacement (m).
    velocity : array_like of float
        The piston velocity (m/s).

    Returns
    -------
    ErrorNorms
        The three norms.

    Raises
    ------
    InputError
        On ``time`` when not strictly increasing, on the other fields when not finite or not one per
        time, on ``f_measured`` when constant.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 101)
    >>> f = np.sin(2 * np.pi * t)
    >>> norms = error_norms(t, f, 0.9 * f, 0.01 * f, 0.01 * np.cos(2 * np.pi * t))
    >>> round(norms.E_t, 4)  # the prediction is 10 % off everywhere
    0.1
    """
    t = _validate.finite_array(time, "time", ndim=1, min_size=2)
    if np.any(np.diff(t) <= 0.0):
        raise InputError("must increase strictly", field="time")
    arrays = {}
    for name, values in (
        ("f_measured", f_measured),
        ("f_predicted", f_predicted),
        ("displacement", displacement),
        ("velocity", velocity),
    ):
        arrays[name] = _validate.finite_array(values, name, ndim=1)
        if arrays[name].size != t.size:
            raise InputError(f"must have {t.size} values (one per time), got {arrays[name].size}", field=name)
    f_exp = arrays["f_measured"]
    error2 = (f_exp - arrays["f_predicted"]) ** 2
    duration = t[-1] - t[0]
    mean_force = np.trapezoid(f_exp, t) / duration
    sigma2 = np.trapezoid((f_exp - mean_force) ** 2, t) / duration
    if sigma2 <= 0.0:
        raise InputError("is constant; the norms divide by its standard deviation", field="f_measured")
    eps_t2 = np.trapezoid(error2, t) / duration
    eps_x2 = np.trapezoid(error2 * np.abs(np.gradient(arrays["displacement"], t)), t) / duration
    eps_v2 = np.trapezoid(error2 * np.abs(np.gradient(arrays["velocity"], t)), t) / duration
    return ErrorNorms(*(float(np.sqrt(e / sigma2)) for e in (eps_t2, eps_x2, eps_v2)))
