"""Linear structures from any model's matrices: an FE frame's M, C, K with a map of its DOFs.

The equation of motion, in the model's own DOFs ``u`` (n of them, relative to the ground)::

    M ü + C u̇ + K u = −M Σ_g r_g ẍ_g + Σ_k G_k f_k

``r_g`` is the influence vector of ground direction ``g`` (1 on the DOFs the ground moves rigidly
in that direction), ``f_k`` a device force acting between two DOFs (or a DOF and the ground).
DOFs without mass (the rotations of a frame) are condensed statically; the structure then moves in
coordinates ``q`` with ``u = T q`` (``T`` the *recovery* matrix), and every output is recovered
through ``T``. A modal reduction is the same with ``T`` the retained mode shapes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic._validate import (
    DEFAULT_MAX_STATES,
    MAX_STATES_VARIABLE,
    environment_limit,
    finite_array,
    integer_in,
    non_negative,
    positive,
)
from aseismic.errors import InputError
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["LinearStructure", "RayleighDamping", "ground_influence"]

Between = tuple[int | None, int | None]
"""A pair of 0-based DOFs ``(upper, lower)``; ``None`` is the ground."""


def ground_influence(n_dofs: int, dofs: Sequence[int]) -> np.ndarray:
    """The influence vector of a ground direction that moves ``dofs`` rigidly.

    Parameters
    ----------
    n_dofs : int
        Number of DOFs of the model.
    dofs : sequence of int
        The 0-based DOFs the ground moves (influence 1); every other DOF has 0.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_dofs,)``, dimensionless.

    Raises
    ------
    InputError
        A DOF outside ``0 .. n_dofs - 1`` (field ``ground_dofs``).

    Examples
    --------
    >>> ground_influence(4, [0, 2]).tolist()
    [1.0, 0.0, 1.0, 0.0]
    """
    vector = np.zeros(n_dofs)
    for position, dof in enumerate(dofs):
        vector[integer_in(dof, 0, n_dofs - 1, f"ground_dofs[{position}]")] = 1.0
    return vector


def _symmetric(value, field: str, n: int | None = None) -> np.ndarray:
    matrix = finite_array(value, field)
    if matrix.ndim == 1:  # one value per DOF: a diagonal matrix
        matrix = np.diag(matrix)
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1] or (n is not None and matrix.shape[0] != n):
        expected = f"{n}x{n}" if n is not None else "square"
        raise InputError(f"must be {expected}, got shape {matrix.shape}", field=field)
    scale = np.abs(matrix).max()
    if not np.allclose(matrix, matrix.T, rtol=1e-10, atol=1e-12 * scale):
        raise InputError("must be symmetric", field=field)
    return 0.5 * (matrix + matrix.T)


def _definite(matrix: np.ndarray, field: str, semi: bool) -> None:
    smallest = np.linalg.eigvalsh(matrix).min()
    tolerance = 1e-10 * np.abs(matrix).max()
    if (semi and smallest < -tolerance) or (not semi and smallest <= tolerance):
        kind = "positive semi-definite" if semi else "positive definite"
        raise InputError(f"must be {kind} (after condensing the massless DOFs); smallest eigenvalue "
                         f"{smallest:.4g}", field=field)


def _massless(mass: np.ndarray) -> np.ndarray:
    """The DOFs whose row and column of ``mass`` are zero."""
    return np.flatnonzero(~(mass.any(axis=0) | mass.any(axis=1)))


def _condensation(mass: np.ndarray, stiffness: np.ndarray) -> np.ndarray:
    """The recovery matrix ``T`` (n × n_massive) of the static condensation of the massless DOFs:
    ``u_0 = −K_00⁻¹ K_0m u_m``."""
    massless = _massless(mass)
    massive = np.setdiff1d(np.arange(mass.shape[0]), massless)
    recovery = np.zeros((mass.shape[0], massive.size))
    recovery[massive, np.arange(massive.size)] = 1.0
    if massless.size:
        k00 = stiffness[np.ix_(massless, massless)]
        try:
            recovery[massless] = -np.linalg.solve(k00, stiffness[np.ix_(massless, massive)])
        except np.linalg.LinAlgError:
            raise InputError("the stiffness of the massless DOFs is singular: they cannot be condensed",
                             field="stiffness") from None
    return recovery


def _block(rows, direct, names, n_states: int, n_inputs: int):
    """Output rows ``C``, ``D`` and names, as arrays even when empty."""
    return (np.array(rows).reshape(len(rows), n_states), np.array(direct).reshape(len(rows), n_inputs), names)


def _rounded_off(row: np.ndarray, n_ground: int) -> np.ndarray:
    """``row`` with the round-off of ``M⁻¹ (M r)`` in its ``n_ground`` ground columns set to zero:
    where the ground moves a DOF rigidly, its absolute acceleration has no direct term from the
    ground (the relative acceleration's ``−r ẍg`` cancels ``+r ẍg``), and an H2 design needs that
    exact zero. The ground columns are dimensionless, so 1e-12 is round-off at any scale."""
    cleaned = row.copy()
    ground = cleaned[:n_ground]
    ground[np.abs(ground) < 1e-12] = 0.0
    return cleaned


@dataclass(frozen=True)
class RayleighDamping:
    """Rayleigh damping ``C = α M + β K`` with ratio ``ratio`` at two modes.

    Parameters
    ----------
    modes : tuple of int
        The two 1-based mode numbers (ascending frequency) that get ``ratio`` exactly.
    ratio : float
        Damping ratio at those modes (dimensionless, e.g. 0.02).

    Examples
    --------
    >>> RayleighDamping((1, 3), 0.02).ratio
    0.02
    """

    modes: tuple[int, int]
    ratio: float


class LinearStructure:
    """A linear structure from its mass, damping and stiffness matrices and a map of its DOFs.

    ``M ü + C u̇ + K u = −M Σ_g r_g ẍ_g + Σ_k G_k f_k`` in the model's DOFs ``u`` (m or rad,
    relative to the ground). DOFs whose row and column of ``M`` are zero are condensed statically
    (``u_0 = −K_00⁻¹ K_0m u_m``; a damping matrix given on them is condensed the same way, which
    neglects their damping forces' dynamics).

    Parameters
    ----------
    mass, stiffness : array_like
        ``M`` (kg) and ``K`` (N/m), n × n, symmetric (a list of n values is a diagonal matrix).
        ``M`` may have zero rows/columns (massless DOFs); ``K`` must be positive definite after
        condensation.
    damping : array_like, optional
        ``C`` (N·s/m), n × n, symmetric positive semi-definite. Give exactly one of ``damping``,
        ``rayleigh`` and ``modal_damping`` (none: no damping).
    rayleigh : RayleighDamping or (modes, ratio), optional
        Rayleigh damping fixed at two modes of the condensed model.
    modal_damping : float or array_like, optional
        Modal damping ratio, one for every mode or one per mode (ascending frequency):
        ``C = M Φ diag(2 ζ_i ω_i) Φᵀ M`` with ``Φᵀ M Φ = I``.
    ground_influence : array_like or mapping, optional
        Influence vector ``r`` (length n) of the ground acceleration ``xg_dd``, or a mapping of
        ground input names to influence vectors (several directions). Default: every DOF moved
        rigidly (``r = 1``), right for a shear model, not for a frame with rotations.
    dofs : mapping of str to int, optional
        Named DOFs (0-based rows of ``M``): each gives outputs ``x_NAME`` (m), ``v_NAME`` (m/s) and
        ``a_NAME`` (absolute acceleration, m/s²: relative plus ``Σ_g r_g[dof] ẍ_g``).
    drifts : mapping of str to (int or None, int or None), optional
        Named drifts ``u_upper − u_lower`` between two DOFs (``None``: the ground): outputs
        ``NAME`` (m) and ``NAME_dot`` (m/s).
    name : str
        The system's name.

    Attributes
    ----------
    mass, stiffness, damping : numpy.ndarray
        ``M``, ``K``, ``C`` on the coordinates ``q`` (condensed, or modal after :meth:`reduced`).
    recovery : numpy.ndarray
        ``T``, ``u = T q`` (n_dofs × n_coordinates).
    massless : frozenset of int
        The condensed DOFs.
    ground : dict of str to numpy.ndarray
        Each ground input's influence vector ``r`` over the DOFs.
    participation : dict of str to numpy.ndarray
        Each ground input's ``Tᵀ M r`` (kg): its load on the coordinates is ``−Tᵀ M r ẍg``.
    ground_mass : dict of str to float
        Each ground input's ``rᵀ M r`` (kg): the mass it moves, the base shear's direct term.

    Raises
    ------
    InputError
        A matrix of the wrong shape, not symmetric or not definite, two damping options, a DOF out
        of range, an influence vector of the wrong length; named by its argument.

    Examples
    --------
    A two-DOF cantilever whose second DOF (a rotation) has no mass:

    >>> s = LinearStructure(mass=[[2.0, 0.0], [0.0, 0.0]], stiffness=[[12.0, -6.0], [-6.0, 4.0]],
    ...                     ground_influence=[1.0, 0.0], dofs={"tip": 0})
    >>> s.n_coordinates, round(float(s.natural_frequencies_hz()[0]), 4)  # k = 12 - 36/4 = 3 N/m
    (1, 0.1949)
    """

    def __init__(self, mass, stiffness, damping=None, *, rayleigh=None, modal_damping=None,
                 ground_influence=None, dofs: Mapping[str, int] | None = None,
                 drifts: Mapping[str, Between] | None = None, name: str = "linear-structure"):
        with single_threaded_blas():  # a few hundred DOFs: OpenBLAS's threads only slow the solves
            self._build(mass, stiffness, damping, rayleigh, modal_damping, ground_influence, dofs, drifts, name)

    def _build(self, mass, stiffness, damping, rayleigh, modal_damping, ground_influence, dofs, drifts, name):
        full_mass = _symmetric(mass, "mass")
        n = full_mass.shape[0]
        limit = environment_limit(MAX_STATES_VARIABLE, DEFAULT_MAX_STATES)
        if 2 * n > limit:
            raise InputError(f"has {n} DOFs ({2 * n} states), above the limit of {limit:.0f} states; raise it "
                             f"with {MAX_STATES_VARIABLE}", field="mass")
        full_stiffness = _symmetric(stiffness, "stiffness", n)
        _definite(full_mass, "mass", semi=True)
        recovery = _condensation(full_mass, full_stiffness)
        self.name = name
        self.n_dofs = n
        self.recovery = recovery
        self.massless = frozenset(_massless(full_mass).tolist())
        self.mass = recovery.T @ full_mass @ recovery
        self.stiffness = recovery.T @ full_stiffness @ recovery
        _definite(self.mass, "mass", semi=False)
        _definite(self.stiffness, "stiffness", semi=False)
        self.damping = self._damping(damping, rayleigh, modal_damping)
        self.ground = self._ground(ground_influence)
        # the ground's load on the coordinates is −Tᵀ M r ẍg; the base shear's direct term rᵀ M r ẍg
        self.participation = {key: recovery.T @ full_mass @ r for key, r in self.ground.items()}
        self.ground_mass = {key: float(r @ full_mass @ r) for key, r in self.ground.items()}
        self.dofs = {str(key): integer_in(dof, 0, n - 1, f"dofs.{key}") for key, dof in (dofs or {}).items()}
        self.drifts = {str(key): self._between(pair, f"drifts.{key}") for key, pair in (drifts or {}).items()}
        self.viscous_dampers: dict[str, tuple[Between, float]] = {}

    @property
    def n_coordinates(self) -> int:
        """Number of coordinates ``q`` after condensation (or reduction)."""
        return self.mass.shape[0]

    def _between(self, pair, field: str) -> Between:
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise InputError(f"must be a pair [upper, lower] of DOFs (None: the ground), got {pair!r}", field=field)
        return tuple(None if dof is None else integer_in(dof, 0, self.n_dofs - 1, field) for dof in pair)

    def _damping(self, damping, rayleigh, modal_damping) -> np.ndarray:
        given = [name for name, value in (("damping", damping), ("rayleigh", rayleigh),
                                          ("modal_damping", modal_damping)) if value is not None]
        if len(given) > 1:
            raise InputError(f"give one damping option, got {given}", field=given[1])
        if damping is not None:
            matrix = self.recovery.T @ _symmetric(damping, "damping", self.n_dofs) @ self.recovery
            _definite(matrix, "damping", semi=True)
            return matrix
        if rayleigh is not None:
            return self._rayleigh(rayleigh if isinstance(rayleigh, RayleighDamping) else RayleighDamping(*rayleigh))
        if modal_damping is not None:
            return self._modal(modal_damping)
        return np.zeros_like(self.mass)

    def _rayleigh(self, rayleigh: RayleighDamping) -> np.ndarray:
        first, second = (integer_in(mode, 1, self.n_coordinates, "rayleigh.modes") for mode in rayleigh.modes)
        ratio = finite_array(rayleigh.ratio, "rayleigh.ratio", ndim=0).item()
        omega = 2 * np.pi * self.natural_frequencies_hz()
        w1, w2 = omega[first - 1], omega[second - 1]
        if w1 == w2:
            raise InputError("must name two modes of distinct frequencies", field="rayleigh.modes")
        alpha, beta = 2 * ratio * w1 * w2 / (w1 + w2), 2 * ratio / (w1 + w2)
        return alpha * self.mass + beta * self.stiffness

    def _modal(self, ratios) -> np.ndarray:
        omega, shapes = self._modes()
        zeta = np.broadcast_to(finite_array(ratios, "modal_damping"), omega.shape) if np.ndim(ratios) == 0 \
            else finite_array(ratios, "modal_damping", ndim=1)
        if zeta.shape != omega.shape:
            raise InputError(f"must give one ratio or one per mode ({omega.size}), got {zeta.size}",
                             field="modal_damping")
        flux = self.mass @ shapes
        return flux @ np.diag(2 * zeta * omega) @ flux.T

    def _ground(self, influence) -> dict[str, np.ndarray]:
        if influence is None:
            influence = {GROUND_ACCELERATION: np.ones(self.n_dofs)}
        elif not isinstance(influence, Mapping):
            influence = {GROUND_ACCELERATION: influence}
        ground = {}
        for key, vector in influence.items():
            r = finite_array(vector, f"ground_influence.{key}" if len(influence) > 1 else "ground_influence", ndim=1)
            if r.size != self.n_dofs:
                raise InputError(f"must have one value per DOF ({self.n_dofs}), got {r.size}", field="ground_influence")
            ground[str(key)] = r
        return ground

    def _modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Circular frequencies (rad/s, ascending) and mass-normalized shapes of the coordinates."""
        factor = np.linalg.cholesky(self.mass)
        inverse = np.linalg.inv(factor)
        eigenvalues, vectors = np.linalg.eigh(inverse @ self.stiffness @ inverse.T)
        return np.sqrt(eigenvalues), inverse.T @ vectors

    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies.

        Returns
        -------
        numpy.ndarray
            ``√eig(K, M) / 2π`` (Hz), ascending, one per coordinate.

        Examples
        --------
        >>> LinearStructure(mass=[[1.0]], stiffness=[[(2 * np.pi) ** 2]]).natural_frequencies_hz().round(6).tolist()
        [1.0]
        """
        return self._modes()[0] / (2 * np.pi)

    def mode_shapes(self) -> np.ndarray:
        """Mass-normalized mode shapes in the model's DOFs.

        Returns
        -------
        numpy.ndarray
            ``T Φ``, n_dofs × n_coordinates, column ``i`` the shape of mode ``i`` (``Φᵀ M Φ = I``).

        Examples
        --------
        >>> LinearStructure(mass=[[4.0]], stiffness=[[1.0]]).mode_shapes().tolist()
        [[0.5]]
        """
        return self.recovery @ self._modes()[1]

    def force_location(self, between: Between, field: str = "between") -> np.ndarray:
        """The load vector ``Tᵀ G`` of a device between two DOFs, on the coordinates.

        A positive force pushes ``upper`` by −f and ``lower`` by +f, so a positive damper force
        resists a positive relative velocity ``u̇_upper − u̇_lower``.

        Parameters
        ----------
        between : (int or None, int or None)
            0-based DOFs ``(upper, lower)``; ``None`` is the ground. Both must carry mass.
        field : str
            The name of the argument in error messages.

        Returns
        -------
        numpy.ndarray
            Shape ``(n_coordinates,)``.

        Raises
        ------
        InputError
            A DOF out of range, both ends the ground, or an end on a massless (condensed) DOF.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0, 1.0], stiffness=[[2.0, -1.0], [-1.0, 1.0]])
        >>> s.force_location((1, 0)).tolist()
        [1.0, -1.0]
        """
        pair = self._between(between, field)
        if pair == (None, None):
            raise InputError("must name at least one DOF", field=field)
        for dof in pair:
            if dof in self.massless:
                raise InputError(f"DOF {dof} has no mass (it is condensed); attach devices to DOFs with mass",
                                 field=field)
        return -self.relative_rows(pair)  # G is −1 on upper, +1 on lower: minus the stroke's row

    def relative_rows(self, between: Between) -> np.ndarray:
        """The row ``c`` with ``u_upper − u_lower = c q`` (a drift or a device's stroke).

        Parameters
        ----------
        between : (int or None, int or None)
            0-based DOFs ``(upper, lower)``; ``None`` is the ground.

        Returns
        -------
        numpy.ndarray
            Shape ``(n_coordinates,)``.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0, 1.0], stiffness=[[2.0, -1.0], [-1.0, 1.0]])
        >>> s.relative_rows((1, 0)).tolist()
        [-1.0, 1.0]
        """
        upper, lower = self._between(between, "between")
        row = np.zeros(self.n_coordinates)
        if upper is not None:
            row += self.recovery[upper]
        if lower is not None:
            row -= self.recovery[lower]
        return row

    def state_space(self, devices: Mapping[str, Between] | None = None):
        """The structure as a named ``StateSpace``.

        States ``q``, ``q̇`` (the coordinates after condensation or reduction):
        ``q̈ = M⁻¹(−C q̇ − K q − Σ_g Tᵀ M r_g ẍ_g + Σ_k Tᵀ G_k f_k)``.

        Parameters
        ----------
        devices : mapping of str to (int or None, int or None), optional
            Force inputs by name, each acting between two DOFs (see :meth:`force_location`). Each
            device also gets outputs ``stroke_NAME`` (m) and ``stroke_NAME_dot`` (m/s), its
            deformation ``u_upper − u_lower`` and rate.

        Returns
        -------
        control.StateSpace
            Inputs: the ground accelerations (``xg_dd`` by default, m/s²), then the device forces
            (N). Outputs: ``x_NAME``, ``v_NAME``, ``a_NAME`` for each named DOF, ``NAME`` and
            ``NAME_dot`` for each named drift, the strokes of the devices and of the viscous
            dampers, the force ``f_NAME`` (N) of each viscous damper (:meth:`with_viscous_dampers`),
            then each ground acceleration as a ground accelerometer reads it, ``a_xg_dd`` (m/s²),
            and the base shear ``base_shear`` (N).

        Raises
        ------
        InputError
            A device name used twice or clashing with a ground input, a bad ``between``.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0], stiffness=[[4.0]], dofs={"top": 0})
        >>> sys = s.state_space({"f": (0, None)})
        >>> sys.input_labels, sys.output_labels
        (['xg_dd', 'f'], ['x_top', 'v_top', 'a_top', 'stroke_f', 'stroke_f_dot', 'a_xg_dd', 'base_shear'])
        >>> float(sys.dcgain()[0, 1])  # a static force f pushes the DOF by −f/k
        -0.25
        """
        import control as ct

        devices = dict(devices or {})
        clash = sorted(set(devices) & set(self.ground))
        if clash:
            raise InputError(f"device names {clash} are ground inputs", field="devices")
        n = self.n_coordinates
        minv = np.linalg.inv(self.mass)
        zero, eye = np.zeros((n, n)), np.eye(n)
        a = np.block([[zero, eye], [-minv @ self.stiffness, -minv @ self.damping]])
        loads = [-self.participation[key] for key in self.ground]
        loads += [self.force_location(pair, f"devices.{key}") for key, pair in devices.items()]
        b = np.vstack([np.zeros((n, len(loads))), minv @ np.column_stack(loads)])
        blocks = [self._dof_outputs(a, b), self._relative_outputs(devices, b.shape[1]),
                  self._damper_outputs(b.shape[1]), self._ground_outputs(a, b)]
        c = np.vstack([rows for rows, _, _ in blocks])
        d = np.vstack([direct for _, direct, _ in blocks])
        names = [name for _, _, block_names in blocks for name in block_names]
        states = [f"q{i}" for i in range(1, n + 1)] + [f"q{i}_dot" for i in range(1, n + 1)]
        return ct.ss(a, b, c, d, inputs=[*self.ground, *devices], outputs=names, states=states, name=self.name)

    def _dof_outputs(self, a, b):
        """``x_NAME``, ``v_NAME``, ``a_NAME`` (absolute: ``T q̈ + Σ_g r_g ẍ_g``) of the named DOFs."""
        n, rows, direct, names = self.n_coordinates, [], [], []
        for key, dof in self.dofs.items():
            shape = self.recovery[dof]
            ground = np.concatenate([[r[dof] for r in self.ground.values()], np.zeros(b.shape[1] - len(self.ground))])
            rows += [np.concatenate([shape, np.zeros(n)]), np.concatenate([np.zeros(n), shape]), shape @ a[n:]]
            direct += [np.zeros(b.shape[1]), np.zeros(b.shape[1]), _rounded_off(shape @ b[n:] + ground,
                                                                                len(self.ground))]
            names += [f"x_{key}", f"v_{key}", f"a_{key}"]
        return _block(rows, direct, names, 2 * n, b.shape[1])

    def _relative_outputs(self, devices, n_inputs):
        """The named drifts and the devices' strokes (``stroke_NAME``, viscous dampers' too), with
        their rates ``…_dot``."""
        n, rows, names = self.n_coordinates, [], []
        strokes = {**self.drifts, **{f"stroke_{key}": pair for key, pair in devices.items()},
                   **{f"stroke_{key}": pair for key, (pair, _) in self.viscous_dampers.items()}}
        for key, pair in strokes.items():
            row = self.relative_rows(pair)
            rows += [np.concatenate([row, np.zeros(n)]), np.concatenate([np.zeros(n), row])]
            names += [key, f"{key}_dot"]
        return _block(rows, [np.zeros(n_inputs)] * len(rows), names, 2 * n, n_inputs)

    def _damper_outputs(self, n_inputs):
        """``f_NAME = c ẏ`` of each viscous damper (N)."""
        n = self.n_coordinates
        rows = [np.concatenate([np.zeros(n), coefficient * self.relative_rows(pair)])
                for pair, coefficient in self.viscous_dampers.values()]
        names = [f"f_{key}" for key in self.viscous_dampers]
        return _block(rows, [np.zeros(n_inputs)] * len(rows), names, 2 * n, n_inputs)

    def _ground_outputs(self, a, b):
        """Per ground input: what a ground accelerometer reads, ``a_<input>``, and the base shear
        ``base_shear`` (``base_shear_<input>`` for several): the inertia forces' sum
        ``rᵀ M ü_abs = (Tᵀ M r)ᵀ q̈ + rᵀ M r ẍ_g`` (N), equal to the force the ground exerts, columns and
        devices together."""
        n, rows, direct, names = self.n_coordinates, [], [], []
        for column, key in enumerate(self.ground):
            participation = self.participation[key]
            inertia = participation @ b[n:]
            inertia[column] += self.ground_mass[key]
            rows += [np.zeros(2 * n), participation @ a[n:]]
            direct += [np.eye(b.shape[1])[column], _rounded_off(inertia, len(self.ground))]
            names += [f"a_{key}", "base_shear" if len(self.ground) == 1 else f"base_shear_{key}"]
        return _block(rows, direct, names, 2 * n, b.shape[1])

    def with_viscous_dampers(self, dampers: Mapping[str, tuple[Between, float]]) -> LinearStructure:
        """The structure with linear viscous dampers between pairs of DOFs, added to its damping.

        A damper of coefficient ``c`` between ``upper`` and ``lower`` exerts
        ``f = c (u̇_upper − u̇_lower)``, pushing ``upper`` by −f and ``lower`` by +f, so it adds
        ``c r rᵀ`` to the damping matrix, ``r`` the row of :meth:`relative_rows`. Being linear, it is
        exact in every linear method (modal response, design); its force is the output ``f_NAME``.

        Parameters
        ----------
        dampers : mapping of str to ((int or None, int or None), float)
            Name → ``(between, coefficient)``: 0-based DOFs (``None`` the ground) with mass, and
            ``c`` (N·s/m, ≥ 0).

        Returns
        -------
        LinearStructure
            A new structure; this one is unchanged.

        Raises
        ------
        InputError
            A negative coefficient, a name already used, a bad ``between``.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0], stiffness=[[1.0]]).with_viscous_dampers({"d": ((0, None), 0.2)})
        >>> s.damping.tolist()
        [[0.2]]
        """
        damped = self._replaced(damping=self.damping.copy(), viscous_dampers=dict(self.viscous_dampers))
        for key, (pair, coefficient) in dampers.items():
            if key in damped.viscous_dampers:
                raise InputError("is already a damper of this structure", field=f"dampers.{key}")
            coefficient = non_negative(coefficient, f"dampers.{key}.coefficient")
            self.force_location(pair, f"dampers.{key}.between")  # both ends must carry mass
            row = self.relative_rows(pair)
            damped.damping += coefficient * np.outer(row, row)
            damped.viscous_dampers[str(key)] = (self._between(pair, f"dampers.{key}.between"), coefficient)
        return damped

    def ground_gain(self, between: Between, ground: str = GROUND_ACCELERATION) -> float:
        """How much of the ground's motion moves across a device: ``r[upper] − r[lower]`` (``r`` of
        the ground input ``ground``; an end on the ground counts 0, the ground is not a DOF).

        The absolute velocity across the device is its stroke rate plus this times the ground
        velocity (what the decentralized bang-bang law reads).

        Parameters
        ----------
        between : (int or None, int or None)
            0-based DOFs ``(upper, lower)``; ``None`` is the ground.
        ground : str
            A ground input's name.

        Returns
        -------
        float

        Raises
        ------
        InputError
            An unknown ground input (field ``ground``), a bad ``between``.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0, 1.0], stiffness=[[2.0, -1.0], [-1.0, 1.0]])
        >>> s.ground_gain((0, None)), s.ground_gain((1, 0))
        (1.0, 0.0)
        """
        if ground not in self.ground:
            raise InputError(f"unknown ground input {ground!r}; have {list(self.ground)}", field="ground")
        upper, lower = self._between(between, "between")
        r = self.ground[ground]
        return float((r[upper] if upper is not None else 0.0) - (r[lower] if lower is not None else 0.0))

    def with_stiffness_removed(self, between: Between, stiffness: float, field: str = "stiffness") -> LinearStructure:
        """The structure with a spring ``stiffness`` between two DOFs taken out of its stiffness
        matrix: ``K − k r rᵀ`` (``r`` of :meth:`relative_rows`), to hand that part of a story to a
        nonlinear element (a yielding story's hysteretic part).

        Parameters
        ----------
        between : (int or None, int or None)
            0-based DOFs ``(upper, lower)``; ``None`` is the ground.
        stiffness : float
            ``k`` (N/m, > 0).
        field : str
            The argument's name in error messages.

        Returns
        -------
        LinearStructure
            A new structure; this one is unchanged.

        Raises
        ------
        InputError
            A stiffness that leaves the matrix not positive definite (more than the structure has
            there), a bad ``between``.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0], stiffness=[[10.0]]).with_stiffness_removed((0, None), 9.0)
        >>> s.stiffness.tolist()
        [[1.0]]
        """
        row = self.relative_rows(between)
        softened = self.stiffness - positive(stiffness, field) * np.outer(row, row)
        _definite(softened, field, semi=False)
        return self._replaced(stiffness=softened)

    def reduced(self, n_modes: int) -> LinearStructure:
        """The structure in its first ``n_modes`` modal coordinates (modal truncation).

        ``u ≈ T Φ_r η`` with ``Φ_r`` the lowest ``n_modes`` mass-normalized shapes: ``M_r = I``,
        ``K_r = diag(ω²)``, ``C_r = Φ_rᵀ C Φ_r``. The truncation neglects the higher modes' static
        contribution; the error of a response is the part of its modal expansion above mode
        ``n_modes``.

        Parameters
        ----------
        n_modes : int
            Number of modes kept, 1 … ``n_coordinates``.

        Returns
        -------
        LinearStructure
            The same DOF map, drifts and ground inputs, on ``n_modes`` coordinates.

        Raises
        ------
        InputError
            ``n_modes`` out of range.

        Examples
        --------
        >>> s = LinearStructure(mass=[1.0, 1.0], stiffness=[[2.0, -1.0], [-1.0, 1.0]], modal_damping=0.05)
        >>> r = s.reduced(1)
        >>> r.n_coordinates, bool(np.isclose(r.natural_frequencies_hz()[0], s.natural_frequencies_hz()[0]))
        (1, True)
        """
        n_modes = integer_in(n_modes, 1, self.n_coordinates, "n_modes")
        omega, shapes = self._modes()
        kept = shapes[:, :n_modes]
        return self._replaced(name=f"{self.name}-{n_modes}-modes", recovery=self.recovery @ kept, mass=np.eye(n_modes),
                              stiffness=np.diag(omega[:n_modes] ** 2), damping=kept.T @ self.damping @ kept,
                              participation={key: kept.T @ value for key, value in self.participation.items()})

    def _replaced(self, **attributes) -> LinearStructure:
        """A copy of this structure with ``attributes`` replaced (the others shared: never mutated)."""
        copy = object.__new__(LinearStructure)
        copy.__dict__.update(self.__dict__, **attributes)
        return copy
