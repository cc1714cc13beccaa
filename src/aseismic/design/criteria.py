"""The evaluation criteria of the structural-control benchmark problems.

The seismically excited building benchmarks (Spencer, Christenson and Dyke 1998; Ohtori,
Christenson, Spencer and Dyke 2004) judge a control system by responses normalized by the
uncontrolled structure's under the same record, each then maximized over the records. With
``d_i`` the drift of story ``i`` (height ``h_i``), ``a_i`` the absolute acceleration of floor ``i``,
``V`` the base shear, ``f_l``, ``y_l``, ``ẏ_l`` device ``l``'s force, stroke and stroke rate, ``W``
the seismic weight, and ``‖s‖ = √(1/t_f ∫ s² dt)`` the norm over the record's duration:

====================  ===========================================================  =========
key                   definition (controlled / uncontrolled, max over records)      benchmark
====================  ===========================================================  =========
``peak_drift``        ``max_{t,i} |d_i|/h_i  /  max_{t,i} |d_i⁰|/h_i``              J1
``peak_acceleration`` ``max_{t,i} |a_i|  /  max_{t,i} |a_i⁰|``                      J2
``peak_base_shear``   ``max_t |V|  /  max_t |V⁰|``                                  J3
``normed_drift``      ``max_i ‖d_i‖/h_i  /  max_i ‖d_i⁰‖/h_i``                      J4
``normed_acceleration`` ``max_i ‖a_i‖  /  max_i ‖a_i⁰‖``                            J5
``normed_base_shear`` ``‖V‖ / ‖V⁰‖``                                                J6
``ductility``         ``max_{t,i} |d_i|/d_yi  /  max_{t,i} |d_i⁰|/d_yi`` (yielding)  J7
``hysteretic_energy`` ``Σ_i E_i / Σ_i E_i⁰``, ``E_i`` a story's hysteretic energy     J8
``peak_force``        ``max_{t,l} |f_l| / W``                                       J11
``peak_stroke``       ``max_{t,l} |y_l|  /  max_{t,i} |x_i⁰|``                      J12
``peak_power``        ``max_t Σ_l |ẏ_l f_l|  /  (max_{t,i} |ẋ_i⁰| W)``              J13
``total_power``       ``(1/t_f) ∫ Σ_l |ẏ_l f_l| dt  /  (max_{t,i} |ẋ_i⁰| W)``       J14
``devices``           number of control devices                                      J15
``sensors``           number of sensors                                              J16
``controller_states`` number of the controller's states                              J17
====================  ===========================================================  =========

``x_i⁰``, ``ẋ_i⁰`` are the uncontrolled floors' displacements and velocities relative to the
ground. The power of a device is the mechanical power ``|ẏ f|`` it exchanges with the structure
(for a semi-active device an upper bound on what it dissipates; its electric power is far
smaller).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from aseismic._validate import finite_array, integer_in, positive
from aseismic.errors import InputError, InputTypeError

__all__ = ["CRITERIA", "RecordMeasures", "ResponseHistory", "evaluation_criteria"]

CRITERIA = ("peak_drift", "peak_acceleration", "peak_base_shear", "normed_drift", "normed_acceleration",
            "normed_base_shear", "ductility", "hysteretic_energy", "peak_force", "peak_stroke", "peak_power",
            "total_power", "devices", "sensors", "controller_states")
"""The criteria's keys, in the benchmarks' order."""


def _rows(value, field_name: str, n_samples: int | None) -> np.ndarray:
    array = np.atleast_2d(finite_array(value, field_name, min_size=0)) if np.size(value) else np.zeros((0, 0))
    if array.ndim != 2:
        raise InputError(f"must be rows of samples, got shape {array.shape}", field=field_name)
    if array.size and n_samples is not None and array.shape[1] != n_samples:
        raise InputError(f"must have {n_samples} samples like drifts, got {array.shape[1]}", field=field_name)
    return array


@dataclass(frozen=True)
class ResponseHistory:
    """One run's responses, as the criteria read them (SI units, rows of samples at step ``dt``).

    Parameters
    ----------
    dt : float
        Sample step (s).
    drifts : array_like
        Story drifts ``d_i`` (m), one row per story.
    accelerations : array_like
        Absolute floor accelerations (m/s²), one row per floor.
    displacements, velocities : array_like
        Floor displacements (m) and velocities (m/s) relative to the ground, one row per floor
        (the uncontrolled run's normalize the stroke and power criteria).
    base_shear : array_like
        The base shear ``V`` (N), one row.
    forces, strokes, stroke_rates : array_like, optional
        Each device's force (N), stroke (m) and stroke rate (m/s), one row per device.
    hysteretic_energy : array_like, optional
        Each story's hysteretic (plastic) energy at the end of the record (J), for a yielding
        structure.

    Raises
    ------
    InputError
        Rows of unequal length, values that are not finite, a step that is not positive.

    Examples
    --------
    >>> h = ResponseHistory(0.01, drifts=[[0.0, 0.01]], accelerations=[[0.0, 1.0]], displacements=[[0.0, 0.01]],
    ...                     velocities=[[0.0, 0.5]], base_shear=[[0.0, 100.0]])
    >>> h.drifts.shape
    (1, 2)
    """

    dt: float
    drifts: np.ndarray
    accelerations: np.ndarray
    displacements: np.ndarray
    velocities: np.ndarray
    base_shear: np.ndarray
    forces: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    strokes: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    stroke_rates: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    hysteretic_energy: np.ndarray | None = None

    def __post_init__(self):
        object.__setattr__(self, "dt", positive(self.dt, "dt"))
        drifts = _rows(self.drifts, "drifts", None)
        object.__setattr__(self, "drifts", drifts)
        for name in ("accelerations", "displacements", "velocities", "base_shear", "forces", "strokes",
                     "stroke_rates"):
            object.__setattr__(self, name, _rows(getattr(self, name), name, drifts.shape[1]))
        if self.hysteretic_energy is not None:
            object.__setattr__(self, "hysteretic_energy", finite_array(self.hysteretic_energy, "hysteretic_energy"))

    def power(self) -> np.ndarray:
        """``Σ_l |ẏ_l f_l|`` (W) at each sample."""
        if not self.forces.size:
            return np.zeros(self.drifts.shape[1])
        return np.abs(self.forces * self.stroke_rates).sum(axis=0)

    def measures(self) -> "RecordMeasures":
        """The peaks and norms the criteria read (:class:`RecordMeasures`)."""
        return _measures_of(self)


def _norm(rows: np.ndarray) -> np.ndarray:
    """``‖s‖ = √(1/t_f ∫ s² dt)`` of each row (the mean square over the samples)."""
    return np.sqrt(np.mean(rows**2, axis=1))


def _peak(rows: np.ndarray) -> float:
    return float(np.max(np.abs(rows))) if rows.size else 0.0


@dataclass(frozen=True)
class RecordMeasures:
    """What the criteria read of one run: its peaks and norms, before any normalization.

    A run's measures depend on its responses alone (not on story heights, weight or the
    uncontrolled run), so an ensemble stores them per run and forms the criteria afterwards.
    ``ResponseHistory.measures()`` makes them; :func:`evaluation_criteria` takes either.

    Parameters
    ----------
    drift_peaks, drift_norms : tuple of float
        Each story's ``max_t |d_i|`` and ``‖d_i‖`` (m).
    acceleration_peaks, acceleration_norms : tuple of float
        Each floor's ``max_t |a_i|`` and ``‖a_i‖`` (m/s²).
    base_shear_peak, base_shear_norm : float
        ``max_t |V|`` and ``‖V‖`` (N).
    displacement_peak, velocity_peak : float
        ``max_{t,i} |x_i|`` (m) and ``max_{t,i} |ẋ_i|`` (m/s), relative to the ground.
    force_peak, stroke_peak : float
        ``max_{t,l} |f_l|`` (N) and ``max_{t,l} |y_l|`` (m); 0 without devices.
    power_peak, power_mean : float
        ``max_t Σ_l |ẏ_l f_l|`` and ``(1/t_f) ∫ Σ_l |ẏ_l f_l| dt`` (W).
    hysteretic_energy : float or None
        ``Σ_i E_i`` (J) for a yielding structure, else None.

    Examples
    --------
    >>> h = ResponseHistory(0.01, drifts=[[0.0, -0.02]], accelerations=[[0.0, 1.0]], displacements=[[0.0, 0.02]],
    ...                     velocities=[[0.0, 0.5]], base_shear=[[0.0, 100.0]])
    >>> m = h.measures()
    >>> m.drift_peaks, m.base_shear_peak, RecordMeasures.from_dict(m.to_dict()) == m
    ((0.02,), 100.0, True)
    """

    drift_peaks: tuple[float, ...]
    drift_norms: tuple[float, ...]
    acceleration_peaks: tuple[float, ...]
    acceleration_norms: tuple[float, ...]
    base_shear_peak: float
    base_shear_norm: float
    displacement_peak: float
    velocity_peak: float
    force_peak: float = 0.0
    stroke_peak: float = 0.0
    power_peak: float = 0.0
    power_mean: float = 0.0
    hysteretic_energy: float | None = None

    def to_dict(self) -> dict:
        """The measures as plain JSON values (tuples as lists)."""
        return {name: list(value) if isinstance(value, tuple) else value for name, value in self.__dict__.items()}

    @classmethod
    def from_dict(cls, values: dict) -> "RecordMeasures":
        """The measures :meth:`to_dict` wrote.

        Raises
        ------
        InputError
            A missing or unknown key, named.
        """
        names = set(cls.__dataclass_fields__)
        if not isinstance(values, dict) or set(values) - names:
            raise InputError(f"must be a table of {sorted(names)}, got {values!r}", field="measures")
        try:
            return cls(**{name: tuple(value) if isinstance(value, list) else value for name, value in values.items()})
        except TypeError as exc:
            raise InputError(f"lacks a measure: {exc}", field="measures") from None


def _measures_of(run: "ResponseHistory") -> RecordMeasures:
    power = run.power()
    return RecordMeasures(
        drift_peaks=tuple(float(v) for v in np.max(np.abs(run.drifts), axis=1)),
        drift_norms=tuple(float(v) for v in _norm(run.drifts)),
        acceleration_peaks=tuple(float(v) for v in np.max(np.abs(run.accelerations), axis=1)),
        acceleration_norms=tuple(float(v) for v in _norm(run.accelerations)),
        base_shear_peak=_peak(run.base_shear), base_shear_norm=float(_norm(run.base_shear).max()),
        displacement_peak=_peak(run.displacements), velocity_peak=_peak(run.velocities),
        force_peak=_peak(run.forces), stroke_peak=_peak(run.strokes),
        power_peak=float(np.max(power)), power_mean=float(np.mean(power)),
        hysteretic_energy=None if run.hysteretic_energy is None else float(np.sum(run.hysteretic_energy)))


def _as_measures(run, index: int) -> RecordMeasures:
    if isinstance(run, ResponseHistory):
        return run.measures()
    if isinstance(run, RecordMeasures):
        return run
    raise InputTypeError(f"run {index} must be a ResponseHistory or RecordMeasures, got {type(run).__name__}",
                         field="controlled")


def _ratio(controlled: float, uncontrolled: float) -> float:
    return controlled / uncontrolled if uncontrolled > 0 else float("nan")


def _record_criteria(run: RecordMeasures, reference: RecordMeasures, heights: np.ndarray,
                     yield_drifts: np.ndarray | None, weight: float) -> dict[str, float]:
    def largest(values, scale) -> float:
        return float(np.max(np.asarray(values) / scale))

    values = {
        "peak_drift": _ratio(largest(run.drift_peaks, heights), largest(reference.drift_peaks, heights)),
        "peak_acceleration": _ratio(max(run.acceleration_peaks), max(reference.acceleration_peaks)),
        "peak_base_shear": _ratio(run.base_shear_peak, reference.base_shear_peak),
        "normed_drift": _ratio(largest(run.drift_norms, heights), largest(reference.drift_norms, heights)),
        "normed_acceleration": _ratio(max(run.acceleration_norms), max(reference.acceleration_norms)),
        "normed_base_shear": _ratio(run.base_shear_norm, reference.base_shear_norm),
        "peak_force": run.force_peak / weight,
        "peak_stroke": _ratio(run.stroke_peak, reference.displacement_peak),
        "peak_power": _ratio(run.power_peak, reference.velocity_peak * weight),
        "total_power": _ratio(run.power_mean, reference.velocity_peak * weight),
    }
    if yield_drifts is not None:
        values["ductility"] = _ratio(largest(run.drift_peaks, yield_drifts),
                                     largest(reference.drift_peaks, yield_drifts))
    if run.hysteretic_energy is not None and reference.hysteretic_energy is not None:
        values["hysteretic_energy"] = _ratio(run.hysteretic_energy, reference.hysteretic_energy)
    return values


def evaluation_criteria(controlled: Sequence[ResponseHistory | RecordMeasures],
                        uncontrolled: Sequence[ResponseHistory | RecordMeasures], *,
                        story_heights, seismic_weight: float, devices: int = 0, sensors: int = 0,
                        controller_states: int = 0, yield_drifts=None) -> dict[str, float]:
    """The benchmark criteria of a control system over a set of records (see the module docstring).

    Parameters
    ----------
    controlled, uncontrolled : sequence of ResponseHistory or RecordMeasures
        The controlled and the uncontrolled runs, one of each per record, in the same order: their
        histories, or the measures of them (:meth:`ResponseHistory.measures`).
    story_heights : array_like
        ``h_i`` (m), one per story.
    seismic_weight : float
        ``W`` (N): the weight of the structure's seismic mass.
    devices, sensors, controller_states : int
        The counts reported as the last three criteria.
    yield_drifts : array_like, optional
        Each story's yield drift (m), for the ductility criterion of a yielding structure.

    Returns
    -------
    dict of str to float
        One value per key of ``CRITERIA`` (``ductility`` and ``hysteretic_energy`` only where
        given), each the largest over the records; a ratio whose uncontrolled value is zero is NaN.

    Raises
    ------
    InputError
        Runs of different counts, stories that do not match ``story_heights``, a weight or height
        that is not positive.

    Examples
    --------
    A controller that halves every response and uses no devices:

    >>> t = np.linspace(0, 1, 101)
    >>> def run(scale):
    ...     wave = scale * np.sin(2 * np.pi * t)[None, :]
    ...     return ResponseHistory(0.01, wave, wave, wave, wave, wave)
    >>> j = evaluation_criteria([run(0.5)], [run(1.0)], story_heights=[3.0], seismic_weight=1e6)
    >>> j["peak_drift"], j["normed_acceleration"], j["peak_force"]
    (0.5, 0.5, 0.0)
    """
    if len(controlled) != len(uncontrolled) or not controlled:
        raise InputError(f"must pair each controlled run with its uncontrolled run, got {len(controlled)} and "
                         f"{len(uncontrolled)}", field="uncontrolled")
    heights = finite_array(story_heights, "story_heights", ndim=1)
    if np.any(heights <= 0):
        raise InputError("must all be > 0", field="story_heights")
    weight = positive(seismic_weight, "seismic_weight")
    yields = None if yield_drifts is None else finite_array(yield_drifts, "yield_drifts", ndim=1)
    measures = [_as_measures(run, k) for k, run in enumerate([*controlled, *uncontrolled])]
    for k, run in enumerate(measures):
        if len(run.drift_peaks) != heights.size:
            raise InputError(f"run {k} has {len(run.drift_peaks)} stories, story_heights {heights.size}",
                             field="drifts")
    per_record = [_record_criteria(run, reference, heights, yields, weight)
                  for run, reference in zip(measures[:len(controlled)], measures[len(controlled):])]
    criteria = {key: float(np.max([values[key] for values in per_record])) for key in CRITERIA if key in per_record[0]}
    criteria.update(devices=float(integer_in(devices, 0, 10**6, "devices")),
                    sensors=float(integer_in(sensors, 0, 10**6, "sensors")),
                    controller_states=float(integer_in(controller_states, 0, 10**6, "controller_states")))
    return criteria
