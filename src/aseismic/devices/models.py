"""Parameter sets of the MR damper models (Bingham, Gamota–Filisko, Bouc–Wen, modified Bouc–Wen and
the generalized model with its command filter), and of the elastic–perfectly-plastic spring of a
bilinear yielding story.

Each model is a frozen dataclass in SI units (m, m/s, N, N·s/m, N/m, 1/m^n, V). Its fields are in
the order of the kernel's parameter vector (``to_array``), so ``_kernels.py`` and these classes
describe one layout. Values are checked when the object is made; a bad one raises
:class:`aseismic.errors.InputError` naming the field.

Sign and unit conventions: ``x`` is the piston displacement, the force is positive when it resists a
positive piston velocity. Bouc-Wen ``z`` has the unit of a length, so ``alpha`` is a stiffness (N/m)
and ``gamma``, ``beta`` are in 1/m^n (1/m² for n = 2). Generalized-model coefficients
``*_b`` are per volt of the filtered command ``u``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import ClassVar, Union

import numpy as np

from aseismic import _validate
from aseismic.devices import _kernels
from aseismic.errors import InputError, InputTypeError

__all__ = [
    "BinghamParameters",
    "GamotaFiliskoParameters",
    "BoucWenParameters",
    "ModifiedBoucWenParameters",
    "GeneralizedParameters",
    "BilinearParameters",
    "DamperModel",
    "MODEL_CLASSES",
]


def _at_least_one(value, field: str) -> float:
    """The Bouc-Wen exponent: finite and >= 1 (|z|^(n-1) must stay bounded at z = 0)."""
    number = _validate.finite_number(value, field)
    if number < 1.0:
        raise InputError(f"must be >= 1, got {number:g}", field=field)
    return number


def _check_hysteresis(gamma: float, beta: float) -> None:
    """Physics of eq. 7.6/7.8: gamma >= 0 makes the z-loop dissipative (unloading is steeper
    than loading), gamma + beta > 0 bounds z by z_max = (A / (gamma + beta))^(1/n)."""
    if gamma + beta <= 0.0:
        raise InputError(
            f"gamma + beta must be > 0 for a bounded hysteretic variable, got {gamma + beta:g}",
            field="beta",
        )


class _Parameters:
    """Behaviour shared by the parameter dataclasses (validation, vectors, dictionaries)."""

    kind: ClassVar[int]
    _rules: ClassVar[dict]

    def __post_init__(self) -> None:
        for item in dataclasses.fields(self):
            checked = self._rules[item.name](getattr(self, item.name), item.name)
            object.__setattr__(self, item.name, float(checked))
        self._check()

    def _check(self) -> None:
        """Checks that involve several fields; the single-field rules are in ``_rules``."""

    @property
    def n_states(self) -> int:
        """Number of internal states the kernel integrates for this model."""
        return int(_kernels._N_STATES[self.kind])

    def to_array(self) -> np.ndarray:
        """The parameter vector in the kernel's layout (float64, SI)."""
        return np.array([getattr(self, f.name) for f in dataclasses.fields(self)], dtype=np.float64)

    def to_dict(self) -> dict[str, float]:
        """The parameters in SI, keyed by field name."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, data):
        """Build from a mapping of field name to SI value; unknown or missing keys are errors."""
        if not isinstance(data, Mapping):
            raise InputTypeError(f"must be a dict of parameters, got {type(data).__name__}", field=cls.__name__)
        names = [f.name for f in dataclasses.fields(cls)]
        for key in data:
            if key not in names:
                raise InputError(f"unknown parameter of {cls.__name__}; expected {names}", field=str(key))
        for name in names:
            if name not in data:
                raise InputError(f"missing parameter of {cls.__name__}", field=name)
        return cls(**data)

    def initial_state(self, displacement: float = 0.0, voltage: float = 0.0) -> np.ndarray:
        """The internal state of the damper at rest (zeros by default).

        The default is the rest state with the piston at ``x = 0``. Models whose internal states are
        positions (Gamota-Filisko ``x1, x2``; modified/generalized ``y``) are at rest with them at the
        piston position, so pass ``displacement`` to start at rest elsewhere. The accumulator's
        preload (``f0``, ``k0 (x - x0)`` or ``k1 (x - x0)``) is a parameter, not a state, so it needs
        no state offset.
        """
        _validate.finite_number(displacement, "displacement")
        _validate.finite_number(voltage, "voltage")
        return np.zeros(self.n_states, dtype=np.float64)


_HYSTERESIS_RULES = {
    "gamma": _validate.non_negative,
    "beta": _validate.finite_number,
    "A": _validate.positive,
    "n": _at_least_one,
}


class _BoucWenFamily(_Parameters):
    """Models with the Bouc-Wen hysteretic variable z (fields gamma, beta, A, n)."""

    def _check(self) -> None:
        _check_hysteresis(self.gamma, self.beta)

    @property
    def z_max(self) -> float:
        """Bound of the hysteretic variable, (A / (gamma + beta))^(1/n), m."""
        return (self.A / (self.gamma + self.beta)) ** (1.0 / self.n)


@dataclasses.dataclass(frozen=True)
class BinghamParameters(_Parameters):
    """Bingham model, eq. 7.2: ``f = f_f sgn(v) + c0 v + f0``.

    Parameters
    ----------
    f_f : float
        The friction (yield) force (N), >= 0.
    c0 : float
        The viscous damping (N·s/m), >= 0.
    f0 : float
        The accumulator's force offset (N).

    Raises
    ------
    InputError
        On the field that is not finite or is negative.

    Examples
    --------
    >>> model = BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)
    >>> model.to_array().tolist(), model.n_states
    ([100.0, 50.0, 0.0], 0)
    """

    f_f: float
    c0: float
    f0: float

    kind: ClassVar[int] = _kernels.BINGHAM
    _rules: ClassVar[dict] = {
        "f_f": _validate.non_negative,
        "c0": _validate.non_negative,
        "f0": _validate.finite_number,
    }


@dataclasses.dataclass(frozen=True)
class GamotaFiliskoParameters(_Parameters):
    """Gamota-Filisko viscoelastic-plastic model, eqs. 7.3-7.4.

    A Bingham element (f_f, c0) from the frame to node x1, the standard solid (k1 parallel c1) from
    x1 to x2, and the spring k2 from x2 to the piston: ``f = k2 (x - x2) + f0``. States: x1, x2 (m).
    c0, c1 > 0 (N·s/m; the kernel divides by them), k1 >= 0, k2 > 0 (N/m), f_f >= 0, f0 (N).

    Parameters
    ----------
    f_f : float
        The Bingham element's friction force (N), >= 0.
    c0 : float
        The Bingham element's damping (N·s/m), positive.
    c1 : float
        The standard solid's damping (N·s/m), positive.
    k1 : float
        The standard solid's stiffness (N/m), >= 0.
    k2 : float
        The series spring's stiffness (N/m), positive.
    f0 : float
        The accumulator's force offset (N).

    Raises
    ------
    InputError
        On the field out of range (``beta`` when γ + β <= 0).

    Examples
    --------
    >>> model = GamotaFiliskoParameters(f_f=100.0, c0=50.0, c1=10.0, k1=1e3, k2=1e4, f0=0.0)
    >>> model.n_states, model.initial_state(0.01).tolist()
    (2, [0.01, 0.01])
    """

    f_f: float
    c0: float
    c1: float
    k1: float
    k2: float
    f0: float

    kind: ClassVar[int] = _kernels.GAMOTA_FILISKO
    _rules: ClassVar[dict] = {
        "f_f": _validate.non_negative,
        "c0": _validate.positive,
        "c1": _validate.positive,
        "k1": _validate.non_negative,
        "k2": _validate.positive,
        "f0": _validate.finite_number,
    }

    def initial_state(self, displacement: float = 0.0, voltage: float = 0.0) -> np.ndarray:
        """At rest every spring is relaxed: x1 = x2 = piston displacement (zeros by default)."""
        super().initial_state(displacement, voltage)
        return np.full(2, float(displacement))


@dataclasses.dataclass(frozen=True)
class BoucWenParameters(_BoucWenFamily):
    """Bouc-Wen model, eqs. 7.5-7.6: ``f = c0 v + k0 (x - x0) + alpha z``. State: z (m).

    c0 (N·s/m), k0 (N/m), alpha (N/m) >= 0; x0 (m); gamma >= 0 and gamma + beta > 0 (1/m^n);
    A > 0; n >= 1. The hysteretic variable follows ``z' = −γ |v| z |z|^(n−1) − β v |z|^n + A v``.

    Parameters
    ----------
    c0 : float
        The viscous damping (N·s/m), >= 0.
    k0 : float
        The accumulator's stiffness (N/m), >= 0.
    x0 : float
        The accumulator spring's initial deflection (m).
    alpha : float
        α, the hysteretic stiffness (N/m), >= 0.
    gamma : float
        γ (1/m^n), >= 0 (a dissipative z-loop).
    beta : float
        β (1/m^n), with γ + β > 0 (z bounded by ``z_max = (A / (γ + β))^(1/n)``).
    A : float
        A, positive (dimensionless).
    n : float
        The exponent n, >= 1.

    Raises
    ------
    InputError
        On the field out of range (``beta`` when γ + β <= 0).

    Examples
    --------
    >>> model = BoucWenParameters(c0=50.0, k0=0.0, x0=0.0, alpha=1e4, gamma=3e4, beta=3e4, A=1.0, n=2.0)
    >>> model.n_states, round(model.z_max, 6)  # z_max in m
    (1, 0.004082)
    """

    c0: float
    k0: float
    x0: float
    alpha: float
    gamma: float
    beta: float
    A: float
    n: float

    kind: ClassVar[int] = _kernels.BOUC_WEN
    _rules: ClassVar[dict] = {
        "c0": _validate.non_negative,
        "k0": _validate.non_negative,
        "x0": _validate.finite_number,
        "alpha": _validate.non_negative,
        **_HYSTERESIS_RULES,
    }


@dataclasses.dataclass(frozen=True)
class ModifiedBoucWenParameters(_BoucWenFamily):
    """Modified ("proposed") Bouc-Wen model, eqs. 7.7-7.11: ``f = c1 y' + k1 (x - x0)``.

    States: y (m), z (m). c0, k0, k1, alpha >= 0; c1 > 0 (N·s/m; the roll-off dashpot through which
    the force passes); x0 (m) the accumulator spring's initial deflection; gamma >= 0,
    gamma + beta > 0; A > 0; n >= 1.

    Parameters
    ----------
    c0 : float
        The viscous damping at large velocities (N·s/m), >= 0.
    k0 : float
        The stiffness at large velocities (N/m), >= 0.
    c1 : float
        The roll-off dashpot at low velocities (N·s/m), positive.
    k1 : float
        The accumulator's stiffness (N/m), >= 0.
    x0 : float
        The accumulator spring's initial deflection (m).
    alpha : float
        α, the hysteretic stiffness (N/m), >= 0.
    gamma : float
        γ (1/m^n), >= 0 (a dissipative z-loop).
    beta : float
        β (1/m^n), with γ + β > 0 (z bounded by ``z_max = (A / (γ + β))^(1/n)``).
    A : float
        A, positive (dimensionless).
    n : float
        The exponent n, >= 1.

    Raises
    ------
    InputError
        On the field out of range (``beta`` when γ + β <= 0).

    Examples
    --------
    >>> model = ModifiedBoucWenParameters(c0=20.0, k0=10.0, c1=300.0, k1=5.0, x0=0.0, alpha=1e4,
    ...                                   gamma=3e4, beta=3e4, A=120.0, n=2.0)
    >>> model.n_states, model.initial_state(0.002).tolist()
    (2, [0.002, 0.0])
    """

    c0: float
    k0: float
    c1: float
    k1: float
    x0: float
    alpha: float
    gamma: float
    beta: float
    A: float
    n: float

    kind: ClassVar[int] = _kernels.MODIFIED_BOUC_WEN
    _rules: ClassVar[dict] = {
        "c0": _validate.non_negative,
        "k0": _validate.non_negative,
        "c1": _validate.positive,
        "k1": _validate.non_negative,
        "x0": _validate.finite_number,
        "alpha": _validate.non_negative,
        **_HYSTERESIS_RULES,
    }

    def initial_state(self, displacement: float = 0.0, voltage: float = 0.0) -> np.ndarray:
        """At rest y equals the piston displacement (k0 relaxed) and z = 0 (zeros by default)."""
        super().initial_state(displacement, voltage)
        return np.array([float(displacement), 0.0])


@dataclasses.dataclass(frozen=True)
class GeneralizedParameters(_BoucWenFamily):
    """Generalized model, eqs. 7.9-7.11 with 7.17 (alpha, c0, c1 linear in u) and 7.18.

    States: y (m), z (m), u (V, the first-order filtered command, rate eta in 1/s). Coefficients
    ``*_a`` are at 0 V and ``*_b`` per volt; all damping, stiffness and alpha coefficients >= 0,
    c1a > 0; x0 (m); gamma >= 0, gamma + beta > 0 (1/m^n); A > 0; n >= 1; eta > 0.

    Parameters
    ----------
    c0a, c0b : float
        c0 at 0 V (N·s/m) and per volt (N·s/(m·V)), >= 0.
    k0 : float
        The stiffness at large velocities (N/m), >= 0.
    c1a, c1b : float
        c1 at 0 V (N·s/m, positive) and per volt (N·s/(m·V), >= 0).
    k1 : float
        The accumulator's stiffness (N/m), >= 0.
    x0 : float
        The accumulator spring's initial deflection (m).
    alpha_a, alpha_b : float
        α at 0 V (N/m) and per volt (N/(m·V)), >= 0.
    gamma : float
        γ (1/m^n), >= 0 (a dissipative z-loop).
    beta : float
        β (1/m^n), with γ + β > 0 (z bounded by ``z_max = (A / (γ + β))^(1/n)``).
    A : float
        A, positive (dimensionless).
    n : float
        The exponent n, >= 1.
    eta : float
        η, the command filter's rate (1/s), positive: ``u' = −η (u − v)``.

    Raises
    ------
    InputError
        On the field out of range (``beta`` when γ + β <= 0).

    Examples
    --------
    >>> model = GeneralizedParameters(c0a=20.0, c0b=3.0, k0=10.0, c1a=300.0, c1b=3000.0, k1=5.0, x0=0.0,
    ...                               alpha_a=1e4, alpha_b=1e4, gamma=3e4, beta=3e4, A=120.0, n=2.0, eta=60.0)
    >>> model.at_voltage(1.0), model.n_states
    ((20000.0, 23.0, 3300.0), 3)
    """

    c0a: float
    c0b: float
    k0: float
    c1a: float
    c1b: float
    k1: float
    x0: float
    alpha_a: float
    alpha_b: float
    gamma: float
    beta: float
    A: float
    n: float
    eta: float

    kind: ClassVar[int] = _kernels.GENERALIZED
    _rules: ClassVar[dict] = {
        "c0a": _validate.non_negative,
        "c0b": _validate.non_negative,
        "k0": _validate.non_negative,
        "c1a": _validate.positive,
        "c1b": _validate.non_negative,
        "k1": _validate.non_negative,
        "x0": _validate.finite_number,
        "alpha_a": _validate.non_negative,
        "alpha_b": _validate.non_negative,
        **_HYSTERESIS_RULES,
        "eta": _validate.positive,
    }


    def at_voltage(self, voltage: float) -> tuple[float, float, float]:
        """(alpha, c0, c1) of eq. 7.17 at filtered command ``voltage`` (V, >= 0)."""
        u = _validate.non_negative(voltage, "voltage")
        return self.alpha_a + self.alpha_b * u, self.c0a + self.c0b * u, self.c1a + self.c1b * u

    def with_offset_removed(self) -> "GeneralizedParameters":
        """A copy with x0 = 0: the accumulator's mean force removed (as the seed's chapter 8 does)."""
        return dataclasses.replace(self, x0=0.0)

    def initial_state(self, displacement: float = 0.0, voltage: float = 0.0) -> np.ndarray:
        """At rest: y = piston displacement, z = 0, and u = the command held so far (clipped at 0,
        the current driver makes no negative current). Zeros by default: a de-energized damper."""
        super().initial_state(displacement, voltage)
        return np.array([float(displacement), 0.0, max(float(voltage), 0.0)])


@dataclasses.dataclass(frozen=True)
class BilinearParameters(_Parameters):
    """An elastic–perfectly-plastic spring: ``f = α z`` with ``z`` the elastic part of the
    displacement ``x``, bounded by ``±z_max``::

        ż = ẋ   while |z| < z_max, or the motion takes |z| back (z ẋ < 0);   ż = 0 otherwise.

    Beside a linear spring ``a k`` this is the bilinear (kinematic hardening) story of
    :class:`aseismic.structures.BilinearStory`: ``α = (1 − a) k``, ``z_max`` the yield drift. The
    kernels advance ``z`` exactly for a displacement linear over a step (``z + Δx`` clipped at
    ``±z_max``): there is no stiff state and one sub-step per plant step.

    Parameters
    ----------
    alpha : float
        The spring's stiffness (N/m), > 0.
    z_max : float
        The displacement at which it yields (m), > 0; ``α z_max`` is its yield force.

    Raises
    ------
    InputError
        On the field that is not finite and positive.

    Examples
    --------
    >>> spring = BilinearParameters(alpha=2.0e6, z_max=0.01)
    >>> spring.to_array().tolist(), spring.n_states, spring.yield_force
    ([2000000.0, 0.01], 1, 20000.0)
    """

    alpha: float
    z_max: float

    kind: ClassVar[int] = _kernels.BILINEAR
    _rules: ClassVar[dict] = {"alpha": _validate.positive, "z_max": _validate.positive}

    @property
    def yield_force(self) -> float:
        """``α z_max`` (N)."""
        return self.alpha * self.z_max


DamperModel = Union[
    BinghamParameters,
    GamotaFiliskoParameters,
    BoucWenParameters,
    ModifiedBoucWenParameters,
    GeneralizedParameters,
    BilinearParameters,
]
"""Any of the device parameter sets (the MR damper models and the elastic–plastic spring)."""

MODEL_CLASSES: tuple[type, ...] = (
    BinghamParameters,
    GamotaFiliskoParameters,
    BoucWenParameters,
    ModifiedBoucWenParameters,
    GeneralizedParameters,
    BilinearParameters,
)
"""The parameter classes, indexed by their kernel id (``kind``)."""
