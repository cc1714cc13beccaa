"""MR damper force under a prescribed piston motion (a load-frame test).

Between samples the displacement, velocity and command are taken as linear in time, and the
kernel's RK4 step is applied on equal sub-steps of each sample interval (``_kernels.advance_interval``,
the loop the fit and the closed-loop simulator use too).

Sub-step selection (:func:`stable_step`): the internal dynamics are a first-order system
``q' = g(q, x, v, u)``; RK4 is stable for eigenvalues of ``dg/dq`` with ``|h lambda| <= 2.785`` on
the negative real axis. We bound the spectral radius ``rho`` of ``dg/dq`` over the motion (Gershgorin
rows, with the velocity and command ranges of the record) and take ``h = 1 / rho``: a factor of 2.8
inside the stability limit, where RK4 also follows the fast decaying modes accurately
(``R(-1) = 0.375`` against ``exp(-1) = 0.368``). The sub-step is never longer than the sample interval.

- Bouc-Wen: ``|dz'/dz| <= n (gamma + |beta|) |v| z_max^(n-1)`` with
  ``z_max = (A / (gamma + beta))^(1/n)``: the hysteretic loop stiffens with velocity, so fast records
  need short steps (a small damper's generalized model at 0.6 m/s: rho ~ 6e4 1/s, h ~ 16 us).
- Modified / generalized: in (y, z) the rows give
  ``(alpha + k0) / (c0 + c1)`` and ``n (gamma + |beta|) w_max z_max^(n-1) + g_max (alpha + k0) / (c0 + c1)``
  with ``w = v - y'`` the relative velocity, bounded by ``|v| + (alpha z_max + k0 ptp(x)) / (c0 + c1)``,
  and ``g_max = A + |gamma - beta| z_max^n``; alpha and c at the largest command. The command filter
  adds ``eta``; it is driven by the command only, so the Jacobian is block-triangular.
- Gamota-Filisko: the states (x1, x2) obey a linear spring-dashpot network without
  mass, switching between a stuck (x1' = 0) and a yielded Bingham element. Its Jacobian,
  ``[[0, -k2/c0], [k1/c1, -(k2/c0 + (k1 + k2)/c1)]]`` yielded, ``[[0, 0], [k1/c1, -(k1 + k2)/c1]]``
  stuck, has real negative eigenvalues (a massless passive network), bounded by
  ``rho = k2/c0 + (2 k1 + k2)/c1``. The switch is written as ``x1' = (|s| - f_f)_+ sgn(s) / c0``
  with ``s = k2 (x - x2)``, which is continuous in the state (Lipschitz), so no event location is
  needed: RK4 with ``h = 1/rho`` is stable, and because the network is massless its fast modes are
  relaxation to the quasi-static balance, which RK4 at ``h rho <= 1`` damps correctly. A 1.5 V fit
  with c0 = 5000 N·s/cm gives rho ~ 2.0e3 1/s (h ~ 0.5 ms); with c0 = 50 N·s/cm, rho ~ 4.2e4 1/s
  (h ~ 24 us). A switch with a discontinuity needs ~1e-6 s; with the continuous switch and this
  bound, far longer steps are stable, and the tests check convergence (halving h changes the force < 0.1 %)
  and agreement with a scipy reference solution.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from aseismic import _validate
from aseismic.devices import _kernels
from aseismic.devices.models import (
    MODEL_CLASSES,
    BoucWenParameters,
    DamperModel,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
)
from aseismic.errors import InputError, SimulationError

__all__ = ["Motion", "PrescribedResult", "check_substeps", "simulate_prescribed", "sinusoid", "sliding_velocity_offset",
           "stable_step"]

MAX_TOTAL_SUBSTEPS_VARIABLE, DEFAULT_MAX_TOTAL_SUBSTEPS = "ASEISMIC_MAX_TOTAL_SUBSTEPS", 2e8
"""The most RK4 sub-steps one integration of a device over its record may take (about ten seconds
of the compiled loop); a stiff parameter set needs more and is refused before it starts. The
environment variable raises (or lowers) it."""

STEP_SAFETY = 1.0
"""h * rho for the automatic sub-step; RK4's real stability limit is 2.785."""


class Motion(NamedTuple):
    """A prescribed piston motion: time (s), displacement (m), velocity (m/s).

    Parameters
    ----------
    time : numpy.ndarray
        The sample times (s), increasing.
    displacement : numpy.ndarray
        The piston displacement (m) at each time.
    velocity : numpy.ndarray
        The piston velocity (m/s) at each time.

    Examples
    --------
    >>> motion = sinusoid(1.0, 0.01, 1.0, 100.0)  # 1 Hz, 1 cm, 1 s at 100 Hz
    >>> len(motion.time), round(float(motion.velocity[0]), 5)  # 2π f a (m/s)
    (101, 0.06283)
    """

    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class PrescribedResult:
    """Response of a damper model to a prescribed motion (SI).

    ``voltage`` is the command the model saw (clipped at 0); ``states`` has one row per sample
    (columns as in the model's kernel, none for Bingham); ``step`` is the RK4 sub-step bound used.

    Parameters
    ----------
    model : DamperModel
        The model driven.
    time : numpy.ndarray
        The sample times (s).
    displacement : numpy.ndarray
        The piston displacement (m).
    velocity : numpy.ndarray
        The piston velocity (m/s).
    voltage : numpy.ndarray
        The command (V), clipped at 0.
    force : numpy.ndarray
        The damper's force (N), positive when it resists a positive velocity.
    states : numpy.ndarray, shape (samples, model.n_states)
        The model's internal states.
    step : float
        The RK4 sub-step bound used (s).

    Examples
    --------
    >>> import aseismic as asc
    >>> model = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)
    >>> motion = asc.sinusoid(1.0, 0.01, 1.0, 100.0)
    >>> result = asc.simulate_prescribed(model, motion.time, motion.displacement, velocity=motion.velocity)
    >>> result.force[:2].round(3).tolist(), result.states.shape
    ([103.142, 103.135], (101, 0))
    """

    model: DamperModel
    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    voltage: np.ndarray
    force: np.ndarray
    states: np.ndarray
    step: float


def sinusoid(frequency: float, amplitude: float, duration: float, fs: float) -> Motion:
    """``x = amplitude sin(2π f t)`` sampled at ``fs`` over ``[0, duration]``, with its exact
    velocity ``v = 2π f amplitude cos(2π f t)``.

    Parameters
    ----------
    frequency : float
        f (Hz), positive.
    amplitude : float
        The displacement amplitude (m), >= 0.
    duration : float
        The motion's length (s), positive, at least one sample interval.
    fs : float
        The sampling rate (Hz), positive.

    Returns
    -------
    Motion
        ``round(duration fs) + 1`` samples from t = 0.

    Raises
    ------
    InputError
        On the field out of range; on ``duration`` when it holds no sample interval.

    Examples
    --------
    >>> motion = sinusoid(2.5, 0.015, 0.4, 100.0)  # 2.5 Hz, 1.5 cm
    >>> len(motion.time), round(float(motion.displacement.max()), 4)
    (41, 0.015)
    """
    f = _validate.positive(frequency, "frequency")
    a = _validate.non_negative(amplitude, "amplitude")
    d = _validate.positive(duration, "duration")
    fs = _validate.positive(fs, "fs")
    n = int(round(d * fs))
    if n < 1:
        raise InputError(f"duration {d:g} s holds no sample interval at {fs:g} Hz", field="duration")
    time = np.arange(n + 1) / fs
    omega = 2.0 * math.pi * f
    return Motion(time, a * np.sin(omega * time), a * omega * np.cos(omega * time))


def stable_step(
    model: DamperModel, max_velocity: float, displacement_range: float = 0.0, max_voltage: float = 0.0
) -> float:
    """Automatic RK4 sub-step (s) for ``model`` over motions with ``|v| <= max_velocity`` (m/s),
    peak-to-peak displacement ``displacement_range`` (m) and command ``<= max_voltage`` (V).

    ``STEP_SAFETY / rho`` with ``rho`` the bound on the state Jacobian's spectral radius described
    in the module docstring; ``inf`` for the stateless Bingham model.

    Parameters
    ----------
    model : DamperModel
        The damper's parameters.
    max_velocity : float
        The largest piston speed ``|v|`` (m/s), >= 0.
    displacement_range : float, optional
        The motion's peak-to-peak displacement (m), >= 0.
    max_voltage : float, optional
        The largest command (V), >= 0.

    Returns
    -------
    float
        The sub-step (s).

    Raises
    ------
    InputError
        On ``model`` when it is not a damper parameter set; on the other fields when negative.

    Examples
    --------
    >>> import aseismic as asc
    >>> model = asc.BoucWenParameters(c0=50.0, k0=0.0, x0=0.0, alpha=1e4, gamma=3e4, beta=3e4, A=1.0, n=2.0)
    >>> round(asc.stable_step(model, 0.1), 5), asc.stable_step(asc.BinghamParameters(100.0, 50.0, 0.0), 0.1)
    (0.02041, inf)
    """
    _model_vector(model)
    v = _validate.non_negative(max_velocity, "max_velocity")
    d = _validate.non_negative(displacement_range, "displacement_range")
    u = _validate.non_negative(max_voltage, "max_voltage")
    rho = _rate_bound(model, v, d, u)
    return math.inf if rho <= 0.0 else STEP_SAFETY / rho


def check_substeps(total: float, step: float, what: str, field: str, error=SimulationError) -> None:
    """Refuse (``error`` about ``field``) an integration of ``total`` device sub-steps of about
    ``step`` s when that is above the limit :data:`DEFAULT_MAX_TOTAL_SUBSTEPS` (or the environment's)."""
    limit = _validate.environment_limit(MAX_TOTAL_SUBSTEPS_VARIABLE, DEFAULT_MAX_TOTAL_SUBSTEPS)
    if total > limit:
        raise error(f"{what} needs about {total:.3g} RK4 sub-steps of the damper model ({step:.3g} s each), above the "
                    f"limit {limit:.3g}: a parameter set this stiff would run for minutes; check the parameters or "
                    f"raise the limit with {MAX_TOTAL_SUBSTEPS_VARIABLE}", field=field)


def sliding_velocity_offset(model: DamperModel, displacement_range: float, max_voltage: float) -> float:
    """The sliding-velocity bound: ``|v - y'| <= |v| + offset`` (m/s) across the Bouc-Wen element
    of the modified and generalized models, over motions with peak-to-peak displacement
    ``displacement_range`` (m) and command ``<= max_voltage`` (V), with
    ``offset = (alpha z_max + k0 ptp(x)) / (c0 + c1)``, alpha at the largest command and the
    smallest ``c0 + c1`` (eq. 7.17 at 0 V); 0 for the other models, which slide at ``v``.
    """
    if isinstance(model, ModifiedBoucWenParameters):
        alpha, c = model.alpha, model.c0 + model.c1
    elif isinstance(model, GeneralizedParameters):
        alpha, c = model.at_voltage(max_voltage)[0], model.c0a + model.c1a  # smallest c0 + c1
    else:
        return 0.0
    return (alpha * model.z_max + model.k0 * displacement_range) / c


def _rate_bound(model: DamperModel, v: float, d: float, u: float) -> float:
    """Bound on the spectral radius of d(q')/dq (1/s) over a record; see the module docstring."""
    relative_velocity = v + sliding_velocity_offset(model, d, u)
    return float(_kernels.rate_bound(model.kind, model.to_array(), relative_velocity, u))


def simulate_prescribed(
    model: DamperModel,
    time,
    displacement,
    voltage=0.0,
    velocity=None,
    step: float | None = None,
    initial_state=None,
) -> PrescribedResult:
    """Force of ``model`` driven by a prescribed piston ``displacement`` (m) at ``time`` (s).

    ``voltage``: command to the current driver (V), a number or one value per sample; values below
    0 are clipped to 0 (the driver makes no negative current). Only the generalized model uses it.
    ``velocity``: m/s per sample; by central differences of the displacement when not given.
    ``step``: upper bound of the RK4 sub-step (s); by :func:`stable_step` when not given.
    ``initial_state``: the kernel state at ``time[0]``; by default the damper at rest at the first
    displacement with the first command held (``model.initial_state(x[0], voltage[0])``).
    Pass a :class:`Motion` by name (``m.time, m.displacement, velocity=m.velocity``): unpacked
    positionally its velocity would land in ``voltage``.

    The model's states are integrated by RK4 with sub-steps of at most ``step`` in each sample
    interval, the motion interpolated linearly within it.

    Parameters
    ----------
    model : DamperModel
        The damper's parameters.
    time : array_like of float
        The sample times (s), strictly increasing, at least two.
    displacement : array_like of float
        The piston displacement (m), one per time.
    voltage : float or array_like of float, optional
        The command (V), one value or one per time.
    velocity : array_like of float, optional
        The piston velocity (m/s), one per time.
    step : float, optional
        The RK4 sub-step bound (s), positive.
    initial_state : array_like of float, optional
        The model's state at ``time[0]``.

    Returns
    -------
    PrescribedResult
        The force (N) and states at every time.

    Raises
    ------
    InputError
        On ``model`` when it is not a parameter set, on ``time``, ``displacement``, ``velocity``,
        ``voltage``, ``step`` or ``initial_state`` when not finite or not one per sample.
    SimulationError
        On ``model`` when it needs more RK4 sub-steps than ``ASEISMIC_MAX_TOTAL_SUBSTEPS`` (or the
        per-interval limit) allow; on ``step`` when the integration diverges or has not converged
        at that step.

    Examples
    --------
    >>> import aseismic as asc
    >>> model = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # f = f_f sgn(v) + c0 v + f0 (N)
    >>> motion = asc.sinusoid(1.0, 0.01, 1.0, 100.0)
    >>> result = asc.simulate_prescribed(model, motion.time, motion.displacement, velocity=motion.velocity)
    >>> round(float(result.force[0]), 3)  # 100 + 50 · 0.0628
    103.142
    """
    kind, params = _model_vector(model)
    t = _time_vector(time)
    x = _sample_vector(displacement, "displacement", t.size)
    v = np.gradient(x, t) if velocity is None else _sample_vector(velocity, "velocity", t.size)
    u = np.maximum(_command_vector(voltage, t.size), 0.0)
    q = _initial_state(model, initial_state, x[0], u[0])
    if step is None:
        u_max = float(np.max(u))
        if isinstance(model, GeneralizedParameters):
            u_max = max(u_max, float(q[2]))
        h = stable_step(model, float(np.max(np.abs(v))), float(np.ptp(x)), u_max)
    else:
        h = _validate.positive(step, "step")
    h = min(h, float(np.max(np.diff(t))))
    if model.n_states:
        check_substeps(float(np.sum(np.ceil(np.diff(t) / h - 1e-9))), h, "the prescribed motion", "model")
    forces = np.empty(t.size)
    states = np.empty((t.size, model.n_states))
    cap = _kernels.max_substeps()
    stopped, needed = _kernels.run_prescribed(kind, params, q, t, x, v, u, h, forces, states, cap)
    if needed < 0:
        raise _validate.diverged(f"the force or a state of {type(model).__name__}", float(t[stopped + 1]), "step",
                                 f"give a smaller step than {h:.3g} s")
    if stopped >= 0:
        values = ", ".join(f"{name}={value:.4g}" for name, value in model.to_dict().items())
        raise SimulationError(f"{type(model).__name__}({values}) needs {needed:.3g} RK4 sub-steps of {h:.3g} s in "
                              f"the sample interval at t = {t[stopped]:g} s, above the limit {cap} per interval: "
                              f"the parameter set is too stiff to integrate; check it, or raise the limit with "
                              f"{_kernels.MAX_SUBSTEPS_VARIABLE}", field="model")
    _check_converged(model, states, h)
    return PrescribedResult(model, t, x, v, u, forces, states, h)


def _model_vector(model) -> tuple[int, np.ndarray]:
    if not isinstance(model, MODEL_CLASSES):
        raise InputError(f"must be a damper parameter set, got {type(model).__name__}", field="model")
    return int(model.kind), np.ascontiguousarray(model.to_array(), dtype=np.float64)


def _time_vector(time) -> np.ndarray:
    t = np.ascontiguousarray(_validate.finite_array(time, "time", ndim=1, min_size=2))
    steps = np.diff(t)
    if np.any(steps <= 0.0):
        bad = int(np.flatnonzero(steps <= 0.0)[0])
        raise InputError(f"must increase strictly; time[{bad + 1}] = {t[bad + 1]:g} <= time[{bad}]", field="time")
    return t


def _sample_vector(values, field: str, n: int) -> np.ndarray:
    array = np.ascontiguousarray(_validate.finite_array(values, field, ndim=1))
    if array.size != n:
        raise InputError(f"must have one value per time sample ({n}), got {array.size}", field=field)
    return array


def _command_vector(voltage, n: int) -> np.ndarray:
    if np.ndim(voltage) == 0:
        return np.full(n, _validate.finite_number(voltage, "voltage"))
    return _sample_vector(voltage, "voltage", n)


def _initial_state(model, state, x0: float, u0: float) -> np.ndarray:
    if state is None:
        return np.ascontiguousarray(model.initial_state(x0, u0), dtype=np.float64)
    q = np.array(_validate.finite_array(state, "initial_state", ndim=1, min_size=0), dtype=np.float64)
    if q.size != model.n_states:
        raise InputError(f"must have {model.n_states} values for this model, got {q.size}", field="initial_state")
    return q


_Z_COLUMN = {BoucWenParameters: 0, ModifiedBoucWenParameters: 1, GeneralizedParameters: 1}


def _check_converged(model, states, h: float) -> None:
    """Raise SimulationError when the run diverged though its forces stayed finite (the kernel
    stops at a non-finite one): a Bouc-Wen z beyond its bound max(|z(0)|, z_max) by more than 5 %
    (the exact solution never leaves it)."""
    message = f"the integration diverged with sub-step {h:g} s; give a smaller step"
    column = _Z_COLUMN.get(type(model))
    if column is not None and states.shape[0]:
        bound = max(abs(float(states[0, column])), model.z_max)
        if np.max(np.abs(states[:, column])) > 1.05 * bound:
            raise SimulationError(message, field="step")
