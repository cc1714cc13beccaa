"""MR damper parameters from prescribed-motion tests (a load frame's, or a damper's in place).

Output-error least squares: the model is driven by each test's measured displacement, velocity and
command (clipped at 0 V, as the current driver does) and its force is compared with the measured
force. The residual of test k is ``(f_model - f_measured) / (sigma_f sqrt(N))``, so the cost is
the sum over tests of E_t^2. The fit is scipy's bounded trust-region least squares
(``least_squares``, method "trf") on parameters scaled by their start values; the Jacobian is by
forward differences, every (parameter set, test) pair integrated in parallel
(``_kernels.run_batch``) with the same RK4 sub-steps, chosen for the current parameters by
:func:`substeps` (the bound of :func:`aseismic.devices.stable_step` at each sample interval's own
velocity: the step follows convergence, not a hand setting, and the differences see no change of
step). The parameters of :data:`FORCE_ONLY` enter the force alone: their perturbed forces are the
residual run's recorded states put through the force (``_kernels.forces_along``), the numbers a
run would give, without one. The solver runs on one BLAS thread: its SVDs of the tall Jacobian are
several times faster so on two cores than with OpenBLAS's threads beside the model runs.

Bounds (:func:`default_bounds`) are physical where physics gives one: damping, stiffness and yield
coefficients that may vanish have 0 as lower bound; those the equations divide by (c1, c1a, the
Gamota-Filisko c0, c1, k2, eta) and the hysteresis shape (gamma, beta, kept positive so that
z_max stays finite) stay within a factor SPREAD below the start; upper bounds are SPREAD times
the start.

Prior (``prior``, default :data:`PRIOR`): one residual row ``prior * ln(p / p_start)`` per free
parameter (``prior * (p - p_start) / scale`` for the offsets x0, f0). It is mild: moving a
parameter by a factor e costs ``prior**2`` = 1e-4 of the cost, about 0.3 % of the cost of the
measured test's fit, so what the data determine moves freely, and what they do not determine (on
the measured random test: k0, c1b, beta, k1 x0) stays near the start instead of drifting to a
bound. ``prior=0`` is plain least squares, as for the comparisons of Table 7.1, whose claims are
about best fits.

Redundancy: in the Bouc-Wen family, ``(alpha, A, gamma, beta)`` and ``(alpha l, A / l,
gamma l^(n-1), beta l^(n-1))`` give the same force, so one direction is not identifiable: the
default holds ``A`` at its start value, which removes that direction without losing any force
history, and ``n`` at its start value.

Start points (:func:`default_start`): the damper start registered for the model's class
(:data:`~aseismic.presets.DAMPER_STARTS`, filled as every preset registry is).
"""

from __future__ import annotations

import dataclasses
import time as clock
from collections.abc import Callable

import numpy as np
import scipy.optimize

from aseismic import _validate
from aseismic._blas import single_threaded_blas
from aseismic.devices import MODEL_CLASSES, simulate_prescribed
from aseismic.devices._kernels import max_substeps
from aseismic.devices.models import (
    DamperModel,
    GamotaFiliskoParameters,
    GeneralizedParameters,
)
from aseismic.devices.prescribed import STEP_SAFETY, check_substeps, sliding_velocity_offset
from aseismic.errors import IdentificationError, InputError
from aseismic.identify import _kernels
from aseismic.identify.error_norms import ErrorNorms, error_norms
from aseismic.measured import TestRecord
from aseismic.presets import DAMPER_STARTS

__all__ = ["DamperFit", "DamperTest", "damper_norms", "default_bounds", "default_start", "fit_damper", "predict",
           "substeps"]

DEFAULT_FIXED = ("n", "A")
"""Held by default: the exponent, and A, which the scaling redundancy makes free to fix."""
FTOL = 1e-5
"""Stop when an iteration lowers the cost by less than this fraction."""
SPREAD = 20.0
"""Default bounds: at most a factor SPREAD from the start value (see :func:`default_bounds`)."""
PRIOR = 0.01
"""Default weight of the pull toward the start (see the module docstring)."""
FORCE_ONLY = {
    "BinghamParameters": ("f_f", "c0", "f0"),
    "GamotaFiliskoParameters": ("f0",),
    "BoucWenParameters": ("c0", "k0", "x0", "alpha"),
    "ModifiedBoucWenParameters": ("k1", "x0"),
    "GeneralizedParameters": ("k1", "x0"),
}
"""By model, the parameters that enter the force alone, not the state equations: the Jacobian's
columns for them are the base run's states put through the force with the parameter moved (the
numbers a run would give), not runs."""
_MAY_VANISH = {"f_f", "c0", "k0", "k1", "alpha", "c0a", "c0b", "c1b", "alpha_a", "alpha_b"}
"""Coefficients that are physically >= 0 and may be 0 (lower bound 0), except where a model divides
by them (the Gamota-Filisko c0)."""


@dataclasses.dataclass(frozen=True, eq=False)
class DamperTest:
    """A prescribed-motion test in SI: time (s), displacement (m), velocity (m/s), command (V, as
    measured) and force (N).

    Parameters
    ----------
    name : str
        The test's name (the prefix of its errors' fields).
    time : array_like of float
        The sample times (s), strictly increasing, at least three.
    displacement : array_like of float
        The piston displacement (m).
    velocity : array_like of float
        The piston velocity (m/s).
    voltage : array_like of float
        The command as measured (V); the damper sees ``max(voltage, 0)``.
    force : array_like of float
        The measured force (N), not constant.

    Raises
    ------
    InputError
        On ``<name>.time`` when not strictly increasing; on ``<name>.<key>`` when not finite or not
        one per sample; on ``<name>.force`` when constant.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> test.time.size, float(test.command.max())
    (401, 0.0)
    """

    __test__ = False

    name: str
    time: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    voltage: np.ndarray
    force: np.ndarray

    def __post_init__(self):
        t = _validate.finite_array(self.time, f"{self.name}.time", ndim=1, min_size=3)
        if np.any(np.diff(t) <= 0):
            raise InputError("must increase strictly", field=f"{self.name}.time")
        object.__setattr__(self, "time", t)
        for key in ("displacement", "velocity", "voltage", "force"):
            values = _validate.finite_array(getattr(self, key), f"{self.name}.{key}", ndim=1)
            if values.size != t.size:
                raise InputError(f"has {values.size} samples, time has {t.size}", field=f"{self.name}.{key}")
            object.__setattr__(self, key, values)
        if np.std(self.force) == 0:
            raise InputError("is constant", field=f"{self.name}.force")

    @classmethod
    def from_record(cls, record: TestRecord) -> "DamperTest":
        """From channels ``x`` (m), ``v`` (V), ``f`` (N) and, if present, ``xdot`` (m/s; else by
        central differences of x)."""
        for key in ("x", "v", "f"):
            record[key]
        velocity = record.channels.get("xdot")
        if velocity is None:
            velocity = np.gradient(record["x"], record.time)
        return cls(record.name, record.time, record["x"], velocity, record["v"], record["f"])

    def part(self, start: float, stop: float, name: str | None = None) -> "DamperTest":
        """The samples between the fractions ``start`` and ``stop`` of the record (0 to 1)."""
        lo, hi = (_validate.non_negative(v, "fraction") for v in (start, stop))
        if not lo < hi <= 1.0:
            raise InputError(f"must satisfy 0 <= start < stop <= 1, got ({lo:g}, {hi:g})", field="fraction")
        n = self.time.size
        keep = slice(int(round(lo * n)), int(round(hi * n)))
        return DamperTest(name or f"{self.name}[{lo:g}:{hi:g}]", self.time[keep], self.displacement[keep],
                          self.velocity[keep], self.voltage[keep], self.force[keep])

    @property
    def command(self) -> np.ndarray:
        """The command the damper sees: max(voltage, 0)."""
        return np.maximum(self.voltage, 0.0)


@dataclasses.dataclass(frozen=True, eq=False)
class DamperFit:
    """A fitted model, its error norms on each fitting test, the cost (sum of E_t^2 over the tests,
    plus the prior's rows), the number of model runs, the wall time (s) and whether the optimizer
    reported convergence.

    Parameters
    ----------
    model : DamperModel
        The fitted parameters.
    start : DamperModel
        The start point.
    norms : dict of str to ErrorNorms
        By test, the fitted model's error norms.
    cost : float
        Σ E_t² over the tests, plus the prior's rows (dimensionless).
    evaluations : int
        The model runs.
    seconds : float
        The wall time (s).
    converged : bool
        Whether the optimizer reported convergence.
    message : str
        The optimizer's message.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> fit = asc.fit_damper([test], asc.BinghamParameters, start=asc.BinghamParameters(80.0, 40.0, 0.0), prior=0.0)
    >>> fit.converged, sorted(fit.norms)
    (True, ['sine'])
    """

    model: DamperModel
    start: DamperModel
    norms: dict[str, ErrorNorms]
    cost: float
    evaluations: int
    seconds: float
    converged: bool
    message: str


def predict(model: DamperModel, test: DamperTest) -> np.ndarray:
    """The model's force along ``test`` (N), integrated with the automatic stable step
    (:func:`simulate_prescribed` with the test's motion and command).

    Parameters
    ----------
    model : DamperModel
        The damper's parameters.
    test : DamperTest
        The prescribed motion and command.

    Returns
    -------
    numpy.ndarray
        The force (N) at each sample.

    Raises
    ------
    InputError
        As :func:`simulate_prescribed`.
    SimulationError
        As :func:`simulate_prescribed`.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> bool(np.allclose(asc.predict(truth, test), test.force))
    True
    """
    return simulate_prescribed(model, test.time, test.displacement, test.command, velocity=test.velocity).force


def substeps(model: DamperModel, test: DamperTest) -> np.ndarray:
    """RK4 sub-steps per sample interval of ``test`` for ``model`` (what the fit integrates with):
    ``h rho <= STEP_SAFETY`` with the bound ``rho`` of :func:`aseismic.devices.stable_step` taken
    at each interval's own velocity rather than the record's peak. For the modified models the
    sliding velocity ``v - y'`` is bounded by ``|v| + (alpha z_max + k0 ptp(x)) / (c0 + c1)``, with
    alpha at the largest command and the smallest ``c0 + c1``
    (:func:`aseismic.devices.prescribed.sliding_velocity_offset`, as ``stable_step`` does)."""
    u_max = float(np.max(test.command))
    offset = sliding_velocity_offset(model, float(np.ptp(test.displacement)), u_max)
    return _kernels.substeps(model.kind, np.ascontiguousarray(model.to_array()), test.time, test.velocity,
                             offset, u_max, STEP_SAFETY)


def damper_norms(model: DamperModel, test: DamperTest) -> ErrorNorms:
    """E_t, E_x, E_xdot (eq. 7.12, :func:`error_norms`) of ``model``'s predicted force on ``test``.

    Parameters
    ----------
    model : DamperModel
        The damper's parameters.
    test : DamperTest
        The measured test.

    Returns
    -------
    ErrorNorms
        The three normalized errors (dimensionless).

    Raises
    ------
    InputError
        As :func:`predict` and :func:`error_norms`.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> asc.damper_norms(truth, test)
    ErrorNorms(E_t=0.0, E_x=0.0, E_xdot=0.0)
    """
    return error_norms(test.time, test.force, predict(model, test), test.displacement, test.velocity)


def default_start(model_type) -> DamperModel:
    """The start point registered for ``model_type`` (a parameter class or its name) in
    :data:`~aseismic.presets.DAMPER_STARTS`; InputError (field ``model``) where none is."""
    name = model_type if isinstance(model_type, str) else getattr(model_type, "__name__", "")
    return DAMPER_STARTS.get(name, field="model")


def default_bounds(start: DamperModel) -> dict[str, tuple[float, float]]:
    """Bounds for each parameter. Positive values: up to ``start * SPREAD``, down to 0 for the
    coefficients that may vanish physically (damping, stiffness, yield force and their per-volt
    parts, except the Gamota-Filisko c0 the model divides by), to ``start / SPREAD`` for the others
    (c1, c1a, Gamota-Filisko c0, c1, k2, gamma, beta, A, n, eta). Offsets (x0, f0) and values that
    start at 0: a span of SPREAD times the largest value of the same kind either side (from 0 for
    coefficients).

    Parameters
    ----------
    start : DamperModel
        The start point.

    Returns
    -------
    dict of str to tuple of float
        Parameter name → (low, high), in the parameter's unit.

    Examples
    --------
    >>> import aseismic as asc
    >>> asc.default_bounds(asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0))
    {'f_f': (0.0, 2000.0), 'c0': (0.0, 1000.0), 'f0': (-2000.0, 2000.0)}
    """
    bounds = {}
    for name, value in start.to_dict().items():
        if value > 0 and name not in ("x0", "f0"):
            vanish = name in _MAY_VANISH and not (isinstance(start, GamotaFiliskoParameters) and name == "c0")
            bounds[name] = (0.0 if vanish else value / SPREAD, value * SPREAD)
        else:
            span = SPREAD * max(abs(value), _typical(start, name))
            bounds[name] = (-span if name in ("x0", "f0") else 0.0, span)
    return bounds


def _typical(start: DamperModel, name: str) -> float:
    """A magnitude for a parameter that starts at 0: the 0 V value for a per-volt coefficient
    (c0b ~ c0a), else 0.1 m for x0, 100 N for f0, 1 otherwise."""
    values = start.to_dict()
    partner = name[:-1] + "a" if name.endswith("b") else ""
    if abs(values.get(partner, 0.0)) > 0:
        return abs(values[partner])
    return {"x0": 0.1, "f0": 100.0}.get(name, 1.0)


def fit_damper(tests, model_type=GeneralizedParameters, start: DamperModel | None = None,
               bounds: dict | None = None, fixed=None, max_evaluations: int = 60,
               progress: Callable[[int, float], None] | None = None, prior: float = PRIOR) -> DamperFit:
    """Fit ``model_type`` (a parameter class) to ``tests`` (DamperTests) by bounded least squares.

    ``start``: the start point (default: the registered one, :func:`default_start`); ``bounds``: name →
    (low, high), merged over :func:`default_bounds`; ``fixed``: names held at their start value
    (default: ``n`` and ``A`` where the model has them);
    ``max_evaluations``: of the residuals (each Jacobian adds one run per free parameter not in
    :data:`FORCE_ONLY`);
    ``progress(evaluation, cost)`` is called after each evaluation of the residuals (the cost
    includes the prior's rows);
    ``prior``: weight of the pull toward the start (module docstring; 0 for plain least squares).

    The residuals are ``(F_measured − F_model) / (σ_F √N)`` per test (so their squares sum to E_t²)
    and the prior's rows; scipy's trust-region reflective ``least_squares`` minimizes them within
    the bounds, with a finite-difference Jacobian.

    Parameters
    ----------
    tests : iterable of DamperTest
        The fitting tests, at least one.
    model_type : type, optional
        The parameter class to fit.
    start : DamperModel, optional
        The start point, of ``model_type``.
    bounds : dict of str to tuple of float, optional
        Name → (low, high) over :func:`default_bounds`.
    fixed : iterable of str, optional
        Names held at their start value.
    max_evaluations : int, optional
        The most evaluations of the residuals.
    progress : callable, optional
        ``progress(evaluation, cost)`` after each evaluation.
    prior : float, optional
        The weight of the pull toward the start, >= 0.

    Returns
    -------
    DamperFit
        The fitted model, its norms, the cost and the optimizer's account.

    Raises
    ------
    InputError
        On ``tests`` when not DamperTests, ``model`` when ``model_type`` is not a damper class,
        ``start`` when not of it, ``prior`` when negative; on ``fixed`` for a name not the model's
        or when nothing is left to fit; on ``bounds`` or ``bounds.<name>`` for an unknown name, a
        malformed pair or one that excludes the start value.
    IdentificationError
        On ``bounds`` when the model diverges during the fit.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> fit = asc.fit_damper([test], asc.BinghamParameters, start=asc.BinghamParameters(80.0, 40.0, 0.0), prior=0.0)
    >>> {name: round(value, 3) for name, value in fit.model.to_dict().items()}
    {'f_f': 100.0, 'c0': 50.0, 'f0': 0.0}
    """
    tests = list(tests)
    if not tests or not all(isinstance(t, DamperTest) for t in tests):
        raise InputError("must be one or more DamperTest", field="tests")
    if model_type not in MODEL_CLASSES:
        raise InputError(f"must be a damper parameter class, got {model_type!r}", field="model")
    start = start if start is not None else default_start(model_type)
    if not isinstance(start, model_type):
        raise InputError(f"must be a {model_type.__name__}, got {type(start).__name__}", field="start")
    problem = _Problem(tests, start, _free(start, fixed), _bounds(start, bounds or {}), progress,
                       _validate.non_negative(prior, "prior"))
    began = clock.perf_counter()
    with single_threaded_blas():
        solution = scipy.optimize.least_squares(problem.residuals, problem.initial, jac=problem.jacobian,
                                                bounds=problem.limits, method="trf", x_scale=1.0,
                                                ftol=FTOL, xtol=1e-6, gtol=1e-8, max_nfev=max_evaluations)
    seconds = clock.perf_counter() - began
    model = problem.model(solution.x)
    norms = {test.name: damper_norms(model, test) for test in tests}
    return DamperFit(model, start, norms, float(2 * solution.cost), problem.evaluations, seconds,
                     bool(solution.success), str(solution.message))


def _free(start: DamperModel, fixed) -> list[str]:
    names = list(start.to_dict())
    if fixed is None:
        fixed = [name for name in DEFAULT_FIXED if name in names]
    for name in fixed:
        if name not in names:
            raise InputError(f"{name!r} is not a parameter of {type(start).__name__} ({names})", field="fixed")
    free = [name for name in names if name not in fixed]
    if not free:
        raise InputError("leaves no parameter to fit", field="fixed")
    return free


def _bounds(start: DamperModel, given: dict) -> dict[str, tuple[float, float]]:
    bounds = default_bounds(start)
    values = start.to_dict()
    for name, pair in given.items():
        if name not in bounds:
            raise InputError(f"{name!r} is not a parameter of {type(start).__name__}", field="bounds")
        try:
            low, high = (_validate.finite_number(v, f"bounds.{name}") for v in pair)
        except (TypeError, ValueError):
            raise InputError(f"must be a pair [low, high], got {pair!r}", field=f"bounds.{name}") from None
        bounds[name] = (low, high)
    for name, (low, high) in bounds.items():
        if not low <= values[name] <= high or low >= high:
            raise InputError(f"[{low:g}, {high:g}] excludes the start value {values[name]:g}",
                             field=f"bounds.{name}")
    return bounds


class _Problem:
    """Residuals and Jacobian in scaled parameters theta = p / |p_start|.

    The tests are concatenated once (``_kernels.run_batch`` runs every parameter row on every test
    in parallel). With ``prior > 0`` the residual gains one row per free parameter,
    ``prior * ln(p / p_start)`` (``prior * (p - p_start) / scale`` for the offsets x0, f0, values
    that start at 0 and bounds that admit negative values), which pulls toward the start what the
    data do not determine.
    """

    def __init__(self, tests, start, free, bounds, progress, prior=0.0):
        self.tests, self.start, self.free, self.progress = tests, start, free, progress
        self.values = start.to_dict()
        self.scale = np.array([abs(self.values[n]) or max(abs(bounds[n][0]), abs(bounds[n][1])) for n in free])
        self.initial = np.array([self.values[n] for n in free]) / self.scale
        self.limits = (np.array([bounds[n][0] for n in free]) / self.scale,
                       np.array([bounds[n][1] for n in free]) / self.scale)
        self.prior = float(prior)
        self.logarithmic = np.array([self.values[n] > 0 and n not in ("x0", "f0") and bounds[n][0] >= 0
                                     for n in free])
        self.bounds = np.cumsum([0] + [t.time.size for t in tests]).astype(np.int64)
        join = lambda key: np.ascontiguousarray(np.concatenate([getattr(t, key) for t in tests]))  # noqa: E731
        self.time, self.x, self.v, self.command, self.force = (join(k) for k in
                                                               ("time", "displacement", "velocity", "command", "force"))
        self.sigma = [float(np.std(t.force)) for t in tests]
        self.weight = np.concatenate([np.full(t.time.size, 1.0 / (s * np.sqrt(t.time.size)))
                                      for t, s in zip(tests, self.sigma)])
        self.evaluations = 0
        self.force_only = np.array([n in FORCE_ONLY[type(start).__name__] for n in free])
        self._cache: tuple[bytes, np.ndarray, np.ndarray, np.ndarray] | None = None

    def model(self, theta) -> DamperModel:
        values = dict(self.values)
        values.update(zip(self.free, np.asarray(theta) * self.scale))
        return type(self.start)(**values)

    def _runs(self, theta_rows: np.ndarray, counts: np.ndarray, record: bool = False):
        """Forces of each parameter row on the concatenated tests, (rows, samples); with
        ``record``, also the states along the way, (rows, samples, state width)."""
        models = [self.model(theta) for theta in theta_rows]
        params = np.array([m.to_array() for m in models])
        width = max(self.start.n_states, 1)
        states = np.zeros((len(models), len(self.tests), width))
        for j, m in enumerate(models):
            for k, test in enumerate(self.tests):
                states[j, k, : m.n_states] = m.initial_state(test.displacement[0], test.command[0])
        forces = np.empty((len(models), self.time.size))
        trajectories = np.full((len(models), self.time.size if record else 0, width), np.nan)  # nan past a stop
        _kernels.run_batch(self.start.kind, params, states, self.bounds, self.time, self.x, self.v, self.command,
                           counts, forces, trajectories, max_substeps())
        self.evaluations += len(models)
        return (forces, trajectories) if record else forces

    def _perturbed_forces(self, rows: np.ndarray, counts: np.ndarray, trajectory: np.ndarray) -> np.ndarray:
        """Forces of the rows, each ``theta`` with one parameter moved: integrated where the moved
        parameter enters the state equations, along the base ``trajectory`` where it enters the
        force alone (the same numbers, without a run)."""
        forces = np.empty((len(rows), self.time.size))
        dynamic = ~self.force_only
        if np.any(dynamic):
            forces[dynamic] = self._runs(rows[dynamic], counts)
        if np.any(self.force_only):
            params = np.array([self.model(theta).to_array() for theta in rows[self.force_only]])
            along = np.empty((len(params), self.time.size))
            _kernels.forces_along(self.start.kind, params, trajectory, self.x, self.v, self.command, along)
            forces[self.force_only] = along
        return forces

    def _counts(self, theta) -> np.ndarray:
        model = self.model(theta)
        counts = np.ones(self.time.size, dtype=np.int64)
        for k, test in enumerate(self.tests):
            counts[self.bounds[k] : self.bounds[k + 1] - 1] = substeps(model, test)
        if model.n_states:  # refuse a stiff set before the compiled loop spends minutes on it
            at_start = np.array_equal(np.asarray(theta, float), self.initial)
            total = float(np.sum(counts)) - len(self.tests)  # a test's last sample starts no interval
            duration = sum(float(test.time[-1] - test.time[0]) for test in self.tests)
            check_substeps(total, duration / max(total, 1.0), f"one run of {type(model).__name__} over the tests",
                           "start" if at_start else "bounds", IdentificationError)
        return counts

    def _data_residual(self, forces: np.ndarray) -> np.ndarray:
        error = forces - self.force
        for k, s in enumerate(self.sigma):  # a diverged run: a large, constant error on that test
            part = slice(self.bounds[k], self.bounds[k + 1])
            if not np.all(np.isfinite(error[part])):
                error[part] = 1e3 * s
        return error * self.weight

    def _prior_residual(self, theta) -> np.ndarray:
        if self.prior <= 0.0:
            return np.empty(0)
        theta = np.asarray(theta, float)
        deviation = np.where(self.logarithmic, np.log(np.where(self.logarithmic, theta, 1.0)),
                             theta - self.initial)
        return self.prior * deviation

    def residuals(self, theta) -> np.ndarray:
        counts = self._counts(theta)
        forces, trajectories = self._runs(np.asarray(theta)[None, :], counts, record=True)
        data = self._data_residual(forces[0])
        residual = np.concatenate([data, self._prior_residual(theta)])
        self._cache = (np.asarray(theta).tobytes(), residual, counts, trajectories[0])
        if self.progress is not None:
            self.progress(self.evaluations, float(residual @ residual))
        return residual

    def jacobian(self, theta) -> np.ndarray:
        theta = np.asarray(theta, float)
        if self._cache is None or self._cache[0] != theta.tobytes():
            self.residuals(theta)
        _, base, counts, trajectory = self._cache
        delta = 1e-6 * np.maximum(np.abs(theta), 1e-3)
        upper = self.limits[1]
        delta = np.where(theta + delta > upper, -delta, delta)  # stay inside the bounds
        forces = self._perturbed_forces(theta[None, :] + np.diag(delta), counts, trajectory)
        data = base[: self.time.size]
        columns = np.column_stack([(self._data_residual(forces[k]) - data) / delta[k] for k in range(theta.size)])
        if not np.all(np.isfinite(columns)):
            raise IdentificationError("the model diverged while differencing; tighten the bounds", field="bounds")
        if self.prior > 0.0:
            prior = np.diag(self.prior * np.divide(1.0, theta, out=np.ones_like(theta), where=self.logarithmic))
            columns = np.vstack([columns, prior])
        return columns
