"""The experimental procedure on a rig, end to end: calibration, identification, design, loop gain,
the digital controller and the closed-loop tests.

1. **Calibrate** the rig where its numbers are not known (:mod:`aseismic.lab.calibrate`).
2. **Identification tests**, one per input (:func:`~aseismic.lab.records.identification_test`),
   H1 estimates with a Hanning window and M averages, column fits, stacking, balanced reduction
   and refit (:func:`~aseismic.identify.identify_linear`): the design model is made from the
   rig's records only.
3. **Designs**: H2/LQG from the identified model (weights on named outputs, the measurements, the
   noise ratio, optionally a roll-off of the control effort above a corner). A design's authority
   is its control weight r, given or calibrated so a controlled rms on the rig (the force, the
   command) reaches a printed value, searched only among designs whose analytical loop gain meets
   the −5 dB rule (:func:`rule_limit`). With ``relative_displacements`` the design model also has
   the floors' displacements relative to the ground, derived from its accelerations
   (:func:`~aseismic.identify.displacements.relative_displacements`); a design that measures the
   ground acceleration reads the model's ground input.
4. **Loop-gain check**: analytical (identified model) and experimental (the digital controller on
   the rig, :func:`~aseismic.digital.experimental_loop_gain`); a design that fails the rule is
   reported and not run.
5. **Digital controller**: Tustin at the DSP's rate, the board's converters and latency
   (:class:`~aseismic.digital.DspBoard`, the spec's ``board``).
6. **Closed-loop tests** on the rig (:func:`~aseismic.lab.closed_loop.rig_test`), softened by
   ``drift`` since its identification: uncontrolled (the actuator out, or in place with u = 0, as
   for a mass driver), zeroed control (attached, u = 0) and each design, under one table drive
   whose level is set by one measured rms of the uncontrolled test; optionally an earthquake test
   (:class:`EarthquakeTest`), its amplitude set by one uncontrolled peak.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.design.analysis import LoopGain, loop_gain
from aseismic.design.authority import AuthorityMatch, match_authority
from aseismic.design.h2 import H2Problem, h2_design
from aseismic.digital import DigitalController, DspBoard, LoopGainTest, experimental_loop_gain
from aseismic.errors import DesignError, InputError, InputTypeError, SimulationError
from aseismic.excitation import GroundMotion, band_limited_white_noise, kanai_tajimi
from aseismic.identify.displacements import relative_displacements
from aseismic.identify.linear import CsiOption, LinearIdentification, identify_linear
from aseismic.lab.calibrate import Calibration, calibrate_sensor_gain, calibrate_table
from aseismic.lab.closed_loop import RigRun, logged_run, rig_test
from aseismic.lab.records import identification_drive, identification_test
from aseismic.lab.rig import FULL_SCALE_V, Rig
from aseismic.linear_systems import matrices
from aseismic.measure.transfer import FrequencyResponse, estimate_transfer
from aseismic.measured import Drive, TestRecord
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["BroadbandTest", "DesignOutcome", "DesignSpec", "EarthquakeTest", "ExperimentResult", "ExperimentSpec",
           "IdentificationPlan", "LoopGainRule", "RollOff", "broadband_drive", "broadband_test", "calibrate_rig",
           "design_controller", "design_model", "digital_controller", "earthquake_tests", "identification_records",
           "identify_records", "progress_steps", "run_experiment", "run_on_records", "rule_limit"]

UNCONTROLLED_LOG, ZEROED_LOG, EARTHQUAKE_LOG = "uncontrolled", "zeroed-control", "earthquake-"
"""The closed-loop tests' log names: the uncontrolled and zeroed-control tests, the prefix of an
earthquake test's (``earthquake-Uncontrolled``, ``earthquake-<design>``); a design's log is its name."""

SEARCH_PERIOD_S = 10.0
"""The drive period of the authority search's runs (the final test runs the full period)."""


@dataclasses.dataclass(frozen=True)
class IdentificationPlan:
    """The identification tests and fit: records of ``duration`` s at ``fs``, noise over ``band`` of
    ``ground_rms`` (m/s², the bare table's acceleration) and ``command_rms`` (V); ``averages`` for H1;
    ``n_poles`` per input column (``zeros``: numerator degrees as :func:`~aseismic.identify.identify_linear`
    takes them, default n_poles − 1), the fit ``fit_band``, the reduced ``order``, the CSI constraint;
    ``force_column``: the semi-active identification (seed 2.2.2), the ground test with the actuator
    detached (f = 0) and the second column measured from the force ring, f → outputs (the command
    only drives the actuator standing in the device's place; no CSI constraint applies); ``refit``:
    the final nonlinear refit of the reduced model to the measured responses (False: the balanced
    reduction as it is, a quicker and rougher model); ``periodic``: the records are the rig's
    steady-state periodic responses (False: each test starts with the rig at rest, its start-up
    transient in the record, as on a real rig)."""

    fs: float = 512.0
    duration: float = 200.0
    band: tuple[float, float] = (0.0, 100.0)
    ground_rms: float = 1.0
    command_rms: float = 0.01
    averages: int = 20
    n_poles: dict = dataclasses.field(default_factory=lambda: {GROUND_ACCELERATION: 10, "u": 12})
    fit_band: tuple[float, float] = (1.0, 60.0)
    order: int = 14
    csi: bool = True
    seed: int = 1
    force_column: bool = False
    zeros: int | dict | None = None
    refit: bool = True
    periodic: bool = True

    def __post_init__(self):
        if self.csi and self.force_column:
            raise InputError("must be False with force_column: f → outputs has no command → force zeros",
                             field="identification.csi")
        if not isinstance(self.periodic, bool):
            raise InputError(f"must be true or false, got {self.periodic!r}", field="identification.periodic")
        if not self.periodic and self.band[0] <= 0:
            raise InputError(f"must start above 0 Hz for tests from rest (periodic = false), got {list(self.band)}: "
                             "a table's displacement command of a noise reaching 0 Hz wanders without bound",
                             field="identification.band")


@dataclasses.dataclass(frozen=True)
class RollOff:
    """A roll-off of the control effort (loop shaping in the H2 weights): the command is also
    penalized through a second-order Butterworth high-pass at ``corner_hz``, ``gain`` times the
    constant weight, so above the corner the effort costs (1 + gain²) times more."""

    corner_hz: float
    gain: float

    def __post_init__(self):
        _validate.positive(self.corner_hz, "rolloff.corner_hz")
        _validate.positive(self.gain, "rolloff.gain")

    def weighting(self) -> ct.StateSpace:
        omega = 2.0 * np.pi * self.corner_hz
        return ct.tf([self.gain, 0.0, 0.0], [1.0, math.sqrt(2.0) * omega, omega**2])


@dataclasses.dataclass(frozen=True)
class DesignSpec:
    """One H2/LQG design: ``weights`` on outputs of the identified model, its ``measurements``
    (default: every output the identification recorded), the noise ratio γ, an optional
    :class:`RollOff`, an optional Kanai–Tajimi ``ground_filter`` (ω_g in rad/s, ζ_g) shaping the
    design's ground acceleration (white without one); the authority r is ``control_weight`` or,
    with ``target`` (a channel and an rms, SI: the force ``f`` in N, the command ``u`` in V),
    calibrated so the controlled test on the rig reaches it (see :func:`run_experiment`)."""

    name: str
    weights: dict
    measurements: tuple[str, ...] | None = None
    noise_ratio: float = 50.0
    control_weight: float | None = None
    target: tuple[str, float] | None = None
    rolloff: RollOff | None = None
    ground_filter: tuple[float, float] | None = None

    def __post_init__(self):
        if (self.control_weight is None) == (self.target is None):
            raise InputError("give exactly one of control_weight and a calibration target", field=f"design.{self.name}")


@dataclasses.dataclass(frozen=True)
class LoopGainRule:
    """The seed's acceptance: the loop gain below ``limit_db`` above ``above_hz`` (L576, L1249); the
    experimental check drives the command with ``rms`` V of noise for ``duration`` s."""

    above_hz: float = 50.0
    limit_db: float = -5.0
    rms: float = 0.005
    duration: float = 64.0
    averages: int = 16


@dataclasses.dataclass(frozen=True)
class BroadbandTest:
    """The closed-loop test: a flat random-phase multisine over ``band`` whose measured ``channel``
    (default the table acceleration) in the uncontrolled test has ``rms`` (SI); one ``period`` (s)
    after ``settle`` s. The authority search runs ``search_period`` s after ``search_settle`` s and
    stops within ``search_tolerance`` (relative) of its target."""

    rms: float = 0.922
    band: tuple[float, float] = (0.0, 100.0)
    channel: str = GROUND_ACCELERATION
    period: float = 40.0
    settle: float = 5.0
    seed: int = 11
    analog_oversample: int = 5
    search_period: float = SEARCH_PERIOD_S
    search_settle: float = 2.0
    search_tolerance: float = 1e-4


@dataclasses.dataclass(frozen=True)
class EarthquakeTest:
    """A transient test: ``record`` played ``speed`` times faster on the table (through the bare
    table's compensation), its amplitude scaled so the uncontrolled test's peak ``channel`` is
    ``peak`` (SI), or by the given ``amplitude`` (uncalibrated: ``peak`` None); run from rest for the
    record plus ``tail`` s, the drive padded with zeros to ``period`` s so the rig is at rest when it
    starts."""

    record: GroundMotion
    channel: str
    peak: float | None
    speed: float = 5.0
    tail: float = 3.0
    period: float = 60.0
    amplitude: float | None = None

    def __post_init__(self):
        if (self.peak is None) == (self.amplitude is None):
            raise InputError("give exactly one of a calibration peak and an amplitude", field="earthquake.peak")
        if self.peak is not None:
            _validate.positive(self.peak, "earthquake.peak")
        else:
            _validate.positive(self.amplitude, "earthquake.amplitude")
        _validate.positive(self.speed, "earthquake.speed")
        _validate.non_negative(self.tail, "earthquake.tail")
        played = self.record.duration / self.speed + self.tail
        if _validate.positive(self.period, "earthquake.period") < played + 10.0:
            raise InputError(f"must exceed the run ({played:.3g} s) by 10 s, for the rig to come to rest",
                             field="earthquake.period")


@dataclasses.dataclass(frozen=True)
class ExperimentSpec:
    """A rig, what to calibrate (``sensor_gain``: (peak Hz, peak number from 1); ``table``:
    (output, rms in SI)), the identification, the designs, the DSP rate, the loop-gain rule, the
    broadband test, an optional earthquake test, what the uncontrolled case is (``detached``:
    the actuator out; ``zeroed``: in place with u = 0), ``drift`` (the fraction by which the rig's
    structure has softened between the identification and the closed-loop tests, see
    :meth:`~aseismic.lab.rig.Rig.softened`) and whether the design model gets the floors' relative
    displacements ``x1``–``x3`` (``relative_displacements``).

    With ``rig`` None the experiment runs on a laboratory's records (:func:`run_on_records`) and
    ``kind`` names the kind of rig they were taken on (``"bracing"``, ``"tendons"``,
    ``"mass-driver"``: what picks the tables, :mod:`aseismic.lab.tabulation`); with a rig its kind
    is the rig's."""

    rig: Rig | None
    identification: IdentificationPlan = IdentificationPlan()
    designs: tuple[DesignSpec, ...] = ()
    dsp_fs: float = 1000.0
    rule: LoopGainRule = LoopGainRule()
    test: BroadbandTest = BroadbandTest()
    sensor_gain: tuple[float, int] | None = None
    table: tuple[str, float] | None = None
    earthquake: EarthquakeTest | None = None
    uncontrolled: str = "detached"
    drift: float = 0.0
    relative_displacements: bool = False
    kind: str | None = None
    board: DspBoard = DspBoard()

    def __post_init__(self):
        if not isinstance(self.board, DspBoard):
            raise InputTypeError(f"must be a DspBoard, got {type(self.board).__name__}", field="board")
        if not 0.0 <= _validate.finite_number(self.drift, "drift") < 0.5:
            raise InputError(f"must be in [0, 0.5), got {self.drift:g}", field="drift")
        if self.uncontrolled not in ("detached", "zeroed"):
            raise InputError(f"must be 'detached' or 'zeroed', got {self.uncontrolled!r}", field="uncontrolled")
        if (self.rig is None) == (self.kind is None):
            raise InputError("give a rig, or no rig and the kind of rig the records were taken on", field="kind")
        if self.rig is None:
            return
        if not isinstance(self.rig, Rig):
            raise InputTypeError(f"must be a Rig or None, got {type(self.rig).__name__}", field="rig")
        measured = sorted(self.rig.sensors)
        if self.test.channel not in measured:
            raise InputError(f"must be a measured channel {measured}, got {self.test.channel!r}", field="test.channel")
        if self.earthquake is not None and self.earthquake.channel not in measured:
            raise InputError(f"must be a measured channel {measured}, got {self.earthquake.channel!r}",
                             field="earthquake.channel")

    @property
    def analog_fs(self) -> float:
        """The fine rate (Hz) that stands for the rig's analog signals in the broadband tests."""
        return self.test.analog_oversample * self.dsp_fs

    @property
    def period_samples(self) -> int:
        """Samples of one drive period at :attr:`analog_fs`."""
        return int(round(_validate.positive(self.test.period, "test.period") * self.analog_fs))


@dataclasses.dataclass(frozen=True, eq=False)
class DesignOutcome:
    """A design: the weight used and how it was set (``authority``: the calibration search, None for
    a given weight), the controller (continuous and digital), the loop gains, whether it passed the
    rule, and its closed-loop run (None when it failed the rule)."""

    spec: DesignSpec
    control_weight: float
    authority: AuthorityMatch | None
    rule_weight: float | None
    controller: ct.StateSpace
    digital: DigitalController
    analytical: LoopGain
    experimental: LoopGainTest | None
    passed: bool
    run: RigRun | None
    note: str = ""


@dataclasses.dataclass(frozen=True, eq=False)
class ExperimentResult:
    """What :func:`run_experiment` (on a rig) or :func:`run_on_records` (``rig``, ``drive_scale``
    None: on a laboratory's records, no calibrations or drives) found."""

    rig: Rig | None
    calibrations: tuple[Calibration, ...]
    records: dict[str, TestRecord]
    identification: LinearIdentification
    uncontrolled: RigRun
    zeroed: RigRun
    designs: tuple[DesignOutcome, ...]
    drive_scale: float | None
    earthquake: dict[str, RigRun] | None = None
    earthquake_scale: float | None = None
    test_rig: Rig | None = None
    model: ct.StateSpace | None = None
    spec: ExperimentSpec | None = None  # what was run
    drives: dict[str, Drive] = dataclasses.field(default_factory=dict)
    """Every test's drive signal by test name (the identification tests', ``broadband``,
    ``earthquake``), as a real table or actuator controller would play it."""

    @property
    def rig_name(self) -> str:
        """The rig's name, or ``"records"`` for an experiment on a laboratory's records."""
        return "records" if self.rig is None else self.rig.name

    def closed_loop_runs(self) -> dict[str, RigRun]:
        """Every closed-loop test by the name its log carries (:data:`UNCONTROLLED_LOG`,
        :data:`ZEROED_LOG`, each design's name that ran, ``earthquake-<run>``), the names
        :func:`run_on_records` reads the logs by."""
        runs = {UNCONTROLLED_LOG: self.uncontrolled, ZEROED_LOG: self.zeroed}
        runs |= {design.spec.name: design.run for design in self.designs if design.run is not None}
        return runs | {f"{EARTHQUAKE_LOG}{label}": run for label, run in (self.earthquake or {}).items()}

    @property
    def tested(self) -> Rig | None:
        """The rig the closed-loop tests ran on (softened by the spec's drift)."""
        return self.test_rig if self.test_rig is not None else self.rig

    @property
    def design_model(self) -> ct.StateSpace:
        """The model the designs came from: the identified one, with any derived outputs."""
        return self.model if self.model is not None else self.identification.reduced


def progress_steps(spec: ExperimentSpec) -> int:
    """How many steps :func:`run_experiment` tells ``progress`` at most (a design that fails the
    loop-gain rule skips its closed-loop test)."""
    calibrations = (spec.sensor_gain is not None) + (spec.table is not None)
    per_design = [2 + (design.target is not None) for design in spec.designs]
    return calibrations + 3 + sum(per_design) + (spec.earthquake is not None)


def run_experiment(spec: ExperimentSpec, progress: Callable[[str], None] | None = None) -> ExperimentResult:
    """Run the procedure of the module docstring; ``progress`` is told each step as it starts."""
    say = progress or (lambda message: None)
    rig, calibrations = calibrate_rig(spec, say)
    say("identification tests")
    records = identification_records(rig, spec.identification)
    say("identification: H1, fits, stacking, reduction")
    identified = identify_records(records, spec.identification)
    model = design_model(identified.reduced, {name: sensor.gain for name, sensor in rig.sensors.items()}, spec)
    tested = rig.softened(spec.drift) if spec.drift else rig
    say("uncontrolled and zeroed-control tests")
    drive, analog_fs, scale = broadband_drive(tested, spec)
    zeroed = broadband_test(tested, drive, analog_fs, spec, attached=True)
    uncontrolled = zeroed if spec.uncontrolled == "zeroed" else broadband_test(tested, drive, analog_fs, spec,
                                                                                 attached=False)
    outcomes = []
    for design in spec.designs:
        say(f"design {design.name}")
        outcomes.append(_design(tested, model, design, spec, drive, analog_fs, say))
    earthquake, earthquake_scale = None, None
    drives = {**identification_drives(rig, spec.identification),
              "broadband": Drive("broadband", "table displacement command", "m", analog_fs, drive)}
    if spec.earthquake is not None:
        say("earthquake tests")
        earthquake, earthquake_scale = earthquake_tests(tested, spec, outcomes)
        drives["earthquake"] = Drive("earthquake", "table displacement command", "m", analog_fs,
                                     earthquake_drive(tested, spec) * earthquake_scale)
    return ExperimentResult(rig, tuple(calibrations), records, identified, uncontrolled, zeroed, tuple(outcomes),
                            scale, earthquake, earthquake_scale, tested if spec.drift else None,
                            None if model is identified.reduced else model, spec, drives)


NEEDS_A_RIG = "experimental loop gain not measured: it needs the rig"


def run_on_records(spec: ExperimentSpec, identification: dict[str, TestRecord], logs: dict[str, TestRecord],
                   progress: Callable[[str], None] | None = None) -> ExperimentResult:
    """The procedure on a laboratory's records instead of a rig: the identification from its
    identification tests, the designs (each at its given control weight), their analytical loop
    gains and digital controllers, and the closed-loop tests from their logs.

    What needs a rig is not done: calibrating it, calibrating an authority to a controlled rms,
    the experimental loop gain (each design's note says so) and the drives. A design that meets the
    rule and has no log is reported without a run, its note naming the log it lacks.

    Parameters
    ----------
    spec : ExperimentSpec
        With ``rig`` None and its ``kind``; every design with a ``control_weight``. Its test's
        ``period`` (s) and the DSP's rate say over how many samples a log's rms is taken.
    identification : dict of str to TestRecord
        The identification tests, one per excited input (``xg_dd`` and ``u``; with
        ``force_column``, ``xg_dd`` and ``f``), by any names; in the units the controller reads
        (the lab's records: volts). With ``relative_displacements`` each floor accelerometer's
        calibration gives its ``sensor_sensitivity`` (V per m/s²).
    logs : dict of str to TestRecord
        The closed-loop tests by the names of :meth:`ExperimentResult.closed_loop_runs`: the
        measured channels in SI and the command ``u`` (V), at the DSP's rate.
    progress : callable, optional
        Told each step as it starts.

    Returns
    -------
    ExperimentResult
        With ``rig`` and ``drive_scale`` None, no calibrations and no drives.

    Raises
    ------
    InputError
        On ``rig`` when ``spec`` has one; ``design.<name>`` for a design without a control weight;
        ``records.identification`` for a missing or repeated excited input, or a missing
        sensitivity; ``records.closed_loop`` for a missing uncontrolled or zeroed-control log, or a
        log at another rate than the DSP's.

    Examples
    --------
    ``docs/laboratory.md`` §4 (*An experiment without a rig*) runs it through ``aseismic experiment``.
    """
    if spec.rig is not None:
        raise InputError("must be None: the experiment runs on records, not on a rig", field="rig")
    say = progress or (lambda message: None)
    records = _by_excited(identification, spec.identification)
    period = spec.period_samples // spec.test.analog_oversample
    uncontrolled, zeroed = (logged_run(_log(logs, name, spec), period) for name in (UNCONTROLLED_LOG, ZEROED_LOG))
    say("identification: H1, fits, stacking, reduction")
    identified = identify_records(records, spec.identification)
    gains = _sensitivities(records, identified.reduced, spec)
    model = design_model(identified.reduced, gains, spec)
    outcomes = []
    for design in spec.designs:
        say(f"design {design.name}")
        outcomes.append(_logged_design(model, design, spec, logs, period))
    earthquake = None
    if spec.earthquake is not None:
        length = int(round(spec.earthquake.period * spec.analog_fs)) // spec.test.analog_oversample
        names = ["Uncontrolled", *(outcome.spec.name for outcome in outcomes if outcome.run is not None)]
        earthquake = {name: logged_run(_log(logs, f"{EARTHQUAKE_LOG}{name}", spec), length) for name in names}
    return ExperimentResult(None, (), records, identified, uncontrolled, zeroed, tuple(outcomes), None, earthquake,
                            model=None if model is identified.reduced else model, spec=spec)


def _by_excited(records: dict[str, TestRecord], plan: IdentificationPlan) -> dict[str, TestRecord]:
    """The identification tests by their excited input, which must be the plan's two."""
    expected = [GROUND_ACCELERATION, "f" if plan.force_column else "u"]
    found: dict[str, TestRecord] = {}
    for record in records.values():
        if record.excited in found:
            raise InputError(f"tests {found[record.excited].name!r} and {record.name!r} both excite "
                             f"{record.excited!r}; give one per input", field="records.identification")
        found[record.excited] = record
    if sorted(found) != sorted(expected):
        described = {record.name: record.excited for record in records.values()}
        raise InputError(f"needs one test exciting each of {expected}; the tests excite {described}",
                         field="records.identification")
    return {name: found[name] for name in expected}


def _sensitivities(records: dict[str, TestRecord], model: ct.StateSpace, spec: ExperimentSpec) -> dict[str, float]:
    """Each floor accelerometer's sensitivity (V per m/s²) from the records' calibration, where the
    relative displacements need it."""
    if not spec.relative_displacements:
        return {}
    gains = {}
    for name in _floor_accelerations(model):
        found = [record.calibration.get(name, {}).get("sensor_sensitivity") for record in records.values()]
        found = [value for value in found if isinstance(value, (int, float))]
        if not found:
            raise InputError(f"relative_displacements needs {name!r}'s sensor_sensitivity (V per m/s²) in the "
                             "records' calibration", field="records.identification")
        gains[name] = float(found[0])
    return gains


def _floor_accelerations(model: ct.StateSpace) -> list[str]:
    """The model's floor accelerations ``a1``, ``a2``, … (not ``a_m``)."""
    return [name for name in model.output_labels if name[:1] == "a" and name[1:].isdigit()]


def _log(logs: dict[str, TestRecord], name: str, spec: ExperimentSpec) -> TestRecord:
    if name not in logs:
        raise InputError(f"has no closed-loop log {name!r} (it has {sorted(logs)})", field="records.closed_loop")
    if abs(logs[name].fs - spec.dsp_fs) > 1e-9 * spec.dsp_fs:
        raise InputError(f"log {name!r} is at {logs[name].fs:g} Hz, the DSP at {spec.dsp_fs:g} Hz (dsp.fs)",
                         field="records.closed_loop")
    return logs[name]


def _logged_design(model, design: DesignSpec, spec: ExperimentSpec, logs, period: int) -> DesignOutcome:
    """A design at its given weight, its run from its log (none when it fails the rule or has none)."""
    if design.control_weight is None:
        raise InputError("calibrating the authority to a controlled rms needs the rig; give control_weight",
                         field=f"design.{design.name}")
    weight = _validate.positive(design.control_weight, f"design.{design.name}.control_weight")
    controller, digital, analytical, passed = _designed(model, design, weight, spec)
    if not passed:
        return DesignOutcome(design, weight, None, None, controller, digital, analytical, None, False, None,
                             f"fails the loop-gain rule: not run; {NEEDS_A_RIG}")
    if design.name not in logs:
        return DesignOutcome(design, weight, None, None, controller, digital, analytical, None, True, None,
                             f"no closed-loop log {design.name!r} in the records: not tabulated; {NEEDS_A_RIG}")
    return DesignOutcome(design, weight, None, None, controller, digital, analytical, None, True,
                         logged_run(_log(logs, design.name, spec), period), NEEDS_A_RIG)


def design_model(identified: ct.StateSpace, gains: dict[str, float], spec: ExperimentSpec) -> ct.StateSpace:
    """The identified model with what the designs need beyond its outputs: with
    ``spec.relative_displacements`` the floors' displacements relative to the ground (m) from its
    acceleration outputs (in their sensors' volts, ``gains``: V per SI unit by channel), and, for a
    design that measures it, the ground acceleration, the model's own input."""
    model = identified
    if spec.relative_displacements:
        floors = _floor_accelerations(model)
        model = relative_displacements(model, {f"x{name[1:]}": (name, 1.0 / gains[name]) for name in floors})
    measured = {name for design in spec.designs for name in (design.measurements or ())}
    if GROUND_ACCELERATION in measured and GROUND_ACCELERATION not in model.output_labels:
        ground = np.array(list(model.input_labels)) == GROUND_ACCELERATION
        model = ct.ss(model.A, model.B, np.vstack([model.C, np.zeros(model.nstates)]),
                      np.vstack([model.D, ground.astype(float)]), inputs=list(model.input_labels),
                      outputs=[*model.output_labels, GROUND_ACCELERATION], states=list(model.state_labels),
                      name=model.name)
    return model


def calibrate_rig(spec: ExperimentSpec, progress: Callable[[str], None] | None = None) -> tuple[Rig, list[Calibration]]:
    """Step 1: ``spec.rig`` with what ``spec`` calibrates set, and the calibrations; ``progress``
    is called with a message before each calibration."""
    say = progress or (lambda message: None)
    rig, found = spec.rig, []
    if spec.sensor_gain is not None:
        say("calibration: position-sensor gain")
        peak_hz, number = spec.sensor_gain
        rig, calibration = calibrate_sensor_gain(rig, peak_hz, number - 1)
        found.append(calibration)
    if spec.table is not None:
        say("calibration: shake table")
        output, rms = spec.table
        rig, calibration = calibrate_table(rig, output, rms, spec.test.rms, _test_lines(spec))
        found.append(calibration)
    return rig, found


def identification_records(rig: Rig, plan: IdentificationPlan) -> dict[str, TestRecord]:
    """Step 2: one identification test per input, by input name (``xg_dd`` and ``u``, or with
    ``plan.force_column`` ``xg_dd`` and ``f``)."""
    common = dict(band=plan.band, duration=plan.duration, fs=plan.fs, periodic=plan.periodic)
    command = identification_test(rig, "u", rms=plan.command_rms, seed=plan.seed + 1, **common)
    if not plan.force_column:
        return {GROUND_ACCELERATION: identification_test(rig, GROUND_ACCELERATION, rms=plan.ground_rms,
                                                         seed=plan.seed, **common), "u": command}
    outputs = [name for name in rig.channels if name != "f"]
    force = TestRecord("f-test", command.fs, "f", {name: command[name] for name in ("f", *outputs)})
    return {GROUND_ACCELERATION: identification_test(rig, GROUND_ACCELERATION, rms=plan.ground_rms, seed=plan.seed,
                                                     outputs=outputs, attached=False, **common), "f": force}


def identification_drives(rig: Rig, plan: IdentificationPlan) -> dict[str, Drive]:
    """What the identification tests of :func:`identification_records` play, by test name: the
    table's displacement command of the ground test and the actuator's command of the command test
    (:func:`~aseismic.lab.records.identification_drive`)."""
    common = dict(band=plan.band, duration=plan.duration, fs=plan.fs, periodic=plan.periodic)
    drives = [identification_drive(rig, GROUND_ACCELERATION, rms=plan.ground_rms, seed=plan.seed, **common),
              identification_drive(rig, "u", rms=plan.command_rms, seed=plan.seed + 1, **common)]
    return {drive.test: drive for drive in drives}


def identify_records(records: dict[str, TestRecord], plan: IdentificationPlan) -> LinearIdentification:
    """Step 2: H1 estimates of every recorded output, column fits (CSI on u → f), stacking, balanced
    reduction and refit."""
    command = "f" if plan.force_column else "u"
    outputs = [name for name in records[command].channels if name != command]
    if plan.csi and "f" not in outputs:
        raise InputError(f"needs a recorded force 'f' (the records hold {outputs})", field="identification.csi")
    measured: dict[str, FrequencyResponse] = {name: estimate_transfer(record, outputs, averages=plan.averages)
                                              for name, record in records.items()}
    if plan.force_column:
        # The leakage model (identify.leakage) takes the excited input's spectrum as flat across a
        # few lines; a measured force is not (it has the structure's notches): fitted as it reads.
        measured["f"] = dataclasses.replace(measured["f"], window=None)
    csi = CsiOption("f", ("u",)) if plan.csi else None
    return identify_linear(measured, dict(plan.n_poles), plan.order, zeros=plan.zeros, band=plan.fit_band, csi=csi,
                           refit=plan.refit)


def _test_lines(spec: ExperimentSpec) -> np.ndarray:
    """The spectral lines of the broadband test's drive."""
    lines = np.fft.rfftfreq(spec.period_samples, 1.0 / spec.analog_fs)
    low, high = spec.test.band
    return lines[(lines > 0) & (lines >= low) & (lines <= high)]


def broadband_drive(rig: Rig, spec: ExperimentSpec) -> tuple[np.ndarray, float, float]:
    """The table command of the broadband test, its rate, and the factor from a unit-rms flat
    acceleration to it: the level at which the uncontrolled test measures the test's rms."""
    fine = spec.analog_fs
    flat = band_limited_white_noise((spec.period_samples - 1) / fine, 1.0 / fine, 1.0, spec.test.band,
                                    spec.test.seed, flat=True).acceleration
    drive = rig.drive(flat, fine)
    probe = rig_test(rig, drive, fine, fs=spec.dsp_fs, attached=spec.uncontrolled == "zeroed", settle=0.0,
                     seed=spec.test.seed)
    scale = spec.test.rms / probe.rms[spec.test.channel]
    return drive * scale, fine, scale


def broadband_test(rig, drive, analog_fs, spec, attached, controller=None) -> RigRun:
    """Step 6: one broadband test of the rig with ``spec.test``'s settling and seed."""
    return rig_test(rig, drive, analog_fs, fs=spec.dsp_fs, attached=attached, controller=controller,
                    settle=spec.test.settle, seed=spec.test.seed)


def design_controller(model: ct.StateSpace, design: DesignSpec, control_weight: float) -> ct.StateSpace:
    """The continuous H2/LQG controller of ``design`` at weight r on the identified ``model``."""
    measurements = design.measurements or [name for name in model.output_labels]
    regulated, weighting = dict(design.weights), None
    if design.rolloff is not None:
        regulated["u_rolloff"] = {"u": math.sqrt(control_weight)}
        weighting = ct.append(ct.ss([], [], [], np.eye(len(design.weights))), ct.ss(design.rolloff.weighting()))
        weighting = ct.ss(*matrices(weighting), inputs=list(regulated),
                          outputs=list(regulated))
    ground = None if design.ground_filter is None else kanai_tajimi(*design.ground_filter)
    problem = H2Problem(model, control="u", disturbance=GROUND_ACCELERATION, measurements=list(measurements),
                        regulated=regulated, control_weight=control_weight, output_weighting=weighting,
                        disturbance_filter=ground,
                        relative_weight=math.sqrt(design.noise_ratio))
    return h2_design(problem).controller


def digital_controller(controller: ct.StateSpace, spec: ExperimentSpec) -> DigitalController:
    """``controller`` as the DSP of ``spec`` runs it: Tustin at ``spec.dsp_fs``, the board's A/D and
    D/A converters (±10 V) and its latency at that rate."""
    adc, dac = spec.board.converters(dict.fromkeys(controller.input_labels, FULL_SCALE_V), {"u": FULL_SCALE_V})
    return DigitalController(controller, fs=spec.dsp_fs, adc=adc, dac=dac, latency=spec.board.latency(spec.dsp_fs))


def _loop_grid(spec: ExperimentSpec) -> np.ndarray:
    return np.linspace(0.25, spec.dsp_fs / 2, 2000)


def rule_limit(model: ct.StateSpace, design: DesignSpec, spec: ExperimentSpec,
               start: float = 1e12, stop: float = 1e-3) -> float:
    """The smallest control weight r (most authority) whose analytical loop gain meets the rule,
    by bisection in log r between ``start`` (must meet it) and ``stop``."""
    grid = _loop_grid(spec)

    def meets(weight):
        gain = loop_gain(model, design_controller(model, design, weight), grid)
        return gain.rolls_off(spec.rule.above_hz, spec.rule.limit_db)

    if not meets(start):
        raise DesignError(f"even r = {start:g} fails the loop-gain rule", field=f"design.{design.name}")
    if meets(stop):
        return stop
    high, low = math.log(start), math.log(stop)
    while high - low > 1e-3:
        middle = 0.5 * (high + low)
        high, low = (middle, low) if meets(math.exp(middle)) else (high, middle)
    return math.exp(high)


def _design(rig, model, design: DesignSpec, spec: ExperimentSpec, drive, analog_fs, say) -> DesignOutcome:
    authority, limit, note = None, None, ""
    if design.control_weight is not None:
        weight = _validate.positive(design.control_weight, f"design.{design.name}.control_weight")
    else:
        limit = rule_limit(model, design, spec)
        say(f"design {design.name}: authority search (rule limit r = {limit:.3g})")
        authority, weight, note = _calibrate_authority(rig, model, design, spec, analog_fs, limit)
    controller, digital, analytical, passed = _designed(model, design, weight, spec)
    experimental, unmeasured = _experimental_loop_gain(rig, digital, spec)
    note = "; ".join(part for part in (note, unmeasured) if part)
    if not passed:
        return DesignOutcome(design, weight, authority, limit, controller, digital, analytical, experimental, False,
                             None, "; ".join(part for part in ("fails the loop-gain rule: not run", note) if part))
    say(f"design {design.name}: closed-loop test")
    run = broadband_test(rig, drive, analog_fs, spec, attached=True, controller=digital)
    return DesignOutcome(design, weight, authority, limit, controller, digital, analytical, experimental, True, run,
                         note)


def _designed(model, design: DesignSpec, weight: float, spec: ExperimentSpec):
    """The controller at ``weight``, its digital form, its analytical loop gain and whether that
    meets the rule."""
    controller = design_controller(model, design, weight)
    analytical = loop_gain(model, controller, _loop_grid(spec))
    passed = analytical.rolls_off(spec.rule.above_hz, spec.rule.limit_db)
    return controller, digital_controller(controller, spec), analytical, passed


def _calibrate_authority(rig, model, design, spec, analog_fs, limit):
    """r such that the controlled rms of ``design.target``'s channel on the rig is its value, among
    weights that meet the rule (r ≥ ``limit``); if none reaches it, the rule's limit, with a note."""
    channel, target = design.target
    target = _validate.positive(target, f"design.{design.name}.target")
    short = dataclasses.replace(spec, test=dataclasses.replace(spec.test, settle=spec.test.search_settle,
                                                               period=spec.test.search_period))
    search_drive, _, _ = broadband_drive(rig, short)

    def force(weight):
        try:
            run = broadband_test(rig, search_drive, analog_fs, short, attached=True,
                       controller=digital_controller(design_controller(model, design, weight), spec))
        except SimulationError:
            return None
        return None if run.events else run.rms[channel]

    try:
        match = _match_from_above(force, target, limit, spec.test.search_tolerance)
    except DesignError as exc:
        return None, limit, (f"the target rms {channel} {target:g} is not reached among designs that meet the "
                             f"loop-gain rule ({exc.message}); the design at the rule's limit is used")
    if not match.reached:
        return match, limit, (f"the target rms {channel} {target:g} is not reached before instability; the design "
                              "at the rule's limit is used")
    return match, match.weight, ""


def _match_from_above(force, target, limit, tolerance, tries=3) -> AuthorityMatch:
    """match_authority from 1e3 × the rule's limit down to it, starting 1e3 times higher (up to
    ``tries`` times) where the design there already exceeds the target (the rule binds far below)."""
    start = 1e3 * limit
    for _ in range(tries - 1):
        try:
            return match_authority(force, target, start=start, stop=limit, relative_tolerance=tolerance)
        except DesignError as exc:
            if exc.field != "start":
                raise
        start *= 1e3
    return match_authority(force, target, start=start, stop=limit, relative_tolerance=tolerance)


def _experimental_loop_gain(rig: Rig, digital: DigitalController,
                            spec: ExperimentSpec) -> tuple[LoopGainTest | None, str]:
    """The seed's loop-gain test on the rig (L637–639): the command driven by noise, the table held
    fixed as in the command's identification test."""
    plant = rig.plant(attached=True, table_locked=True)
    names = list(digital.inputs)
    column = plant[names, "u"]
    gains = np.array([rig.sensors[name].gain for name in names])[:, None]
    volts = ct.ss(column.A, column.B, gains * np.asarray(column.C), gains * np.asarray(column.D),
                  inputs=["u"], outputs=names)
    try:
        return experimental_loop_gain(volts, digital, rms=spec.rule.rms, duration=spec.rule.duration,
                                      oversample=spec.test.analog_oversample, averages=spec.rule.averages,
                                      seed=spec.test.seed), ""
    except SimulationError as exc:
        return None, f"experimental loop gain not measured: {exc.message}"
    except InputError as exc:
        if "no power" not in exc.message:
            raise
        return None, (f"experimental loop gain not measured: the controller's output to {spec.rule.rms:g} V rms of "
                      "command noise stays within one D/A step (raise loop_gain.rms)")


def earthquake_tests(rig: Rig, spec: ExperimentSpec, designs) -> tuple[dict[str, RigRun], float]:
    """The earthquake test: uncontrolled and every design that passed the rule, by name, and the
    record's amplitude factor (the uncontrolled peak of ``spec.earthquake.channel`` set to its
    target)."""
    test = spec.earthquake
    fine = spec.analog_fs
    played = test.record.time_compressed(test.speed)
    drive = earthquake_drive(rig, spec)
    common = dict(fs=spec.dsp_fs, settle=0.0, duration=played.duration + test.tail, seed=spec.test.seed)
    attached = spec.uncontrolled == "zeroed"
    if test.peak is None:
        scale = test.amplitude
    else:
        probe = rig_test(rig, drive, fine, attached=attached, **common)
        scale = test.peak / probe.peak[test.channel]
    drive = drive * scale
    runs = {"Uncontrolled": rig_test(rig, drive, fine, attached=attached, **common)}
    for outcome in designs:
        if outcome.passed:
            runs[outcome.spec.name] = rig_test(rig, drive, fine, attached=True, controller=outcome.digital, **common)
    return runs, scale


def earthquake_drive(rig: Rig, spec: ExperimentSpec) -> np.ndarray:
    """The table's displacement command (m, at ``spec.analog_fs``) that plays ``spec.earthquake``'s
    record at its speed on the bare table, at the record's own amplitude, padded to its period."""
    test = spec.earthquake
    fine = spec.analog_fs
    time = np.arange(int(round(test.period * fine))) / fine
    return rig.drive(test.record.time_compressed(test.speed).at(time), fine)
