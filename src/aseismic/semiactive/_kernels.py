"""Compiled command laws: the voltage sent to a semi-active device at a controller sample."""

from numba import njit

CONSTANT = 0
CLIPPED_OPTIMAL = 1
DISSIPATIVE = 2


@njit(cache=True)
def command(kind, parameter, demand, force):
    """Voltage for law ``kind``.

    CONSTANT: ``parameter`` is the voltage. CLIPPED_OPTIMAL (eq. 8.4): ``parameter`` is V_max and
    v = V_max · H((f_c − f) f), with H(0) = 0, so a damper at rest stays off until it carries force.
    DISSIPATIVE: v = V_max · H(s f), ``demand`` the signal s whose product with the force is the
    rate at which the device removes energy (a Lyapunov function's derivative term), H(0) = 0.
    """
    if kind == CLIPPED_OPTIMAL:
        if (demand - force) * force > 0.0:
            return parameter
        return 0.0
    if kind == DISSIPATIVE:
        if demand * force > 0.0:
            return parameter
        return 0.0
    return parameter
