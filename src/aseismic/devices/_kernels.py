"""Compiled kernels of the MR damper models and the elastic–perfectly-plastic spring (numba).

One interface serves the prescribed-motion runner, identification and the closed-loop simulator:

- ``n_states(kind)``: number of internal states of model ``kind``;
- ``derivatives(kind, p, q, x, v, command, dq)``: writes dq/dt of the internal states ``q``;
- ``force(kind, p, q, x, v, command)``: the damper force (N), positive when it resists a positive
  piston velocity; the structure feels minus this force;
- ``advance(kind, p, q, x0, v0, x1, v1, command, h, work)``: one classical RK4 step of length ``h``
  with the piston displacement and velocity varying linearly from (x0, v0) to (x1, v1);
- ``advance_interval(kind, p, q, x0, v0, x1, v1, c0, c1, dt, n_sub, work)``: an interval of length
  ``dt`` in ``n_sub`` equal RK4 steps, displacement, velocity and command linear across it, each
  step with the command at its midpoint: the one sub-step loop of the prescribed runner, the fit's
  kernels and the closed-loop simulator.

``p`` is the model's parameter vector in SI (layout: ``*Parameters.to_array`` in ``models.py``),
``command`` the voltage to the current driver (V; only the generalized model uses it), and ``work``
a scratch array of at least ``5 * n_states(kind)`` floats, so the hot loop allocates nothing.
The kernels are inlined into their callers: in the simulator's hot loop a non-inlined call with
array arguments costs more in reference counting than the model's arithmetic.
"""


import numpy as np
from numba import njit

from aseismic._kernels import first_diverged, is_diverged
from aseismic._validate import environment_limit
from aseismic.errors import InputError

BINGHAM = 0
GAMOTA_FILISKO = 1
BOUC_WEN = 2
MODIFIED_BOUC_WEN = 3
GENERALIZED = 4
BILINEAR = 5

_N_STATES = np.array([0, 2, 1, 2, 3, 1], dtype=np.int64)

# Work limit of the runners: RK4 sub-steps of one device in one plant step (simulator) or one sample
# interval (prescribed motion, identification); a stiffer device stops the run with a status.
MAX_SUBSTEPS_VARIABLE, DEFAULT_MAX_SUBSTEPS = "ASEISMIC_MAX_SUBSTEPS", 10000


def max_substeps() -> int:
    """The sub-step limit: ``ASEISMIC_MAX_SUBSTEPS`` from the environment, else ``DEFAULT_MAX_SUBSTEPS``."""
    value = environment_limit(MAX_SUBSTEPS_VARIABLE, DEFAULT_MAX_SUBSTEPS)
    if not 1.0 <= value < 2.0**62:
        raise InputError(f"must be a number >= 1, got {value:g}", field=MAX_SUBSTEPS_VARIABLE)
    return int(value)


@njit(cache=True)
def n_states(kind):
    return _N_STATES[kind]


@njit(cache=True, inline="always")
def _abs_pow(z, n):
    """|z|**n with the common cases n = 1 and n = 2 (the seed's n = 2 needs both) done without pow."""
    if n == 1.0:
        return abs(z)
    if n == 2.0:
        return z * z
    return abs(z) ** n


@njit(cache=True, inline="always")
def _bouc_wen_rate(z, velocity, gamma, beta, a, n):
    """Evolutionary variable rate of eqs. 7.6 / 7.8."""
    z_n1 = _abs_pow(z, n - 1.0)
    return -gamma * abs(velocity) * z * z_n1 - beta * velocity * z_n1 * abs(z) + a * velocity


@njit(cache=True, inline="always")
def _sign(value):
    if value > 0.0:
        return 1.0
    if value < 0.0:
        return -1.0
    return 0.0


@njit(cache=True, inline="always")
def _modified_bouc_wen_ydot(alpha, c0, c1, k0, y, z, x, v):
    """Eq. 7.9: internal displacement rate of the modified Bouc-Wen model."""
    return (alpha * z + c0 * v + k0 * (x - y)) / (c0 + c1)


@njit(cache=True, inline="always")
def _generalized_coefficients(p, po, u):
    """Eq. 7.17: alpha, c0, c1 at filtered voltage u."""
    c0 = p[po] + p[po + 1] * u
    c1 = p[po + 3] + p[po + 4] * u
    alpha = p[po + 7] + p[po + 8] * u
    return alpha, c0, c1


# The kernels below come in two forms: ``_name(kind, p, po, q, qo, ...)`` reads the parameters at
# ``p[po:]`` and the states at ``q[qo:]`` (the simulator keeps every device in one flat array: an
# array view per device and step costs more than the model's arithmetic), and the public
# ``name(kind, p, q, ...)`` is the same with both offsets 0.


@njit(cache=True, inline="always")
def _derivatives(kind, p, po, q, qo, x, v, command, dq, do):
    """``derivatives`` of ``q[qo:qo + m]`` into ``dq[do:do + m]``."""
    if kind == GAMOTA_FILISKO:
        # p = f_f, c0, c1, k1, k2, f0 ; q = x1, x2 ; the piston is x3 = x (eqs. 7.3-7.4)
        f_f, c0, c1, k1, k2 = p[po], p[po + 1], p[po + 2], p[po + 3], p[po + 4]
        spring = k2 * (x - q[qo + 1])
        if abs(spring) > f_f:
            dq[do] = (spring - f_f * _sign(spring)) / c0
        else:
            dq[do] = 0.0
        dq[do + 1] = dq[do] + (spring - k1 * (q[qo + 1] - q[qo])) / c1
    elif kind == BOUC_WEN:
        # p = c0, k0, x0, alpha, gamma, beta, A, n ; q = z (eq. 7.6)
        dq[do] = _bouc_wen_rate(q[qo], v, p[po + 4], p[po + 5], p[po + 6], p[po + 7])
    elif kind == MODIFIED_BOUC_WEN:
        # p = c0, k0, c1, k1, x0, alpha, gamma, beta, A, n ; q = y, z (eqs. 7.8-7.9)
        ydot = _modified_bouc_wen_ydot(p[po + 5], p[po], p[po + 2], p[po + 1], q[qo], q[qo + 1], x, v)
        dq[do] = ydot
        dq[do + 1] = _bouc_wen_rate(q[qo + 1], v - ydot, p[po + 6], p[po + 7], p[po + 8], p[po + 9])
    elif kind == GENERALIZED:
        # p = c0a, c0b, k0, c1a, c1b, k1, x0, alpha_a, alpha_b, gamma, beta, A, n, eta
        # q = y, z, u (eqs. 7.9, 7.8 with 7.17, and the filter 7.18)
        alpha, c0, c1 = _generalized_coefficients(p, po, q[qo + 2])
        ydot = _modified_bouc_wen_ydot(alpha, c0, c1, p[po + 2], q[qo], q[qo + 1], x, v)
        dq[do] = ydot
        dq[do + 1] = _bouc_wen_rate(q[qo + 1], v - ydot, p[po + 9], p[po + 10], p[po + 11], p[po + 12])
        dq[do + 2] = -p[po + 13] * (q[qo + 2] - command)
    elif kind == BILINEAR:
        # p = alpha, z_max ; q = z, the elastic part of x: it follows x until |z| reaches z_max
        z, z_max = q[qo], p[po + 1]
        dq[do] = v if abs(z) < z_max or z * v < 0.0 else 0.0


@njit(cache=True, inline="always")
def derivatives(kind, p, q, x, v, command, dq):
    _derivatives(kind, p, 0, q, 0, x, v, command, dq, 0)


@njit(cache=True, inline="always")
def _force(kind, p, po, q, qo, x, v, command):
    if kind == BINGHAM:
        # p = f_f, c0, f0 (eq. 7.2)
        return p[po] * _sign(v) + p[po + 1] * v + p[po + 2]
    if kind == GAMOTA_FILISKO:
        return p[po + 4] * (x - q[qo + 1]) + p[po + 5]
    if kind == BOUC_WEN:
        # eq. 7.5
        return p[po] * v + p[po + 1] * (x - p[po + 2]) + p[po + 3] * q[qo]
    if kind == BILINEAR:
        return p[po] * q[qo]
    if kind == MODIFIED_BOUC_WEN:
        # eq. 7.11
        ydot = _modified_bouc_wen_ydot(p[po + 5], p[po], p[po + 2], p[po + 1], q[qo], q[qo + 1], x, v)
        return p[po + 2] * ydot + p[po + 3] * (x - p[po + 4])
    # GENERALIZED, eq. 7.11 with 7.17
    alpha, c0, c1 = _generalized_coefficients(p, po, q[qo + 2])
    ydot = _modified_bouc_wen_ydot(alpha, c0, c1, p[po + 2], q[qo], q[qo + 1], x, v)
    return c1 * ydot + p[po + 5] * (x - p[po + 6])


@njit(cache=True, inline="always")
def force(kind, p, q, x, v, command):
    return _force(kind, p, 0, q, 0, x, v, command)


@njit(cache=True, inline="always")
def rate_constants(kind, p, po):
    """The parts of ``rate_bound`` that depend on the parameters alone (its powers), computed once
    per run by the simulator: (n (gamma + |beta|) z_max^(n-1), A + |gamma - beta| z_max^n) for the
    modified models, (n (gamma + |beta|), z_max^(n-1)) for the simple Bouc-Wen, zeros otherwise."""
    if kind == BOUC_WEN:
        gamma, beta, a, n = p[po + 4], p[po + 5], p[po + 6], p[po + 7]
        return n * (gamma + abs(beta)), (a / (gamma + beta)) ** ((n - 1.0) / n)
    if kind == MODIFIED_BOUC_WEN or kind == GENERALIZED:
        o = po + 6 if kind == MODIFIED_BOUC_WEN else po + 9
        gamma, beta, a, n = p[o], p[o + 1], p[o + 2], p[o + 3]
        z_max = (a / (gamma + beta)) ** (1.0 / n)
        return n * (gamma + abs(beta)) * z_max ** (n - 1.0), a + abs(gamma - beta) * z_max**n
    return 0.0, 0.0


@njit(cache=True, inline="always")
def _rate_bound(kind, p, po, constants, relative_velocity, command):
    """``rate_bound`` with its ``rate_constants`` given."""
    if kind == BINGHAM or kind == BILINEAR:  # no stiff state: one sub-step
        return 0.0
    if kind == GAMOTA_FILISKO:
        return p[po + 4] / p[po + 1] + (2.0 * p[po + 3] + p[po + 4]) / p[po + 2]
    if kind == BOUC_WEN:
        return constants[0] * abs(relative_velocity) * constants[1]
    if kind == MODIFIED_BOUC_WEN:
        alpha, k0, c, filter_rate = p[po + 5], p[po + 1], p[po] + p[po + 2], 0.0
    else:
        alpha = _generalized_coefficients(p, po, max(command, 0.0))[0]
        k0, c, filter_rate = p[po + 2], p[po] + p[po + 3], p[po + 13]
    row_z = constants[0] * abs(relative_velocity) + constants[1] * (alpha + k0) / c
    return max(row_z, (alpha + k0) / c, filter_rate)


@njit(cache=True, inline="always")
def rate_bound(kind, p, relative_velocity, command):
    """Bound on the spectral radius of d(q')/dq (1/s) when the Bouc-Wen element slides at
    ``|relative_velocity|`` (m/s) under ``command`` (V); the derivation is in ``prescribed.py``.

    RK4 is stable for h·rho <= 2.785; callers take sub-steps with h·rho <= 1.
    """
    return _rate_bound(kind, p, 0, rate_constants(kind, p, 0), relative_velocity, command)


@njit(cache=True, inline="always")
def _sliding_velocity(kind, p, po, q, qo, x, v, command):
    if kind == MODIFIED_BOUC_WEN:
        return v - _modified_bouc_wen_ydot(p[po + 5], p[po], p[po + 2], p[po + 1], q[qo], q[qo + 1], x, v)
    if kind == GENERALIZED:
        alpha, c0, c1 = _generalized_coefficients(p, po, q[qo + 2])
        return v - _modified_bouc_wen_ydot(alpha, c0, c1, p[po + 2], q[qo], q[qo + 1], x, v)
    return v


@njit(cache=True, inline="always")
def _advance(kind, p, po, q, qo, x0, v0, x1, v1, command, h, work):
    if kind == BILINEAR:  # exact for a displacement linear over the step: z moves with it, clipped at ±z_max
        q[qo] = min(max(q[qo] + x1 - x0, -p[po + 1]), p[po + 1])
        return
    m = _N_STATES[kind]
    if m == 0:
        return
    # work holds k1, k2, k3, k4 and the trial state at offsets 0, m, 2m, 3m, 4m
    t = 4 * m
    x_mid = 0.5 * (x0 + x1)
    v_mid = 0.5 * (v0 + v1)
    _derivatives(kind, p, po, q, qo, x0, v0, command, work, 0)
    for i in range(m):
        work[t + i] = q[qo + i] + 0.5 * h * work[i]
    _derivatives(kind, p, po, work, t, x_mid, v_mid, command, work, m)
    for i in range(m):
        work[t + i] = q[qo + i] + 0.5 * h * work[m + i]
    _derivatives(kind, p, po, work, t, x_mid, v_mid, command, work, 2 * m)
    for i in range(m):
        work[t + i] = q[qo + i] + h * work[2 * m + i]
    _derivatives(kind, p, po, work, t, x1, v1, command, work, 3 * m)
    for i in range(m):
        q[qo + i] += h * (work[i] + 2.0 * work[m + i] + 2.0 * work[2 * m + i] + work[3 * m + i]) / 6.0


@njit(cache=True, inline="always")
def advance(kind, p, q, x0, v0, x1, v1, command, h, work):
    _advance(kind, p, 0, q, 0, x0, v0, x1, v1, command, h, work)


@njit(cache=True, inline="always")
def _advance_interval(kind, p, po, q, qo, x0, v0, x1, v1, c0, c1, dt, n_sub, work):
    h = dt / n_sub
    dx, dv, dc = x1 - x0, v1 - v0, c1 - c0
    for j in range(n_sub):
        a = j / n_sub
        b = (j + 1) / n_sub
        c = c0 + dc * (j + 0.5) / n_sub if dc != 0.0 else c0
        _advance(kind, p, po, q, qo, x0 + dx * a, v0 + dv * a, x0 + dx * b, v0 + dv * b, c, h, work)


@njit(cache=True, inline="always")
def advance_interval(kind, p, q, x0, v0, x1, v1, c0, c1, dt, n_sub, work):
    """Advance ``q`` over an interval of length ``dt`` in ``n_sub`` equal RK4 steps (``advance``).

    Displacement, velocity and command go linearly from (x0, v0, c0) to (x1, v1, c1); each step
    takes the command at its midpoint. A held command (``c0 == c1``, the simulator's) skips the
    interpolation, which would give ``c0`` again.
    """
    _advance_interval(kind, p, 0, q, 0, x0, v0, x1, v1, c0, c1, dt, n_sub, work)


@njit(cache=True, nogil=True)
def run_prescribed(kind, p, q, time, x, v, command, h_max, forces, states, max_substeps=DEFAULT_MAX_SUBSTEPS):
    """Integrate ``q`` along a prescribed piston history; fill ``forces`` and ``states``.

    Between samples ``i`` and ``i + 1`` the displacement, velocity and command are taken as
    linear in time; the interval is cut into ``ceil(dt / h_max)`` equal RK4 sub-steps
    (``advance_interval``), each with the command at its midpoint. ``q`` is the state at
    ``time[0]`` and is updated in place; ``states`` has shape (len(time), n_states(kind)).

    Returns ``(-1, 0)``, or ``(i, count)`` where interval ``i`` would need ``count`` sub-steps,
    more than ``max_substeps``, or ``(i, -1)`` where the force or a state at sample ``i + 1`` (``i =
    -1``: the first) is not finite or beyond ``DIVERGENCE_LIMIT`` (``aseismic._kernels.first_diverged``): the run stops
    there (samples after ``i``, or ``i + 1``, are left unset).
    """
    m = _N_STATES[kind]
    work = np.zeros(5 * max(m, 1))
    forces[0] = force(kind, p, q, x[0], v[0], command[0])
    if is_diverged(forces[0]):
        return -1, -1
    for k in range(m):
        states[0, k] = q[k]
    for i in range(time.shape[0] - 1):
        dt = time[i + 1] - time[i]
        needed = np.ceil(dt / h_max - 1e-9)
        if needed > max_substeps:
            return i, int(min(needed, 9e18))
        n_sub = max(1, int(needed))
        advance_interval(kind, p, q, x[i], v[i], x[i + 1], v[i + 1], command[i], command[i + 1], dt, n_sub, work)
        forces[i + 1] = force(kind, p, q, x[i + 1], v[i + 1], command[i + 1])
        if is_diverged(forces[i + 1]) or first_diverged(q, 0) >= 0:
            return i, -1
        for k in range(m):
            states[i + 1, k] = q[k]
    return -1, 0
