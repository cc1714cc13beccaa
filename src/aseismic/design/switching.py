"""The signals of the switching semi-active laws, as linear controllers.

Each law of :class:`aseismic.semiactive.DissipativeSwitch` turns device ``i`` fully on while
``s_i f_i > 0``: while the device's term in the derivative of a Lyapunov function ``V`` is negative.
The laws differ in ``V`` and so in ``s_i``, which a linear controller computes from the measured
signals (Jansen and Dyke 2000, who compare them on a six-story building with MR dampers):

- **Lyapunov** (Leitmann 1994): ``V = ½ zᵀ P z`` with ``Aᵀ P + P A = −Q``; ``dV/dt`` has the
  device term ``zᵀ P B_i f_i``, so ``s_i = −B_iᵀ P ẑ`` on the Kalman estimate ``ẑ`` of the state.
  ``Q`` comes from weights on named outputs, ``Q = Σ_k q_k c_kᵀ c_k``.
- **Maximum energy dissipation**: ``V`` the structure's relative vibratory energy
  ``½ uᵀ K u + ½ u̇ᵀ M u̇``, whose device term is ``−ẏ_i f_i`` (``ẏ_i`` the stroke rate, positive
  force resisting positive stroke rate): ``s_i = ẏ_i``, measured directly.
- **Modulated homogeneous friction** (Inaudi 1997): not a Lyapunov law; the device is on while its
  force is below ``g_n |P[Δ]|``, ``P[Δ]`` the last extremum of its deformation: ``s_i = g_n Δ_i``
  (:func:`deformation_demands`, the law :class:`aseismic.semiactive.ModulatedFriction`).
- **Decentralized bang-bang** (McClamroch and Gavin 1995): ``V`` the total vibratory energy, with
  absolute velocities in the kinetic energy; the device term has the absolute velocity across the
  device, ``s_i = ẏ_i + g_i v_g`` with ``v_g = ∫ ẍ_g dt`` integrated from a ground accelerometer and
  ``g_i`` the share of the ground motion across the device
  (:meth:`aseismic.structures.LinearStructure.ground_gain`: 1 for a device from the ground, 0 for
  one between two floors, where the law is maximum energy dissipation).

The signals are named ``s_<control>``. The sign law is scale free, so ``P``'s scale, and a common
factor of the weights, do not matter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import control as ct
import numpy as np
import scipy.linalg

from aseismic._validate import finite_number, positive
from aseismic.design.h2 import H2Problem, h2_design
from aseismic.errors import DesignError, InputError
from aseismic.signals import indices

__all__ = ["absolute_rate_demands", "deformation_demands", "lyapunov_demands", "lyapunov_matrix", "signal_names",
           "stroke_rate_demands"]


def signal_names(controls: Sequence[str]) -> list[str]:
    """The switching signals' names, ``s_<control>``.

    Parameters
    ----------
    controls : sequence of str
        The devices' force inputs.

    Returns
    -------
    list of str

    Examples
    --------
    >>> signal_names(["f1", "f2"])
    ['s_f1', 's_f2']
    """
    return [f"s_{control}" for control in controls]


def lyapunov_matrix(a, q) -> np.ndarray:
    """``P`` of ``Aᵀ P + P A = −Q`` for a stable ``A``.

    Parameters
    ----------
    a : array_like
        The state matrix (n × n), every eigenvalue in the left half plane.
    q : array_like
        ``Q`` (n × n), symmetric positive semi-definite.

    Returns
    -------
    numpy.ndarray
        ``P``, symmetric.

    Raises
    ------
    DesignError
        ``A`` not stable (no positive definite Lyapunov function exists).

    Examples
    --------
    For ``ẋ = −x``, ``−2P = −1``:

    >>> lyapunov_matrix([[-1.0]], [[1.0]]).tolist()
    [[0.5]]
    """
    a, q = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(q, float))
    largest = float(np.max(np.linalg.eigvals(a).real))
    if largest >= 0:
        raise DesignError(f"the structure is not stable (largest pole real part {largest:.3g}); the Lyapunov law "
                          "needs a stable open loop", field="plant")
    p = scipy.linalg.solve_continuous_lyapunov(a.T, -q)
    return 0.5 * (p + p.T)


def _weight_matrix(plant: ct.StateSpace, weights: Mapping[str, float]) -> np.ndarray:
    if not weights:
        raise InputError("needs at least one weighted output", field="weights")
    rows = indices(list(weights), plant.output_labels, "weights")
    c = np.asarray(plant.C)
    return sum(positive(value, f"weights.{name}") * np.outer(c[row], c[row])
               for (name, value), row in zip(weights.items(), rows))


def lyapunov_demands(plant: ct.StateSpace, *, controls: Sequence[str], measurements: Sequence[str],
                     disturbance: str, weights: Mapping[str, float], noise_ratio: float = 50.0) -> ct.StateSpace:
    """The Lyapunov law's signals ``s_i = −B_iᵀ P ẑ`` on a Kalman estimate of the plant's state.

    Parameters
    ----------
    plant : control.StateSpace
        The structure with its devices' force inputs (a stable open loop).
    controls : sequence of str
        The devices' force inputs ``f_i`` (N); they are also the estimator's inputs (measured
        forces, eq. 8.9's ``B − L D``).
    measurements : sequence of str
        The measured plant outputs (e.g. absolute accelerations, m/s²).
    disturbance : str
        The ground acceleration input, white noise to the estimator.
    weights : mapping of str to float
        ``Q = Σ q_k c_kᵀ c_k`` over named plant outputs (their state rows).
    noise_ratio : float
        γ, the ground's intensity relative to each sensor's noise (as :func:`lqg_controller`).

    Returns
    -------
    control.StateSpace
        Inputs ``[measurements…, controls…]``, outputs ``s_<control>`` (:func:`signal_names`).

    Raises
    ------
    DesignError
        An unstable open loop, an estimator Riccati equation that fails.
    InputError
        Unknown names, non-positive weights.

    Examples
    --------
    >>> from aseismic.structures import LinearStructure
    >>> s = LinearStructure(mass=[100.0], stiffness=[[1e5]], modal_damping=0.02, dofs={"1": 0})
    >>> plant = s.state_space({"f": (0, None)})
    >>> law = lyapunov_demands(plant, controls=["f"], measurements=["a_1"], disturbance="xg_dd",
    ...                        weights={"x_1": 1.0})
    >>> law.input_labels, law.output_labels
    (['a_1', 'f'], ['s_f'])
    """
    controls = list(controls)
    p = lyapunov_matrix(plant.A, _weight_matrix(plant, weights))
    columns = indices(controls, plant.input_labels, "controls")
    regulated = {name: 1.0 for name in weights}  # the regulator is not used: only the estimator is
    problem = H2Problem(plant, control=controls if len(controls) > 1 else controls[0], disturbance=disturbance,
                        measurements=list(measurements), regulated=regulated,
                        relative_weight=math.sqrt(positive(noise_ratio, "noise_ratio")))
    design = h2_design(problem)
    gain = np.asarray(plant.B)[:, columns].T @ p  # B_iᵀ P; the observer outputs −gain ẑ
    return design.observer(signal_names(controls), name="lyapunov", gain=gain)


def stroke_rate_demands(stroke_rates: Mapping[str, str]) -> ct.StateSpace:
    """Maximum energy dissipation: ``s_i`` is device ``i``'s measured stroke rate (a static gain).

    Parameters
    ----------
    stroke_rates : mapping of str to str
        Each device's force input → the plant output of its stroke rate (m/s).

    Returns
    -------
    control.StateSpace
        No states; inputs the stroke rates, outputs ``s_<control>``.

    Raises
    ------
    InputError
        No devices.

    Examples
    --------
    >>> law = stroke_rate_demands({"f1": "stroke_f1_dot"})
    >>> law.input_labels, law.output_labels, law.D.tolist()
    (['stroke_f1_dot'], ['s_f1'], [[1.0]])
    """
    return _static_gains(stroke_rates, {name: 1.0 for name in stroke_rates}, "stroke_rates", "maximum-energy")


def absolute_rate_demands(stroke_rates: Mapping[str, str], ground_gains: Mapping[str, float],
                          ground_sensor: str) -> ct.StateSpace:
    """Decentralized bang-bang: ``s_i = ẏ_i + g_i v_g``, the absolute velocity across device ``i``.

    ``v_g`` is the ground velocity, the controller's one state, integrated from the ground
    accelerometer: ``v̇_g = ẍ_g``.

    Parameters
    ----------
    stroke_rates : mapping of str to str
        Each device's force input → the plant output of its stroke rate (m/s).
    ground_gains : mapping of str to float
        Each device's ``g_i`` (:meth:`aseismic.structures.LinearStructure.ground_gain`).
    ground_sensor : str
        The plant output reading the ground acceleration (m/s²), e.g. ``a_xg_dd``.

    Returns
    -------
    control.StateSpace
        One state; inputs ``[ground_sensor, stroke rates…]``, outputs ``s_<control>``.

    Raises
    ------
    InputError
        No devices, a device without its gain.

    Examples
    --------
    >>> law = absolute_rate_demands({"f1": "stroke_f1_dot"}, {"f1": 1.0}, "a_xg_dd")
    >>> law.A.tolist(), law.B.tolist(), law.C.tolist(), law.D.tolist()
    ([[0.0]], [[1.0, 0.0]], [[1.0]], [[0.0, 1.0]])
    """
    if not stroke_rates:
        raise InputError("needs at least one device", field="stroke_rates")
    missing = sorted(set(stroke_rates) - set(ground_gains))
    if missing:
        raise InputError(f"has no gain for {missing}", field="ground_gains")
    n = len(stroke_rates)
    gains = np.array([[finite_number(ground_gains[name], f"ground_gains.{name}")] for name in stroke_rates])
    b = np.zeros((1, n + 1))
    b[0, 0] = 1.0
    d = np.hstack([np.zeros((n, 1)), np.eye(n)])
    return ct.ss([[0.0]], b, gains, d, inputs=[ground_sensor, *stroke_rates.values()],
                 outputs=signal_names(list(stroke_rates)), states=["v_g"], name="bang-bang")


def deformation_demands(strokes: Mapping[str, str], gains: Mapping[str, float]) -> ct.StateSpace:
    """Modulated homogeneous friction's signals: ``s_i = g_n,i Δ_i``, each device's deformation times
    its gain (a static gain; :class:`aseismic.semiactive.ModulatedFriction` keeps the extremum).

    Parameters
    ----------
    strokes : mapping of str to str
        Each device's force input → the plant output of its deformation (m).
    gains : mapping of str to float
        Each device's ``g_n`` (N/m, > 0): the friction force asked for per metre of the last
        excursion.

    Returns
    -------
    control.StateSpace
        No states; inputs the deformations, outputs ``s_<control>`` (N).

    Raises
    ------
    InputError
        No devices, a device without its gain, a gain that is not positive.

    Examples
    --------
    >>> law = deformation_demands({"f1": "stroke_f1"}, {"f1": 5e5})
    >>> law.input_labels, law.output_labels, law.D.tolist()
    (['stroke_f1'], ['s_f1'], [[500000.0]])
    """
    missing = sorted(set(strokes) - set(gains))
    if missing:
        raise InputError(f"has no gain for {missing}", field="gains")
    return _static_gains(strokes, {name: positive(gains[name], f"gains.{name}") for name in strokes}, "strokes",
                         "modulated-friction")


def _static_gains(signals: Mapping[str, str], gains: Mapping[str, float], field: str, name: str) -> ct.StateSpace:
    """``s_<control> = gain · signal``: a controller without states."""
    if not signals:
        raise InputError("needs at least one device", field=field)
    n = len(signals)
    return ct.ss(np.zeros((0, 0)), np.zeros((0, n)), np.zeros((n, 0)), np.diag([gains[c] for c in signals]),
                 inputs=list(signals.values()), outputs=signal_names(list(signals)), name=name)
