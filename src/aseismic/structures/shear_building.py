"""Shear buildings from mass, damping and stiffness matrices, as named state-space systems."""

from __future__ import annotations

from dataclasses import dataclass, field

import control as ct
import numpy as np

from aseismic._validate import DEFAULT_MAX_STATES, MAX_STATES_VARIABLE, environment_limit, finite_array, integer_in
from aseismic.errors import InputError
from aseismic.linear_systems import modal_properties
from aseismic.signals import GROUND_ACCELERATION as GROUND_INPUT
from aseismic.signals import floor_names


def _square_matrix(value, field_name: str) -> np.ndarray:
    matrix = finite_array(value, field_name)
    if matrix.ndim == 1:  # a list of floor values: a diagonal matrix
        matrix = np.diag(matrix)
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise InputError(f"must be a square matrix, got shape {matrix.shape}", field=field_name)
    if not np.allclose(matrix, matrix.T, rtol=1e-10, atol=1e-12 * np.abs(matrix).max()):
        raise InputError("must be symmetric", field=field_name)
    return matrix


def _check_definite(matrix: np.ndarray, field_name: str, semi: bool) -> None:
    smallest = np.linalg.eigvalsh(matrix).min()
    tolerance = 1e-12 * np.abs(matrix).max()
    if (semi and smallest < -tolerance) or (not semi and smallest <= tolerance):
        kind = "positive semi-definite" if semi else "positive definite"
        raise InputError(f"must be {kind}; smallest eigenvalue is {smallest:.4g}", field=field_name)


def story_stiffness(stories) -> np.ndarray:
    """The tridiagonal matrix of story elements (stiffnesses, or dampers) between floors, listed
    from the ground up: story ``i`` joins floor ``i - 1`` (the ground for the first) to floor ``i``.

    ``K[i, i] = k_i + k_(i+1)`` (``k_(n+1) = 0``), ``K[i, i+1] = K[i+1, i] = -k_(i+1)``.

    Parameters
    ----------
    stories : array_like of float, shape (n,)
        The story stiffnesses (N/m), or story damping coefficients (N·s/m), from the ground up.

    Returns
    -------
    numpy.ndarray, shape (n, n)
        The symmetric stiffness (or damping) matrix, in the unit of ``stories``.

    Raises
    ------
    InputError
        On ``stories`` when it is not a finite one-dimensional array.

    Examples
    --------
    >>> story_stiffness([3.0, 2.0, 1.0]).tolist()
    [[5.0, -2.0, 0.0], [-2.0, 3.0, -1.0], [0.0, -1.0, 1.0]]
    """
    values = finite_array(stories, "stories", ndim=1)
    k = np.append(values, 0.0)
    n = values.size
    return np.diag(k[:n] + k[1:]) - np.diag(k[1:n], 1) - np.diag(k[1:n], -1)


@dataclass(frozen=True)
class ShearBuilding:
    """An n-story shear building, ``M ẍ + C ẋ + K x = G f − M L ẍg`` (eq. 8.5).

    ``x`` are floor displacements relative to the ground and ``L`` a column of ones. A device under
    floor ``i`` (1-based) sits between floor i−1 (the ground for i = 1) and floor i: its force ``f``
    pushes floor i by −f and floor i−1 by +f, so a positive damper force resists a positive
    interstory velocity (:meth:`device_location` is its column ``G``). :meth:`state_space` gives
    the building as a named ``control.StateSpace``.

    Parameters
    ----------
    mass : array_like of float, shape (n, n) or (n,)
        The mass matrix M (kg), symmetric positive definite; a list of floor masses is the diagonal.
    damping : array_like of float, shape (n, n) or (n,)
        The damping matrix C (N·s/m), symmetric positive semi-definite.
    stiffness : array_like of float, shape (n, n) or (n,)
        The stiffness matrix K (N/m), symmetric positive definite (:func:`story_stiffness` builds
        it from story stiffnesses).
    name : str, optional
        The name of the building and of its state-space system.

    Raises
    ------
    InputError
        On ``mass``, ``damping`` or ``stiffness`` when it is not finite, square, symmetric and of
        the size of ``mass``, or not (semi-)definite; on ``mass`` when ``2 n`` states exceed the
        limit of ``ASEISMIC_MAX_STATES``.

    Examples
    --------
    >>> b = ShearBuilding(mass=[98.3] * 3, damping=[[175, -50, 0], [-50, 100, -50], [0, -50, 50]],
    ...                   stiffness=1e5 * np.array([[12, -6.84, 0], [-6.84, 13.7, -6.84], [0, -6.84, 6.84]]))
    >>> [round(float(f), 2) for f in b.natural_frequencies_hz()]
    [5.46, 15.81, 23.64]
    """

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    name: str = "shear-building"
    n: int = field(init=False)

    def __post_init__(self):
        mass = _square_matrix(self.mass, "mass")
        floors, limit = mass.shape[0], environment_limit(MAX_STATES_VARIABLE, DEFAULT_MAX_STATES)
        if 2 * floors > limit:  # before the eigenvalue checks, which take minutes for thousands of floors
            raise InputError(f"has {floors} floors ({2 * floors} states), above the limit of {limit:.0f} states; "
                             f"raise it with {MAX_STATES_VARIABLE}", field="mass")
        damping = _square_matrix(self.damping, "damping")
        stiffness = _square_matrix(self.stiffness, "stiffness")
        n = mass.shape[0]
        for matrix, name in ((damping, "damping"), (stiffness, "stiffness")):
            if matrix.shape != (n, n):
                raise InputError(f"must be {n}x{n} like mass, got {matrix.shape}", field=name)
        _check_definite(mass, "mass", semi=False)
        _check_definite(stiffness, "stiffness", semi=False)
        _check_definite(damping, "damping", semi=True)
        for attribute, value in (("mass", mass), ("damping", damping), ("stiffness", stiffness), ("n", n)):
            object.__setattr__(self, attribute, value)

    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies (Hz), ascending."""
        eigenvalues = np.linalg.eigvals(np.linalg.solve(self.mass, self.stiffness))
        return np.sort(np.sqrt(eigenvalues.real)) / (2 * np.pi)

    def damping_ratios(self) -> np.ndarray:
        """Modal damping ratios of the state matrix, ordered like the frequencies
        (:func:`aseismic.linear_systems.modal_properties`)."""
        return modal_properties(np.linalg.eigvals(self._state_matrix())).damping_ratio

    def device_location(self, floor: int) -> np.ndarray:
        """The column G of eq. 8.5 for a device under ``floor`` (1-based)."""
        floor = integer_in(floor, 1, self.n, "floor")
        location = np.zeros(self.n)
        location[floor - 1] = -1.0
        if floor > 1:
            location[floor - 2] = 1.0
        return location

    def linear_structure(self):
        """The building as a :class:`~aseismic.structures.LinearStructure` on its floor DOFs.

        Returns
        -------
        LinearStructure
            DOFs named ``"1" … "n"`` (outputs ``x_1``, ``v_1``, ``a_1``, …), drifts ``d1 … dn``
            (story ``i`` between floors ``i`` and ``i − 1``, the ground for ``i = 1``), every floor
            moved by the ground (``r = 1``); the same dynamics as :meth:`state_space`.

        Examples
        --------
        >>> b = ShearBuilding(mass=[100.0, 100.0], damping=np.zeros((2, 2)), stiffness=story_stiffness([2e5, 1e5]))
        >>> s = b.linear_structure()
        >>> bool(np.allclose(s.natural_frequencies_hz(), b.natural_frequencies_hz()))
        True
        """
        from aseismic.structures.linear import LinearStructure

        drifts = {f"d{i}": (i - 1, i - 2 if i > 1 else None) for i in range(1, self.n + 1)}
        dofs = {str(i): i - 1 for i in range(1, self.n + 1)}
        return LinearStructure(self.mass, self.stiffness, self.damping, dofs=dofs, drifts=drifts, name=self.name)

    def _state_matrix(self) -> np.ndarray:
        minv = np.linalg.inv(self.mass)
        zero, eye = np.zeros((self.n, self.n)), np.eye(self.n)
        return np.block([[zero, eye], [-minv @ self.stiffness, -minv @ self.damping]])

    def state_space(self, device_floors: dict[str, int] | None = None) -> ct.StateSpace:
        """The building as a named ``StateSpace``.

        Inputs: ``xg_dd`` (ground acceleration, m/s²) and one force input per entry of
        ``device_floors`` (name → floor the device sits under), e.g. ``{"f": 1}``.
        Outputs: relative displacements ``x1..xn`` (m), relative velocities ``v1..vn`` (m/s),
        interstory drifts ``d1..dn`` (m) and their rates ``d1_dot..dn_dot`` (m/s), and absolute
        accelerations ``a1..an`` (m/s²). States: ``x1..xn``, ``v1..vn``.
        """
        device_floors = dict(device_floors or {})
        n, minv = self.n, np.linalg.inv(self.mass)
        a = self._state_matrix()
        ground = np.concatenate([np.zeros(n), -np.ones(n)])
        forces = [np.concatenate([np.zeros(n), minv @ self.device_location(floor)]) for floor in device_floors.values()]
        b = np.column_stack([ground, *forces])

        drift = np.eye(n) - np.eye(n, k=-1)
        zero, eye = np.zeros((n, n)), np.eye(n)
        c = np.vstack([
            np.hstack([eye, zero]),
            np.hstack([zero, eye]),
            np.hstack([drift, zero]),
            np.hstack([zero, drift]),
            a[n:],  # absolute acceleration: the ground term cancels (L = 1)
        ])
        d = np.zeros((c.shape[0], b.shape[1]))
        d[4 * n :, 1:] = b[n:, 1:]
        outputs = (floor_names("x", n) + floor_names("v", n) + floor_names("d", n)
                   + [f"d{i}_dot" for i in range(1, n + 1)] + floor_names("a", n))
        return ct.ss(a, b, c, d, inputs=[GROUND_INPUT, *device_floors], outputs=outputs,
                     states=floor_names("x", n) + floor_names("v", n), name=self.name)
