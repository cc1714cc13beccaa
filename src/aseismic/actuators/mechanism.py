"""Structures with an actuator's force as an input: ``M q̈ + C q̇ + K q = b f − M 1 ẍg``.

``q`` are displacements relative to the ground (every coordinate moves along the ground motion),
named by ``coordinates`` ("x1", "xp", …); ``f`` is the actuator's force, acting along ``b``, so
that ``f · (b'q̇)`` is the power it delivers. Outputs of the named ``StateSpace``: each coordinate,
its velocity ("x1" → "v1") and absolute acceleration ("x1" → "a1"), plus extra outputs defined
as combinations of displacements and velocities (a stroke, a tendon force).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import control as ct
import numpy as np

from aseismic._validate import finite_array
from aseismic.errors import InputError
from aseismic.signals import FORCE
from aseismic.signals import GROUND_ACCELERATION as GROUND_INPUT


def _derived(coordinate: str, letter: str) -> str:
    return letter + coordinate[1:]


@dataclass(frozen=True)
class Mechanism:
    """A linear mechanical system pushed by one actuator.

    ``outputs`` maps extra output names to (displacement coefficients, velocity coefficients) over
    ``coordinates``; ``stroke`` and ``stroke_rate`` name the outputs the actuator's own
    displacement and velocity are (its feedback signals and its natural velocity feedback).

    Parameters
    ----------
    name : str
        The mechanism's (and its system's) name.
    coordinates : tuple of str
        The displacement coordinates q, named ``x…`` (``"x1"``, ``"xp"``).
    mass : array_like of float, shape (n, n)
        M (kg), positive definite.
    damping : array_like of float, shape (n, n)
        C (N·s/m).
    stiffness : array_like of float, shape (n, n)
        K (N/m).
    force : array_like of float, shape (n,)
        b, the direction the actuator's force acts along.
    stroke : str
        The output that is the actuator's displacement (m).
    stroke_rate : str
        The output that is the actuator's velocity (m/s).
    outputs : mapping of str to tuple, optional
        Extra output name → (displacement coefficients, velocity coefficients), each of length n.

    Raises
    ------
    InputError
        On the field that is not of the coordinates' size or not finite; on ``coordinates`` for
        names not like ``x1``; on ``mass`` when not positive definite; on ``stroke`` or
        ``stroke_rate`` when not an output.

    Examples
    --------
    >>> mechanism = Mechanism("spring", ("x1",), [[1.0]], [[0.4]], [[100.0]], [1.0], stroke="x1", stroke_rate="v1")
    >>> mechanism.output_names(), mechanism.natural_frequencies_hz().round(4).tolist()
    (['x1', 'v1', 'a1'], [1.5915])
    """

    name: str
    coordinates: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    force: np.ndarray
    stroke: str
    stroke_rate: str
    outputs: Mapping[str, tuple] = field(default_factory=dict)

    def __post_init__(self):
        n = len(self.coordinates)
        if n == 0 or any(not str(c).startswith("x") or len(str(c)) < 2 for c in self.coordinates):
            raise InputError(f"need names like 'x1' or 'xp', got {self.coordinates}", field="coordinates")
        for name in ("mass", "damping", "stiffness"):
            matrix = finite_array(getattr(self, name), name, ndim=2)
            if matrix.shape != (n, n):
                raise InputError(f"must be {n}x{n}, got {matrix.shape}", field=name)
            object.__setattr__(self, name, matrix)
        object.__setattr__(self, "force", self._vector(self.force, "force"))
        extras = {name: (self._vector(d, f"outputs.{name}"), self._vector(v, f"outputs.{name}"))
                  for name, (d, v) in dict(self.outputs).items()}
        object.__setattr__(self, "outputs", extras)
        if np.linalg.eigvalsh(self.mass).min() <= 0:
            raise InputError("must be positive definite", field="mass")
        names = self.output_names()
        for attribute in ("stroke", "stroke_rate"):
            if getattr(self, attribute) not in names:
                raise InputError(f"must name an output, one of {names}", field=attribute)

    def _vector(self, value, field_name: str) -> np.ndarray:
        vector = finite_array(value, field_name, ndim=1)
        if vector.shape != (len(self.coordinates),):
            raise InputError(f"needs {len(self.coordinates)} entries, got {vector.shape[0]}", field=field_name)
        return vector

    def output_names(self) -> list[str]:
        coordinates = list(self.coordinates)
        return (coordinates + [_derived(c, "v") for c in coordinates] + [_derived(c, "a") for c in coordinates]
                + list(self.outputs))

    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies with the actuator removed (f = 0), ascending (Hz)."""
        eigenvalues = np.linalg.eigvals(np.linalg.solve(self.mass, self.stiffness)).real
        return np.sort(np.sqrt(eigenvalues)) / (2 * np.pi)

    def state_space(self) -> ct.StateSpace:
        """Inputs ``xg_dd`` (m/s²) and ``f`` (N); states: the coordinates, then their velocities."""
        n = len(self.coordinates)
        minv = np.linalg.inv(self.mass)
        zero, eye = np.zeros((n, n)), np.eye(n)
        a = np.block([[zero, eye], [-minv @ self.stiffness, -minv @ self.damping]])
        b = np.column_stack([np.r_[np.zeros(n), -np.ones(n)], np.r_[np.zeros(n), minv @ self.force]])
        extra_c = [np.r_[d, v] for d, v in self.outputs.values()]
        c = np.vstack([np.hstack([eye, zero]), np.hstack([zero, eye]), a[n:], *extra_c])
        d = np.zeros((c.shape[0], 2))
        d[2 * n:3 * n, 1] = b[n:, 1]  # absolute accelerations: the ground term cancels, the force does not
        states = list(self.coordinates) + [_derived(q, "v") for q in self.coordinates]
        return ct.ss(a, b, c, d, inputs=[GROUND_INPUT, FORCE], outputs=self.output_names(), states=states,
                     name=self.name)
