"""Compiled command laws: the voltage sent to a semi-active device at a controller sample."""

from numba import njit

CONSTANT = 0
CLIPPED_OPTIMAL = 1
DISSIPATIVE = 2
MODULATED_FRICTION = 3
PRESCRIBED = 4
MEMORY_SIZE = 3
"""Numbers a law keeps between samples (per device): the modulated-friction law's last demand, the
sign of its last change and its last extremum; the other laws keep none."""


@njit(cache=True)
def command(kind, parameter, demand, force, memory):
    """Voltage for law ``kind``; ``memory`` (``MEMORY_SIZE`` numbers, zeros at the start) is the
    law's own state between samples.

    CONSTANT: ``parameter`` is the voltage. CLIPPED_OPTIMAL (eq. 8.4): ``parameter`` is V_max and
    v = V_max · H((f_c − f) f), with H(0) = 0, so a damper at rest stays off until it carries force.
    DISSIPATIVE: v = V_max · H(s f), ``demand`` the signal s whose product with the force is the
    rate at which the device removes energy (a Lyapunov function's derivative term), H(0) = 0.
    MODULATED_FRICTION: v = V_max · H(|P[s]| − |f|), ``demand`` the signal s = g_n Δ (the device's
    deformation times the law's gain) and ``P[s]`` its most recent local extremum (zero before the
    first): the device is on while its force is below the friction force the last excursion asks
    for (Inaudi 1997). PRESCRIBED: the command is ``demand``, the law's value at this sample (the
    caller reads it from the law's history).
    """
    if kind == CLIPPED_OPTIMAL:
        if (demand - force) * force > 0.0:
            return parameter
        return 0.0
    if kind == DISSIPATIVE:
        if demand * force > 0.0:
            return parameter
        return 0.0
    if kind == MODULATED_FRICTION:
        change = demand - memory[0]
        direction = 1.0 if change > 0.0 else (-1.0 if change < 0.0 else memory[1])
        if memory[1] != 0.0 and direction != memory[1]:
            memory[2] = memory[0]  # the previous sample was the extremum of the last excursion
        memory[0], memory[1] = demand, direction
        if abs(memory[2]) > abs(force):
            return parameter
        return 0.0
    if kind == PRESCRIBED:
        return demand
    return parameter
