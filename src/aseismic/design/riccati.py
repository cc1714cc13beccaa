"""Algebraic Riccati equations of the H2/LQG design, with the plant checks that explain failures.

scipy's solver balances the Hamiltonian; python-control's ``lqr`` (slycot) leaves relative
residuals up to 1e-3 on this package's plants (stiffnesses of 1e6 next to masses of 1e2).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_continuous_are

from aseismic.errors import DesignError


def _describe(eigenvalue: complex) -> str:
    return f"s = {eigenvalue.real:.4g}{eigenvalue.imag:+.4g}j ({abs(eigenvalue) / (2 * np.pi):.4g} Hz)"


def unreachable_modes(a: np.ndarray, b: np.ndarray, tolerance: float = 1e-9) -> list[complex]:
    """Eigenvalues of ``a`` on or right of the imaginary axis that ``b`` cannot reach (PBH test).

    A mode λ is unreachable when ``[A − λI, B]`` loses rank, judged by its smallest singular value
    relative to its largest.
    """
    n = a.shape[0]
    bad = []
    for eigenvalue in np.linalg.eigvals(a):
        if eigenvalue.real < -tolerance * max(1.0, abs(eigenvalue)) or eigenvalue.imag < 0:
            continue
        singular = np.linalg.svd(np.hstack([a - eigenvalue * np.eye(n), b]), compute_uv=False)
        if singular[-1] <= tolerance * singular[0]:
            bad.append(complex(eigenvalue))
    return bad


def stabilizing_solution(a, b, q, r, s, what: str) -> np.ndarray:
    """X of A'X + XA − (XB + S)R⁻¹(B'X + S') + Q = 0 that stabilizes A − BR⁻¹(B'X + S').

    ``what`` ("regulator" or "estimator") names the equation in errors. Before solving, the pair
    (A, B) must be stabilizable, i.e. the plant stabilizable (regulator) or detectable (estimator).
    """
    property_ = "stabilizable from the control input" if what == "regulator" else "detectable from the measurements"
    bad = unreachable_modes(a, b)
    if bad:
        raise DesignError(f"the plant is not {property_}: mode(s) {', '.join(map(_describe, bad))}", field=what)
    try:
        solution = solve_continuous_are(a, b, q, r, s=s)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise DesignError(f"the {what} Riccati equation has no stabilizing solution ({exc}); a weighted output or "
                          f"noise may leave a mode on the imaginary axis unobserved", field=what) from None
    if not np.all(np.isfinite(solution)):
        raise DesignError(f"the {what} Riccati solution is not finite", field=what)
    return solution
