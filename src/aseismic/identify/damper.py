"""MR damper parameters from prescribed-motion tests (the seed's sections 7.3-7.4, 9.2.2).

Output-error least squares: the model is driven by each test's measured displacement, velocity and
command (clipped at 0 V, as the current driver does) and its force is compared with the measured
force. The residual of test k is ``(f_model - f_measured) / (sigma_f sqrt(N))``, so the cost is
the sum over tests of E_t^2 (eq. 7.12). The fit is scipy's bounded trust-region least squares
(``least_squares``, method "trf") on parameters scaled by their start values; the Jacobian is by
forward differences, all columns of one test integrated in parallel (``_kernels.run_batch``) with
the same RK4 sub-step, which is chosen for the current parameters by
:func:`aseismic.devices.stable_step` (so the step follows convergence, not a hand setting, and the
differences see no change of step).

Redundancy: in the Bouc-Wen family, ``(alpha, A, gamma, beta)`` and ``(alpha l, A / l,
gamma l^(n-1), beta l^(n-1))`` give the same force, so one direction is not identifiable: the
default holds ``A`` at its start value, which removes that direction without losing any force
history, and ``n`` at the seed's 2.
"""

from __future__ import annotations

import dataclasses
import time as clock
from collections.abc import Callable

import numpy as np
import scipy.optimize

from aseismic import _validate
from aseismic.devices import MODEL_CLASSES, preset, simulate_prescribed, stable_step
from aseismic.devices.models import DamperModel, GeneralizedParameters
from aseismic.errors import IdentificationError, InputError
from aseismic.identify import _kernels
from aseismic.identify.error_norms import ErrorNorms, error_norms
from aseismic.io.records import TestRecord

__all__ = ["DamperFit", "DamperTest", "damper_norms", "default_bounds", "default_start", "fit_damper", "predict"]

START_PRESETS = {
    "BinghamParameters": "bingham-1.5v",
    "GamotaFiliskoParameters": "gamota-filisko-1.5v",
    "BoucWenParameters": "bouc-wen-1.5v",
    "ModifiedBoucWenParameters": "modified-bouc-wen-1.5v",
    "GeneralizedParameters": "table-7.2",
}
"""The seed's fits, used as start points."""

DEFAULT_FIXED = ("n", "A")
"""Held by default: the seed's exponent, and A, which the scaling redundancy makes free to fix."""
FTOL = 1e-5
"""Stop when an iteration lowers the cost by less than this fraction."""
SPREAD = 20.0
"""Default bounds: a factor SPREAD either side of the start value (see :func:`default_bounds`)."""


@dataclasses.dataclass(frozen=True, eq=False)
class DamperTest:
    """A prescribed-motion test in SI: time (s), displacement (m), velocity (m/s), command (V, as
    measured) and force (N)."""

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
    """A fitted model, its error norms on each fitting test, the cost (sum of E_t^2), the number of
    model evaluations, the wall time (s) and whether the optimizer reported convergence."""

    model: DamperModel
    start: DamperModel
    norms: dict[str, ErrorNorms]
    cost: float
    evaluations: int
    seconds: float
    converged: bool
    message: str


def predict(model: DamperModel, test: DamperTest) -> np.ndarray:
    """The model's force along ``test`` (N), integrated with the automatic stable step."""
    return simulate_prescribed(model, test.time, test.displacement, test.command, velocity=test.velocity).force


def damper_norms(model: DamperModel, test: DamperTest) -> ErrorNorms:
    """E_t, E_x, E_xdot of ``model`` on ``test``."""
    return error_norms(test.time, test.force, predict(model, test), test.displacement, test.velocity)


def default_start(model_type) -> DamperModel:
    """The seed's parameter set for ``model_type`` (a parameter class or its name)."""
    name = model_type if isinstance(model_type, str) else getattr(model_type, "__name__", "")
    if name not in START_PRESETS:
        raise InputError(f"unknown damper model {name!r}", field="model")
    return preset(START_PRESETS[name])


def default_bounds(start: DamperModel) -> dict[str, tuple[float, float]]:
    """Bounds for each parameter: [start / SPREAD, start * SPREAD] for positive values; for
    offsets (x0, f0) and values that start at 0, a span of SPREAD times the largest value of the
    same kind either side. Lower bounds of parameters that must stay positive stay above 0."""
    bounds = {}
    for name, value in start.to_dict().items():
        if value > 0 and name not in ("x0", "f0"):
            bounds[name] = (value / SPREAD, value * SPREAD)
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
               progress: Callable[[int, float], None] | None = None) -> DamperFit:
    """Fit ``model_type`` (a parameter class) to ``tests`` (DamperTests) by bounded least squares.

    ``start``: the start point (default: the seed's set, :func:`default_start`); ``bounds``: name →
    (low, high), merged over :func:`default_bounds`; ``fixed``: names held at their start value
    (default: ``n`` and ``A`` where the model has them);
    ``max_evaluations``: of the residuals (each Jacobian adds one run per free parameter);
    ``progress(evaluation, cost)`` is called after each evaluation of the residuals.
    """
    tests = list(tests)
    if not tests or not all(isinstance(t, DamperTest) for t in tests):
        raise InputError("must be one or more DamperTest", field="tests")
    if model_type not in MODEL_CLASSES:
        raise InputError(f"must be a damper parameter class, got {model_type!r}", field="model")
    start = start if start is not None else default_start(model_type)
    if not isinstance(start, model_type):
        raise InputError(f"must be a {model_type.__name__}, got {type(start).__name__}", field="start")
    problem = _Problem(tests, start, _free(start, fixed), _bounds(start, bounds or {}), progress)
    began = clock.perf_counter()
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
    """Residuals and Jacobian in scaled parameters theta = p / |p_start|."""

    def __init__(self, tests, start, free, bounds, progress):
        self.tests, self.start, self.free, self.progress = tests, start, free, progress
        self.values = start.to_dict()
        self.scale = np.array([abs(self.values[n]) or max(abs(bounds[n][0]), abs(bounds[n][1])) for n in free])
        self.initial = np.array([self.values[n] for n in free]) / self.scale
        self.limits = (np.array([bounds[n][0] for n in free]) / self.scale,
                       np.array([bounds[n][1] for n in free]) / self.scale)
        self.evaluations = 0
        self._cache: tuple[bytes, np.ndarray, list] | None = None

    def model(self, theta) -> DamperModel:
        values = dict(self.values)
        values.update(zip(self.free, np.asarray(theta) * self.scale))
        return type(self.start)(**values)

    def _runs(self, theta_rows: np.ndarray, steps: list[float]) -> list[np.ndarray]:
        """Forces of each parameter row on each test: a list (per test) of (rows, samples)."""
        params = np.array([self.model(theta).to_array() for theta in theta_rows])
        models = [self.model(theta) for theta in theta_rows]
        out = []
        for test, step in zip(self.tests, steps):
            states = np.array([m.initial_state(test.displacement[0], test.command[0]) for m in models])
            states = states.reshape(len(models), -1).astype(np.float64)
            forces = np.empty((len(models), test.time.size))
            _kernels.run_batch(self.start.kind, params, np.ascontiguousarray(states), test.time, test.displacement,
                               test.velocity, test.command, np.full(len(models), step), forces)
            out.append(forces)
        self.evaluations += len(models)
        return out

    def _steps(self, theta) -> list[float]:
        model = self.model(theta)
        steps = []
        for test in self.tests:
            u_max = float(np.max(test.command))
            h = stable_step(model, float(np.max(np.abs(test.velocity))), float(np.ptp(test.displacement)), u_max)
            steps.append(min(h, float(np.max(np.diff(test.time)))))
        return steps

    def _residual(self, forces_per_test: list[np.ndarray], row: int) -> np.ndarray:
        parts = []
        for test, forces in zip(self.tests, forces_per_test):
            error = forces[row] - test.force
            if not np.all(np.isfinite(error)):
                error = np.full(test.force.size, 1e3 * np.std(test.force))
            parts.append(error / (np.std(test.force) * np.sqrt(test.force.size)))
        return np.concatenate(parts)

    def residuals(self, theta) -> np.ndarray:
        steps = self._steps(theta)
        residual = self._residual(self._runs(np.asarray(theta)[None, :], steps), 0)
        self._cache = (np.asarray(theta).tobytes(), residual, steps)
        if self.progress is not None:
            self.progress(self.evaluations, float(residual @ residual))
        return residual

    def jacobian(self, theta) -> np.ndarray:
        theta = np.asarray(theta, float)
        if self._cache is None or self._cache[0] != theta.tobytes():
            self.residuals(theta)
        _, base, steps = self._cache
        delta = 1e-6 * np.maximum(np.abs(theta), 1e-3)
        upper = self.limits[1]
        delta = np.where(theta + delta > upper, -delta, delta)  # stay inside the bounds
        rows = theta[None, :] + np.diag(delta)
        forces = self._runs(rows, steps)
        columns = [(self._residual(forces, k) - base) / delta[k] for k in range(theta.size)]
        if not np.all(np.isfinite(columns)):
            raise IdentificationError("the model diverged while differencing; tighten the bounds", field="bounds")
        return np.column_stack(columns)
