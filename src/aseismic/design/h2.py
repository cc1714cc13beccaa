"""General H2/LQG design for plants with named signals (seed section 2.3, eqs. 2.16–2.46).

The design plant ``P`` of Fig. 2.7 is assembled from the structural plant ``G``:

* the disturbance input (``xg_dd``) is ``k F w``: white noise ``w`` of unit intensity through the
  shaping filter ``F`` (e.g. Kanai–Tajimi), scaled by the relative weight ``k``;
* the regulated outputs are ``z = W (T_y y_all + T_u u)``: weighted combinations of plant outputs
  (with their feedthrough from the command) and of control inputs, through the output weighting
  ``W`` (a constant or a frequency-dependent ``StateSpace``), plus ``R^½ u`` for the control weight;
* the measurements are ``y = C_y x + D_y u + F_y w + v``, with measurement noise ``v`` of the given
  intensities; the disturbance itself may be measured (the ground acceleration, Controller E of
  chapter 5), which makes ``F_y`` ≠ 0.

Minimizing E[z'z] (eq. 2.28) gives ``u = −K x̂`` with K from eqs. 2.33–2.38 (cross weight
``N = C_z'D_z`` from the command's feedthrough to the regulated accelerations) and the Kalman
filter of eqs. 2.40–2.46 (cross covariance ``E F_y'`` where the disturbance reaches the
measurements directly). The controller is a ``StateSpace`` from the measurements to the commands,
named so it connects to the plant by name.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import control as ct
import numpy as np

from aseismic._validate import finite_array, non_negative, positive
from aseismic.design.riccati import stabilizing_solution
from aseismic.errors import DesignError, InputError, InputTypeError
from aseismic.linear_systems import matrices
from aseismic.signals import index, indices


@dataclass(frozen=True)
class H2Problem:
    """An H2/LQG design problem on a named plant.

    ``regulated`` maps a regulated output's name to a weight (that plant output, scaled) or to a
    combination ``{signal: coefficient}`` of plant outputs and control inputs. ``control_weight``
    is r (a scalar, weighting every command alike) or the matrix R of ``u'Ru``. ``output_weighting``
    W, if given, has one input per regulated output, named alike. ``disturbance_filter`` F has one
    output (the disturbance) and its inputs are the unit white noises. ``noise`` gives measurement
    noise intensities (one value for all, or per measurement; default 1) relative to w's unit
    intensity. ``measure_disturbance`` appends the disturbance to the measurements, under its name.

    Parameters
    ----------
    plant : control.StateSpace
        The structural plant G, with named inputs and outputs.
    control : str or sequence of str
        The command input(s) u of the plant.
    disturbance : str
        The disturbance input of the plant (``xg_dd``, m/s²).
    measurements : sequence of str
        The measured plant outputs y (at least one).
    regulated : mapping
        Regulated output name → weight of that plant output, or → ``{signal: coefficient}`` over
        plant outputs and control inputs.
    control_weight : float or numpy.ndarray, optional
        r (every command alike) or the symmetric positive definite R of ``uᵀ R u``, in 1/(command unit)².
    output_weighting : control.StateSpace, optional
        W, stable, one input per regulated output, named alike (default: none).
    disturbance_filter : control.StateSpace, optional
        F, stable, one output (the disturbance), inputs the unit white noises (default: w itself).
    relative_weight : float, optional
        k, the disturbance's scale on F's output, positive.
    noise : float or mapping of str to float, optional
        The measurement-noise intensities relative to w's unit intensity, positive: one for all,
        or per measurement (the others 1).
    measure_disturbance : bool, optional
        Append the disturbance to the measurements.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> problem = asc.H2Problem(plant, control="f", disturbance="xg_dd", measurements=["a1"],
    ...                         regulated={"x1": 100.0}, control_weight=1e-4)
    >>> problem.controls(), problem.measured()
    (['f'], ['a1'])
    """

    plant: ct.StateSpace
    control: str | Sequence[str]
    disturbance: str
    measurements: Sequence[str]
    regulated: Mapping[str, float | Mapping[str, float]]
    control_weight: float | np.ndarray = 1.0
    output_weighting: ct.StateSpace | None = None
    disturbance_filter: ct.StateSpace | None = None
    relative_weight: float = 1.0
    noise: float | Mapping[str, float] = 1.0
    measure_disturbance: bool = False

    def controls(self) -> list[str]:
        return [self.control] if isinstance(self.control, str) else list(self.control)

    def measured(self) -> list[str]:
        return list(self.measurements) + ([self.disturbance] if self.measure_disturbance else [])


@dataclass(frozen=True)
class DesignPlant:
    """The matrices of the design plant P (Fig. 2.7) on its states x_p = [x; x_F; x_W]:

    ``x_p' = a x_p + e w + b u``, ``z = c_z x_p + d_zu u``, ``y = c_y x_p + d_yu u + f_y w + v``,
    with measurement-noise intensities ``noise`` (diagonal). ``states``, ``noises`` (the white
    inputs w) and ``regulated`` (the z) name the pieces. :func:`h2_design` assembles it
    (:attr:`H2Design.matrices`).

    Parameters
    ----------
    a, b, e : numpy.ndarray
        The state matrix and the input matrices of u and of w.
    c_z, d_zu : numpy.ndarray
        The regulated outputs' state and command matrices.
    c_y, d_yu, f_y : numpy.ndarray
        The measurements' state, command and white-noise matrices.
    noise : numpy.ndarray
        The diagonal measurement-noise intensities.
    states, noises, regulated : list of str
        The names of the states, of the white inputs w and of the regulated outputs z.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})
    >>> design = asc.h2_design(asc.H2Problem(plant, control="f", disturbance="xg_dd", measurements=["a1"],
    ...                                      regulated={"x1": 100.0}, control_weight=1e-4))
    >>> m = design.matrices
    >>> m.a.shape, m.states, m.noises, m.regulated
    ((2, 2), ['x1', 'v1'], ['w'], ['x1', 'r_f'])
    """

    a: np.ndarray
    b: np.ndarray
    e: np.ndarray
    c_z: np.ndarray
    d_zu: np.ndarray
    c_y: np.ndarray
    d_yu: np.ndarray
    f_y: np.ndarray
    noise: np.ndarray
    states: list[str]
    noises: list[str]
    regulated: list[str]


@dataclass(frozen=True)
class H2Design:
    """A solved problem: the controller and the pieces behind it.

    ``plant`` is the augmented design plant P with states x_p (structure, F, W), inputs
    ``[w…, v…, u…]`` and outputs ``[z…, y…]``; K and L act on x_p.

    Parameters
    ----------
    problem : H2Problem
        The problem solved.
    controller : control.StateSpace
        ``x̂' = (A − B K − L C_y + L D_yu K) x̂ + L y``, ``u = −K x̂``: from the measurements to the
        commands, named ``"lqg"``.
    plant : control.StateSpace
        The augmented design plant P.
    state_gain : numpy.ndarray
        K (eq. 2.33), commands × states.
    estimator_gain : numpy.ndarray
        L (eq. 2.41), states × measurements.
    regulator_riccati, estimator_riccati : numpy.ndarray
        The stabilizing solutions X and S of the regulator and estimator Riccati equations.
    regulator_poles, estimator_poles : numpy.ndarray
        The eigenvalues of A − B K and of A − L C_y (rad/s).
    matrices : DesignPlant
        The matrices of P.

    Examples
    --------
    >>> import aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})
    >>> design = asc.h2_design(asc.H2Problem(plant, control="f", disturbance="xg_dd", measurements=["a1"],
    ...                                      regulated={"x1": 100.0}, control_weight=1e-4))
    >>> design.state_gain.shape, design.plant.input_labels, design.plant.output_labels
    ((1, 2), ['w', 'v_a1', 'f'], ['x1', 'r_f', 'a1'])
    """

    problem: H2Problem
    controller: ct.StateSpace
    plant: ct.StateSpace
    state_gain: np.ndarray
    estimator_gain: np.ndarray
    regulator_riccati: np.ndarray
    estimator_riccati: np.ndarray
    regulator_poles: np.ndarray
    estimator_poles: np.ndarray
    matrices: DesignPlant = field(repr=False)

    def observer(self, output: str | Sequence[str] | None = None, name: str = "lqg-observer",
                 gain: np.ndarray | None = None) -> ct.StateSpace:
        """The same estimator driven by the *actual* command instead of its own (eq. 8.9): inputs
        ``[measurements…, controls…]``, B̂ = [L, B − L D_y], outputs ``−K x̂`` (named ``output``: one
        name for one control, a list of names, one per control; default the control names), or
        ``−G x̂`` for another ``gain`` G with one row per output (a switching law's signals)."""
        m = self.matrices
        estimator = self.estimator_gain
        b_hat = np.hstack([estimator, m.b - estimator @ m.d_yu])
        controls = self.problem.controls()
        outputs = [output] if isinstance(output, str) else list(output or controls)
        state_gain = self.state_gain if gain is None else np.atleast_2d(gain)
        if len(outputs) != state_gain.shape[0]:
            raise InputError(f"must name one output per row of the gain ({state_gain.shape[0]}), got {outputs}",
                             field="output")
        return ct.ss(m.a - estimator @ m.c_y, b_hat, -state_gain, np.zeros((len(outputs), b_hat.shape[1])),
                     inputs=self.problem.measured() + controls, outputs=outputs, name=name)


def h2_design(problem: H2Problem) -> H2Design:
    """Solve the H2/LQG problem: minimize ``E[zᵀz]`` (eq. 2.28) with ``u = −K x̂``.

    The regulator gain is ``K = R⁻¹ (Nᵀ + Bᵀ X)`` (eq. 2.33), X the stabilizing solution of the
    regulator Riccati equation with ``Q = C_zᵀC_z``, ``N = C_zᵀD_zu``, ``R = D_zuᵀD_zu``; the Kalman
    gain is ``L = (S C_yᵀ + E F_yᵀ) Θ⁻¹`` (eq. 2.41) with ``Θ = V + F_y F_yᵀ`` (eq. 2.46), S the
    stabilizing solution of the estimator Riccati equation.

    Parameters
    ----------
    problem : H2Problem
        The design problem.

    Returns
    -------
    H2Design
        The controller (measurements → commands) and the gains, Riccati solutions and poles.

    Raises
    ------
    InputError
        On ``problem`` when it is not an H2Problem; on the problem's field (``control``,
        ``disturbance``, ``measurements``, ``regulated.<name>``, ``control_weight``, ``noise``,
        ``output_weighting``, ``disturbance_filter``, ``relative_weight``) when it is unusable.
    InputTypeError
        On ``output_weighting`` or ``disturbance_filter`` when not a suitable ``StateSpace``.
    DesignError
        On ``regulator`` or ``estimator`` when the plant is not stabilizable or detectable or a
        Riccati equation has no stabilizing solution.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> plant = asc.ShearBuilding([1.0], [0.4], [100.0]).state_space({"f": 1})  # kg, N·s/m, N/m
    >>> design = asc.h2_design(asc.H2Problem(plant, control="f", disturbance="xg_dd", measurements=["a1"],
    ...                                      regulated={"x1": 100.0}, control_weight=1e-4))
    >>> design.controller.input_labels, design.controller.output_labels
    (['a1'], ['f'])
    >>> asc.is_stable(asc.close_loop(plant, design.controller))
    True
    """
    if not isinstance(problem, H2Problem):
        raise InputTypeError(f"must be an H2Problem, got {type(problem).__name__}", field="problem")
    m = _assemble(problem)
    q, n_cross, r = m.c_z.T @ m.c_z, m.c_z.T @ m.d_zu, m.d_zu.T @ m.d_zu
    _require_definite(r, "control_weight", "the control weighting D_z'D_z (eq. 2.37)")
    a, b, c_y, d_yu = m.a, m.b, m.c_y, m.d_yu
    x = stabilizing_solution(a, b, q, r, n_cross, "regulator")
    state_gain = np.linalg.solve(r, n_cross.T + b.T @ x)  # eq. 2.33
    regulator_poles = _require_stabilizing(a - b @ state_gain, "regulator")

    noise_cross = m.e @ m.f_y.T
    theta = m.noise + m.f_y @ m.f_y.T  # eq. 2.46 with measurement-noise intensities
    s = stabilizing_solution(a.T, c_y.T, m.e @ m.e.T, theta, noise_cross, "estimator")
    estimator_gain = np.linalg.solve(theta, c_y @ s + noise_cross.T).T  # eq. 2.41
    estimator_poles = _require_stabilizing(a - estimator_gain @ c_y, "estimator")
    a_c = a - b @ state_gain - estimator_gain @ c_y + estimator_gain @ d_yu @ state_gain
    controller = ct.ss(a_c, estimator_gain, -state_gain, np.zeros((state_gain.shape[0], c_y.shape[0])),
                       inputs=problem.measured(), outputs=problem.controls(), states=m.states, name="lqg")
    return H2Design(problem, controller, _augmented(problem, m), state_gain, estimator_gain, x, s,
                    regulator_poles, estimator_poles, m)


def _require_stabilizing(closed: np.ndarray, what: str) -> np.ndarray:
    poles = np.linalg.eigvals(closed)
    if np.any(poles.real >= 0):
        worst = poles[np.argmax(poles.real)]
        raise DesignError(f"the {what} Riccati solution does not stabilize the design plant (pole at "
                          f"{worst:.4g}); a mode on the imaginary axis may be unseen by the "
                          f"{'regulated outputs' if what == 'regulator' else 'process noise'}", field=what)
    return poles


def _require_definite(matrix: np.ndarray, field_name: str, what: str) -> None:
    smallest = np.linalg.eigvalsh((matrix + matrix.T) / 2).min() if matrix.size else 0.0
    if smallest <= 1e-12 * np.abs(matrix).max() or smallest <= 0:
        raise InputError(f"{what} must be positive definite; its smallest eigenvalue is {smallest:.4g}",
                         field=field_name)


def _require_stable(a: np.ndarray, field_name: str) -> None:
    if a.size and np.any(np.linalg.eigvals(a).real >= 0):
        raise InputError("must be stable", field=field_name)


def _disturbance_filter(problem: H2Problem):
    """(A_F, B_F, C_F, D_F, names of w) of k·F; without F the disturbance is k·w."""
    k = positive(problem.relative_weight, "relative_weight")
    f = problem.disturbance_filter
    if f is None:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[k]]), ["w"]
    if not isinstance(f, ct.StateSpace) or f.noutputs != 1:
        raise InputTypeError("must be a StateSpace with one output (the disturbance)", field="disturbance_filter")
    a_f, b_f, c_f, d_f = matrices(f)
    _require_stable(a_f, "disturbance_filter")
    return a_f, b_f, k * c_f, k * d_f, list(f.input_labels)


def _regulated_rows(problem: H2Problem, outputs: list[str], controls: list[str]):
    """T_y and T_u of z0 = T_y y_all + T_u u."""
    if not problem.regulated:
        raise InputError("needs at least one regulated output", field="regulated")
    t_y = np.zeros((len(problem.regulated), len(outputs)))
    t_u = np.zeros((len(problem.regulated), len(controls)))
    for row, (name, spec) in enumerate(problem.regulated.items()):
        terms = spec if isinstance(spec, Mapping) else {name: spec}
        for signal, weight in terms.items():
            field_name = f"regulated.{name}"
            value = finite_array(weight, field_name, ndim=0).item()
            if signal in outputs:
                t_y[row, index(signal, outputs, field_name)] += value
            elif signal in controls:
                t_u[row, index(signal, controls, field_name)] += value
            else:
                raise InputError(f"unknown signal {signal!r}; regulate plant outputs {outputs} or controls "
                                 f"{controls}", field=field_name)
    return t_y, t_u


def _output_weighting(problem: H2Problem, names: list[str]):
    w = problem.output_weighting
    if w is None:
        n = len(names)
        return np.zeros((0, 0)), np.zeros((0, n)), np.zeros((n, 0)), np.eye(n)
    if not isinstance(w, ct.StateSpace) or list(w.input_labels) != names:
        raise InputTypeError(f"must be a StateSpace whose inputs are the regulated outputs {names}",
                         field="output_weighting")
    _require_stable(matrices(w)[0], "output_weighting")
    return matrices(w)


def _control_weight(problem: H2Problem, m: int) -> np.ndarray:
    r = np.asarray(problem.control_weight, dtype=float)
    if r.ndim == 0:
        return np.sqrt(non_negative(float(r), "control_weight")) * np.eye(m)
    r = finite_array(r, "control_weight", ndim=2)
    if r.shape != (m, m) or not np.allclose(r, r.T):
        raise InputError(f"must be a symmetric {m}x{m} matrix", field="control_weight")
    _require_definite(r, "control_weight", "the control weight R")
    return np.linalg.cholesky(r).T


def _noise(problem: H2Problem, measured: list[str]) -> np.ndarray:
    spec = problem.noise
    if isinstance(spec, Mapping):
        indices(list(spec), measured, "noise")
        values = [spec.get(name, 1.0) for name in measured]
    else:
        values = [spec] * len(measured)
    return np.diag([positive(v, f"noise.{name}") for v, name in zip(values, measured)])


def _assemble(problem: H2Problem) -> DesignPlant:
    plant = problem.plant
    if not isinstance(plant, ct.StateSpace):
        raise InputTypeError("must be a control.StateSpace", field="plant")
    inputs, outputs = list(plant.input_labels), list(plant.output_labels)
    controls = problem.controls()
    u = indices(controls, inputs, "control")
    (d,) = indices([problem.disturbance], inputs, "disturbance")
    if problem.disturbance in controls:
        raise InputError("the disturbance cannot also be a control input", field="disturbance")
    measured_outputs = indices(list(problem.measurements), outputs, "measurements")
    if not measured_outputs:
        raise InputError("needs at least one measurement", field="measurements")
    a, b, c, dd = matrices(plant)
    n = a.shape[0]
    a_f, b_f, c_f, d_f, noises = _disturbance_filter(problem)
    n_f, n_w = a_f.shape[0], d_f.shape[1]
    b_d, b_u = b[:, [d]], b[:, u]

    # x_a = [x; x_F]: structure and disturbance filter
    a_a = np.block([[a, b_d @ c_f], [np.zeros((n_f, n)), a_f]])
    e_a = np.vstack([b_d @ d_f, b_f])
    b_a = np.vstack([b_u, np.zeros((n_f, len(u)))])
    c_all = np.hstack([c, dd[:, [d]] @ c_f])
    d_all_w, d_all_u = dd[:, [d]] @ d_f, dd[:, u]

    c_y, d_yu, f_y = c_all[measured_outputs], d_all_u[measured_outputs], d_all_w[measured_outputs]
    if problem.measure_disturbance:
        c_y = np.vstack([c_y, np.hstack([np.zeros((1, n)), c_f])])
        d_yu = np.vstack([d_yu, np.zeros((1, len(u)))])
        f_y = np.vstack([f_y, d_f])

    t_y, t_u = _regulated_rows(problem, outputs, controls)
    if np.abs(t_y @ d_all_w).max() > 0:
        raise InputError("a regulated output responds directly to the white disturbance: its H2 norm is infinite",
                         field="regulated")
    c_z0, d_z0 = t_y @ c_all, t_y @ d_all_u + t_u
    a_w, b_w, c_w, d_w = _output_weighting(problem, list(problem.regulated))
    n_a, n_wt = a_a.shape[0], a_w.shape[0]
    sqrt_r = _control_weight(problem, len(u))

    # x_p = [x_a; x_W]
    a_p = np.block([[a_a, np.zeros((n_a, n_wt))], [b_w @ c_z0, a_w]])
    b_p = np.vstack([b_a, b_w @ d_z0])
    e_p = np.vstack([e_a, np.zeros((n_wt, n_w))])
    c_z = np.vstack([np.hstack([d_w @ c_z0, c_w]), np.zeros((len(u), n_a + n_wt))])
    d_zu = np.vstack([d_w @ d_z0, sqrt_r])
    c_yp = np.hstack([c_y, np.zeros((c_y.shape[0], n_wt))])
    states = (list(plant.state_labels) + [f"F{i}" for i in range(n_f)] + [f"W{i}" for i in range(n_wt)])
    return DesignPlant(a=a_p, b=b_p, e=e_p, c_z=c_z, d_zu=d_zu, c_y=c_yp, d_yu=d_yu, f_y=f_y,
                       noise=_noise(problem, problem.measured()), states=states, noises=noises,
                       regulated=_regulated_names(problem) + [f"r_{name}" for name in controls])


def _regulated_names(problem: H2Problem) -> list[str]:
    weighting = problem.output_weighting
    return list(problem.regulated) if weighting is None else [f"W_{name}" for name in weighting.output_labels]


def _augmented(problem: H2Problem, m: DesignPlant) -> ct.StateSpace:
    """P as a StateSpace: inputs [w…, v…, u…], outputs [z…, y…] (eqs. 2.29–2.31)."""
    n_y = m.c_y.shape[0]
    noise_half = np.sqrt(m.noise)
    b = np.hstack([m.e, np.zeros((m.a.shape[0], n_y)), m.b])
    c = np.vstack([m.c_z, m.c_y])
    d = np.block([[np.zeros((m.c_z.shape[0], m.e.shape[1] + n_y)), m.d_zu],
                  [m.f_y, noise_half, m.d_yu]])
    measured = problem.measured()
    return ct.ss(m.a, b, c, d, inputs=m.noises + [f"v_{name}" for name in measured] + problem.controls(),
                 outputs=m.regulated + measured, states=m.states, name="h2-plant")
