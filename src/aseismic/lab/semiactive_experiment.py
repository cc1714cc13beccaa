"""The semi-active experiment as a spec on an MR damper rig.

1. **Structure identification** with the damper's force as the second input
   (:func:`~aseismic.lab.damper_structure.identify_structure`, ``force_column``) and the design
   model (:func:`~aseismic.lab.damper_design.design_model`).
2. **Designs**: clipped-optimal controllers (:func:`~aseismic.lab.damper_design.clipped_optimal`),
   each weight r given or calibrated so its peak force under the calibration earthquake is the
   design's (:func:`~aseismic.lab.damper_experiment.calibrate_design`), on the DSP at ``dsp_fs``.
3. **Tests**: an earthquake record played ``speed`` times faster at each amplitude, and broadband
   tests at each rms level whose spectrum rises as ``f^exponent`` (given, or calibrated so the
   uncontrolled rms of one channel is a target at one level,
   :func:`~aseismic.lab.damper_experiment.spectrum_exponent`); each test runs uncontrolled (the
   damper detached), passive-off (0 V), passive-on (V_max) and every design
   (:func:`~aseismic.lab.damper_experiment.run_case`).

``aseismic experiment`` runs it from a config (``examples/experiment/chapter-9.toml``) and reports
one table per test (:func:`semiactive_tables`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from aseismic import _validate
from aseismic.digital import DigitalController
from aseismic.errors import InputError, InputTypeError
from aseismic.excitation import GroundMotion
from aseismic.lab.damper_design import clipped_optimal, design_model
from aseismic.lab.damper_experiment import (
    CHANNELS,
    CaseResult,
    DamperDesign,
    calibrate_design,
    earthquake_drive,
    random_drive,
    run_case,
    spectrum_exponent,
)
from aseismic.lab.damper_rig import DamperRig
from aseismic.lab.damper_structure import identify_structure
from aseismic.lab.experiment import IdentificationPlan
from aseismic.results import Row, StudyResult, Table

__all__ = ["SemiactiveDesign", "SemiactiveResult", "SemiactiveSpec", "run_semiactive_experiment",
           "semiactive_tables"]

PASSIVE = ("Passive-off", "Passive-on")
UNITS = {**{name: ("cm", 0.01) for name in ("x1", "x2", "x3", "d1", "d2", "d3", "x_d")},
         **{name: ("cm/s²", 0.01) for name in ("a1", "a2", "a3")}, "f": ("N", 1.0)}


@dataclasses.dataclass(frozen=True)
class SemiactiveDesign:
    """A clipped-optimal design: ``weights`` on the design model's outputs and exactly one of its
    weight r (``control_weight``, SI) and the peak force (N) r is calibrated to at the calibration
    earthquake (``peak_force``)."""

    name: str
    weights: dict
    control_weight: float | None = None
    peak_force: float | None = None

    def __post_init__(self):
        if (self.control_weight is None) == (self.peak_force is None):
            raise InputError("give one of control_weight and peak_force", field=f"design.{self.name}")
        if not self.weights:
            raise InputError("needs at least one weighted output", field=f"design.{self.name}.weights")


@dataclasses.dataclass(frozen=True)
class SemiactiveSpec:
    """The procedure of the module docstring on ``rig``: its ``identification``, the ``designs``,
    the ``record`` played ``speed`` times faster at each of ``earthquakes`` (amplitudes, 1 = as
    recorded; a design's peak force is calibrated at ``calibration_amplitude``), the broadband tests
    at each of ``random_levels`` (m/s² rms of the bare table) over ``band`` (Hz) for
    ``random_duration`` s drawn with ``seed``, their spectrum's ``exponent`` or the
    ``exponent_target`` it is calibrated to (channel, uncontrolled rms in SI, at level m/s²), and
    the DSP's rate ``dsp_fs`` (Hz)."""

    rig: DamperRig
    identification: IdentificationPlan
    designs: tuple[SemiactiveDesign, ...]
    record: GroundMotion
    speed: float = 5.0
    earthquakes: tuple[float, ...] = (1.0,)
    calibration_amplitude: float = 1.0
    random_levels: tuple[float, ...] = ()
    band: tuple[float, float] = (0.0, 20.0)
    random_duration: float = 200.0
    seed: int = 9
    exponent: float | None = 0.0
    exponent_target: tuple[str, float, float] | None = None
    dsp_fs: float = 1000.0

    def __post_init__(self):
        if not isinstance(self.rig, DamperRig):
            raise InputTypeError(f"must be a damper rig, got {type(self.rig).__name__}", field="rig")
        if not self.identification.force_column:
            raise InputError("must identify with the damper's force as the second input (force_column)",
                             field="identification.force_column")
        if (self.exponent is None) == (self.exponent_target is None):
            raise InputError("give one of exponent and a calibration target", field="random.exponent")
        for amplitude in (*self.earthquakes, self.calibration_amplitude):
            _validate.positive(amplitude, "earthquake.amplitudes")
        for level in self.random_levels:
            _validate.positive(level, "random.levels")
        _validate.positive(self.speed, "earthquake.speed")
        _validate.positive(self.random_duration, "random.duration")
        _validate.positive(self.dsp_fs, "dsp.fs")


@dataclasses.dataclass(frozen=True, eq=False)
class SemiactiveResult:
    """What :func:`run_semiactive_experiment` found: the identification and design model, each
    design's weight and digital controller, the broadband spectrum's exponent and each test's
    cases by test name (``earthquake-<amplitude>``, ``random-<level>``) and case name."""

    spec: SemiactiveSpec
    identification: object
    model: object
    weights: dict[str, float]
    controllers: dict[str, DigitalController]
    exponent: float
    tests: dict[str, dict[str, CaseResult]]


def run_semiactive_experiment(spec: SemiactiveSpec, progress: Callable[[str], None] | None = None
                              ) -> SemiactiveResult:
    """Run ``spec``'s procedure (the module docstring); ``progress`` is told each step as it starts.

    Parameters
    ----------
    spec : SemiactiveSpec
        The experiment.
    progress : callable, optional
        Told each step as it starts.

    Returns
    -------
    SemiactiveResult

    Raises
    ------
    InputTypeError
        ``spec`` is not a SemiactiveSpec.
    InputError
        A design's peak force that no weight reaches (``design.<name>.peak_force``), an exponent
        target no exponent reaches (``target``).

    Examples
    --------
    ``aseismic experiment examples/experiment/chapter-9.toml`` runs the chapter 9 procedure;
    ``tests/workflows/test_experiment.py`` runs a short one.
    """
    if not isinstance(spec, SemiactiveSpec):
        raise InputTypeError(f"must be a SemiactiveSpec, got {type(spec).__name__}", field="spec")
    say = progress or (lambda message: None)
    rig = spec.rig
    say("structure identification (the damper's force as the second input)")
    found = identify_structure(rig, spec.identification)
    model = design_model(found, rig)
    calibration = earthquake_drive(rig, spec.record, speed=spec.speed, amplitude=spec.calibration_amplitude)
    weights, controllers = {}, {}
    for design in spec.designs:
        if design.control_weight is not None:
            weights[design.name] = _validate.positive(design.control_weight, f"design.{design.name}.control_weight")
        else:
            say(f"{design.name}: weight calibrated to its peak force {design.peak_force:g} N")
            weights[design.name], _ = calibrate_design(rig, model, DamperDesign(design.name, design.weights,
                                                                                design.peak_force), calibration)
        controllers[design.name] = DigitalController(clipped_optimal(model, design.weights, weights[design.name]),
                                                     fs=spec.dsp_fs)
    exponent = spec.exponent
    if exponent is None:
        channel, target, level = spec.exponent_target
        exponent = spectrum_exponent(rig, channel=channel, target=target, rms=level, band=spec.band)
    tests = {}
    for amplitude in spec.earthquakes:
        say(f"earthquake at {amplitude:g} of the record")
        drive = earthquake_drive(rig, spec.record, speed=spec.speed, amplitude=amplitude)
        tests[f"earthquake-{amplitude:g}"] = _cases(rig, drive, controllers, transient=True)
    if spec.random_levels:
        unit = random_drive(rig, rms=1.0, band=spec.band, duration=spec.random_duration, exponent=exponent,
                            seed=spec.seed)
        for level in spec.random_levels:
            say(f"broadband at {level:g} m/s² rms")
            tests[f"random-{level:g}"] = _cases(rig, unit * level, controllers, transient=False)
    return SemiactiveResult(spec, found, model, weights, controllers, exponent, tests)


def _cases(rig: DamperRig, drive, controllers, *, transient: bool) -> dict[str, CaseResult]:
    """Every case under ``drive``: uncontrolled, the passive ones and each design."""
    uncontrolled = run_case(rig, drive, None, transient=transient)
    bound = uncontrolled.velocity
    cases = {"Uncontrolled": uncontrolled}
    for name, voltage in zip(PASSIVE, (0.0, rig.v_max)):
        cases[name] = run_case(rig, drive, voltage, transient=transient, velocity_bound=bound)
    for name, control in controllers.items():
        cases[name] = run_case(rig, drive, control, transient=transient, velocity_bound=bound)
    return cases


def semiactive_tables(result: SemiactiveResult) -> StudyResult:
    """One table per test of ``result``: a row per case, the peaks (an earthquake) or rms values (a
    broadband test) of every reported channel in cm, cm/s² and N (none of the damper's uncontrolled:
    it is detached); the weights and the exponent as data.

    Parameters
    ----------
    result : SemiactiveResult
        A run of :func:`run_semiactive_experiment`.

    Returns
    -------
    StudyResult

    Raises
    ------
    InputTypeError
        ``result`` is not a SemiactiveResult.
    """
    if not isinstance(result, SemiactiveResult):
        raise InputTypeError(f"must be a SemiactiveResult, got {type(result).__name__}", field="result")
    columns = [f"{name} ({UNITS[name][0]})" for name in CHANNELS]
    tables = []
    for test, cases in result.tests.items():
        statistic = "peak" if test.startswith("earthquake") else "rms"
        rows = [Row(case, [None if case == "Uncontrolled" and name in ("x_d", "f") else
                           getattr(found, statistic)[name] / UNITS[name][1] for name in CHANNELS],
                    [None] * len(CHANNELS)) for case, found in cases.items()]
        tables.append(Table(test, f"{statistic.capitalize()} responses, {test}", columns, rows))
    data = {"control_weights": result.weights, "random_spectrum_exponent": result.exponent,
            "rig": result.spec.rig.name}
    return StudyResult(name="semiactive-experiment", tables=tables, data=data)
