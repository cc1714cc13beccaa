"""``aseismic experiment CONFIG.toml``: the experimental procedure on a rig of the laboratory.

The config names a rig preset or a rig's TOML file (:mod:`aseismic.lab.rig_file`; any preset is
written as one with ``--write-rig``) and any parameters to change, what to calibrate, the
identification tests and fit, the DSP rate, the loop-gain rule, the broadband test and a list of
``[[design]]`` tables; ``docs/laboratory.md`` has the schema and ``examples/experiment/`` the
chapter 4, 5 and 6 configs. The run writes the tables beside the seed's (4.1 for the bracing; 5.2,
5.3 and 5.5 for the tendons; 6.2 and 6.3 for the mass driver), the checks (``summary.json``), the
identification records (``records.h5``, the layout ``aseismic identify`` reads), the identified
model (``model.h5``), the closed-loop test records (``tests.h5``), each design's digital
controller as C99 (``controllers/``) and the figures.

A damper rig's preset (``chapter-9.toml``) makes it the semi-active experiment
(:mod:`aseismic.lab.semiactive_experiment`): one table per test, the designs' C export.

Without a rig, ``[records]`` names a laboratory's records instead (``docs/laboratory.md`` §4): the
``kind`` of rig, ``[records.identification]`` (the identification tests) and
``[records.closed_loop]`` (the closed-loop tests' logs), each as ``aseismic identify`` takes its
records. The run identifies, designs at the given control weights, checks the analytical loop gains,
exports the controllers and tabulates from the logs; what needs a rig (calibrating it or an
authority, the experimental loop gain, the drives) is refused naming its key, or noted per design.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

from aseismic import _validate
from aseismic._validate import integer_in, non_negative, positive
from aseismic.digital import DspBoard
from aseismic.errors import InputError
from aseismic.excitation import el_centro, load_record
from aseismic.lab.damper_rig import DamperRig
from aseismic.lab.experiment import (
    BroadbandTest,
    DesignSpec,
    EarthquakeTest,
    ExperimentResult,
    ExperimentSpec,
    IdentificationPlan,
    LoopGainRule,
    RollOff,
    run_experiment,
    run_on_records,
)
from aseismic.lab.presets import RIGS, preset, with_parameters
from aseismic.lab.rig_file import read_rig
from aseismic.lab.semiactive_experiment import (
    SemiactiveDesign,
    SemiactiveResult,
    SemiactiveSpec,
    run_semiactive_experiment,
    semiactive_tables,
)
from aseismic.lab.tabulation import RIG_KINDS, tables_need_rig, tabulate
from aseismic.measured import TestRecord
from aseismic.results import StudyResult
from aseismic.signals import GROUND_ACCELERATION, si_unit
from aseismic.workflows.config import Section, read_toml
from aseismic.workflows.records import load_source

__all__ = ["ExperimentSetup", "LabRecords", "c_names", "load", "run", "write"]

DEFAULT_OUTPUT = "aseismic-out/experiment"
_CONFIG_FIELDS = {"uncontrolled": "test.uncontrolled", "drift": "test.drift"}


@dataclasses.dataclass(frozen=True)
class LabRecords:
    """A laboratory's records that stand for the rig (``[records]``): the identification tests and
    the closed-loop tests' logs, each by test name."""

    identification: dict[str, TestRecord]
    closed_loop: dict[str, TestRecord]


@dataclasses.dataclass(frozen=True)
class ExperimentSetup:
    """A resolved config: the experiment, the output directory, whether to write the drives and,
    for an experiment without a rig, the laboratory's records."""

    spec: ExperimentSpec
    directory: Path
    drives: bool = False
    records: LabRecords | None = None


def load(path) -> ExperimentSetup:
    """The experiment a config file describes (errors name the offending key)."""
    root = Section(read_toml(Path(path)), "")
    damper_rig = _damper_rig(root.table.get("rig"), Path(path).parent)
    if damper_rig is not None:
        return _semiactive(root, Path(path), damper_rig)
    if ("rig" in root.table) == ("records" in root.table):
        raise InputError("give one of [rig] (a rig to run on) and [records] (a laboratory's records)", field="rig")
    records, kind = None, None
    if "rig" in root.table:
        rig = _rig(root.section("rig"), Path(path).parent)
        channels = rig.channels
    else:
        rig, (records, kind) = None, _records(root.section("records"), Path(path))
        channels = _recorded_outputs(records.identification)
    calibrate = root.section("calibrate", required=False)
    if rig is None and calibrate.table:
        raise InputError("calibrating needs the rig; the records were taken on it as it was", field="calibrate")
    sensor_gain, table = _sensor_gain(calibrate), _table(calibrate, channels)
    calibrate.done()
    identification_section = root.section("identification", required=False)
    relative_displacements = identification_section.typed("relative_displacements", bool, False)
    identification = _identification(identification_section)
    dsp = root.section("dsp", required=False)
    dsp_fs, board = positive(dsp.get("fs", 1000.0), "dsp.fs"), _board(dsp)
    dsp.done()
    rule = _rule(root.section("loop_gain", required=False))
    test_section = root.section("test", required=False)
    uncontrolled = test_section.typed("uncontrolled", str, "detached")
    drift = test_section.number("drift", 0.0)
    test = _test(test_section)
    earthquake = _earthquake(root.section("earthquake", required=False), Path(path).parent)
    designs = _designs(root.get("design", required=True), channels)
    if rig is None:
        _given_weights(designs)
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    drives = output.typed("drives", bool, False)
    if rig is None and drives:
        raise InputError("writing the drives needs the rig (its table's compensation shapes them)",
                         field="output.drives")
    output.done()
    root.done()
    try:
        spec = ExperimentSpec(rig=rig, identification=identification, designs=designs, dsp_fs=dsp_fs, board=board,
                              rule=rule,
                              test=test, sensor_gain=sensor_gain, table=table, earthquake=earthquake,
                              uncontrolled=uncontrolled, drift=drift, relative_displacements=relative_displacements,
                              kind=kind)
    except InputError as exc:
        fields = {**_CONFIG_FIELDS, "earthquake.channel": _earthquake_channel_key(earthquake)}
        raise exc.with_field(fields.get(exc.field, exc.field)) from None
    return ExperimentSetup(spec, directory, drives, records)


def _board(dsp: Section) -> DspBoard:
    """``[dsp]``'s board: ``input_bits`` and ``output_bits`` (the converters' bits, channel by
    channel; absent: ideal converters) and ``total_delay`` (s, latency plus the hold's T/2; 0)."""
    bits = {name: dsp.typed(name, list) for name in ("input_bits", "output_bits")}
    total_delay = dsp.number("total_delay", 0.0)
    try:
        return DspBoard(**bits, total_delay=total_delay)
    except InputError as exc:
        raise exc.within("dsp") from None


def _damper_rig(table, base: Path) -> DamperRig | None:
    """The damper rig a ``[rig]`` table names (a ``preset`` of :data:`~aseismic.presets.RIGS` or a
    ``file`` that is a damper rig), None for any other rig."""
    if not isinstance(table, dict):
        return None
    file = table.get("file")
    if table.get("preset") in RIGS:
        rig = preset(table["preset"])
    elif isinstance(file, str):
        rig = read_rig(Path(file) if Path(file).is_absolute() else base / file, "rig.file")
    else:
        return None
    return rig if isinstance(rig, DamperRig) else None


def _semiactive(root: Section, path: Path, rig: DamperRig) -> ExperimentSetup:
    """A damper rig's config (``examples/experiment/chapter-9.toml``): ``[rig] preset`` or
    ``file``, ``[identification]`` (the damper's force as the second input), ``[dsp]``,
    ``[earthquake]``, ``[random]``, ``[[design]]`` and ``[output]``."""
    rig_section = root.section("rig")
    rig_section.typed("preset", str)
    rig_section.typed("file", str)
    rig_section.done()
    plan = _identification(root.section("identification", required=False), force_column=True)
    dsp = root.section("dsp", required=False)
    dsp_fs = positive(dsp.get("fs", 1000.0), "dsp.fs")
    dsp.done()
    earthquake = _damper_earthquake(root.section("earthquake"), path.parent)
    random = _damper_random(root.section("random", required=False))
    designs = tuple(_damper_design(Section(table, f"design[{k}]"))
                    for k, table in enumerate(_design_tables(root.get("design", required=True))))
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    output.done()
    root.done()
    return ExperimentSetup(SemiactiveSpec(rig, plan, designs, dsp_fs=dsp_fs, **earthquake, **random), directory)


def _damper_earthquake(section: Section, base: Path) -> dict:
    """``[earthquake]``: ``record``, ``speed``, the ``amplitudes`` tested and the
    ``calibration_amplitude`` the designs' peak forces are calibrated at."""
    source = section.typed("record", str, "el-centro")
    try:
        record = el_centro() if source == "el-centro" else load_record(base / source)
    except InputError as exc:
        raise exc.with_field("earthquake.record") from None
    amplitudes = section.typed("amplitudes", list, [1.0])
    found = dict(record=record, speed=positive(section.get("speed", 5.0), "earthquake.speed"),
                 earthquakes=tuple(positive(value, "earthquake.amplitudes") for value in amplitudes),
                 calibration_amplitude=positive(section.get("calibration_amplitude", max(amplitudes, default=1.0)),
                                                "earthquake.calibration_amplitude"))
    section.done()
    return found


def _damper_random(section: Section) -> dict:
    """``[random]``: the broadband tests' ``levels`` (m/s² rms), ``band``, ``duration``, ``seed`` and
    one of the spectrum's ``exponent`` and ``calibrate = { channel, rms, level }``."""
    levels = section.typed("levels", list, [])
    exponent, target = section.get("exponent"), section.typed("calibrate", dict)
    if exponent is not None and target is not None:
        raise InputError("give one of exponent and calibrate = { channel, rms, level }", field="random")
    if target is not None:
        calibrate = Section(target, "random.calibrate")
        target = (calibrate.typed("channel", str, required=True),
                  positive(calibrate.get("rms", required=True), "random.calibrate.rms"),
                  positive(calibrate.get("level", required=True), "random.calibrate.level"))
        calibrate.done()
    found = dict(random_levels=tuple(positive(value, "random.levels") for value in levels),
                 band=section.band("band", (0.0, 20.0)),
                 random_duration=positive(section.get("duration", 200.0), "random.duration"),
                 seed=integer_in(section.get("seed", 9), 0, 2**31 - 1, "random.seed"),
                 exponent=None if target is not None else section.number("exponent", 0.0), exponent_target=target)
    section.done()
    return found


def _design_tables(tables) -> list:
    if not isinstance(tables, list) or not tables:
        raise InputError("must be one or more [[design]] tables", field="design")
    return tables


def _damper_design(section: Section) -> SemiactiveDesign:
    """A ``[[design]]`` of a damper rig: ``name``, ``weights`` (output = number) and one of
    ``control_weight`` and ``peak_force`` (N)."""
    name = section.typed("name", str, required=True)
    weights = section.table_of_numbers("weights", required=True)
    weight, peak = (None if section.get(key) is None else positive(section.get(key), section.field(key))
                    for key in ("control_weight", "peak_force"))
    section.done()
    try:
        return SemiactiveDesign(name, weights, weight, peak)
    except InputError as exc:
        raise exc.with_field(section.name + exc.field.removeprefix(f"design.{name}")) from None


def _records(section: Section, config: Path) -> tuple[LabRecords, str]:
    """``[records]``: the ``kind`` of rig they were taken on, ``[records.identification]`` and
    ``[records.closed_loop]``, each as ``aseismic identify`` takes its records (``data``, or
    ``[[test]]`` entries; a channel map), read now so that a bad file stops the run before it starts."""
    import aseismic.dissertation.experiments  # noqa: F401  (registers the seed's tables)

    kind = section.typed("kind", str, required=True)
    if kind not in RIG_KINDS:
        raise InputError(f"must be one of {list(RIG_KINDS)}, got {kind!r}", field="records.kind")
    if tables_need_rig(kind):
        raise InputError(f"a {kind} rig's tables compute on the rig itself (its poles, further tests); only a "
                         "bracing rig's come from records alone: give [rig]", field="records.kind")
    found = {key: _recorded(section.section(key), config) for key in ("identification", "closed_loop")}
    section.done()
    return LabRecords(found["identification"], found["closed_loop"]), kind


def _recorded(section: Section, config: Path) -> dict[str, TestRecord]:
    """The records one ``[records.*]`` table names, errors naming its keys."""
    try:
        for key in ("data", "test", "channels", "channel"):  # a mistyped key is named before a missing one
            section.get(key)
        section.done()
        source = load_source(section, config)
        records, _ = source.read(lambda: None)
    except InputError as exc:
        if exc.field and not exc.field.startswith(("tests.", section.name)):
            raise exc.within(section.name) from None
        raise
    return records


def _recorded_outputs(records: dict[str, TestRecord]) -> tuple[str, ...]:
    """The outputs the identification tests recorded (every channel but the excited inputs)."""
    excited = {record.excited for record in records.values()}
    return tuple(dict.fromkeys(name for record in records.values() for name in record.channels
                               if name not in excited))


def _given_weights(designs) -> None:
    """Without a rig every design needs its control weight: an authority is calibrated on the rig."""
    for k, design in enumerate(designs):
        if design.target is not None:
            key = "force_rms" if design.target[0] == "f" else "command_rms"
            raise InputError("calibrating the authority to a controlled rms needs the rig; give control_weight "
                             "(the rig run's summary.json has the weight it found)", field=f"design[{k}].{key}")


def _rig(section: Section, base: Path):
    """``[rig]``: a ``preset`` name or a ``file`` (TOML, :mod:`aseismic.lab.rig_file`, relative to
    the config), and any ``parameters`` to change."""
    name, file = section.typed("preset", str), section.typed("file", str)
    if (name is None) == (file is None):
        raise InputError("give one of preset (a rig preset's name) and file (a rig's TOML file)", field="rig")
    rig = preset(name) if file is None else read_rig(Path(file) if Path(file).is_absolute() else base / file,
                                                       "rig.file")
    parameters = section.typed("parameters", dict, {})
    section.done()
    return with_parameters(rig, parameters)


def _sensor_gain(calibrate: Section):
    table = calibrate.section("sensor_gain", required=False)
    if not table.table:
        table.done()
        return None
    peak_hz = positive(table.get("peak_hz", required=True), "calibrate.sensor_gain.peak_hz")
    peak = integer_in(table.get("peak", required=True), 1, 20, "calibrate.sensor_gain.peak")
    table.done()
    return peak_hz, peak


def _table(calibrate: Section, channels):
    table = calibrate.section("table", required=False)
    if not table.table:
        table.done()
        return None
    output = table.typed("output", str, required=True)
    if output not in channels:
        raise InputError(f"must be a measured channel {list(channels)}, got {output!r}", field="calibrate.table.output")
    rms = positive(table.get("rms", required=True), "calibrate.table.rms")
    table.done()
    return output, rms


def _identification(section: Section, force_column: bool = False) -> IdentificationPlan:
    """``[identification]``; with ``force_column`` (a damper rig) the second input is the damper's
    force ``f``, there is no CSI constraint and ``zeros`` (numerator degrees: a number, or a table
    by input of a number or of output = number) may be given."""
    second = "f" if force_column else "u"
    base = IdentificationPlan(n_poles={GROUND_ACCELERATION: 10, second: 12}, csi=not force_column,
                              force_column=force_column)
    poles = section.typed("poles", dict, base.n_poles)
    if set(poles) != {GROUND_ACCELERATION, second}:
        raise InputError(f"needs poles for {GROUND_ACCELERATION!r} and {second!r} exactly, got {sorted(poles)}",
                         field="identification.poles")
    zeros = section.get("zeros") if force_column else None
    plan = IdentificationPlan(
        fs=positive(section.get("fs", base.fs), "identification.fs"),
        duration=positive(section.get("duration", base.duration), "identification.duration"),
        band=section.band("band", base.band),
        ground_rms=positive(section.get("ground_rms", base.ground_rms), "identification.ground_rms"),
        command_rms=positive(section.get("command_rms", base.command_rms), "identification.command_rms"),
        averages=integer_in(section.get("averages", base.averages), 1, 10**4, "identification.averages"),
        n_poles={name: integer_in(count, 1, 200, f"identification.poles.{name}") for name, count in poles.items()},
        fit_band=section.band("fit_band", base.fit_band),
        order=integer_in(section.get("order", base.order), 1, 200, "identification.order"),
        csi=section.typed("csi", bool, base.csi),
        refit=section.typed("refit", bool, base.refit),
        periodic=section.typed("periodic", bool, base.periodic),
        seed=integer_in(section.get("seed", base.seed), 0, 2**62, "identification.seed"),
        force_column=force_column,
        zeros=None if zeros is None else _zeros(zeros),
    )
    section.done()
    if plan.band[1] >= 0.4 * plan.fs:
        raise InputError(f"must end below the anti-aliasing cutoff 0.4 fs = {0.4 * plan.fs:g} Hz, got {plan.band}",
                         field="identification.band")
    return plan


def _zeros(value) -> int | dict:
    """``identification.zeros``: a degree, or by input a degree or a table of output = degree."""
    if not isinstance(value, dict):
        return integer_in(value, 0, 200, "identification.zeros")
    return {name: integer_in(degree, 0, 200, f"identification.zeros.{name}") if not isinstance(degree, dict) else
            {output: integer_in(number, 0, 200, f"identification.zeros.{name}.{output}")
             for output, number in degree.items()} for name, degree in value.items()}


def _rule(section: Section) -> LoopGainRule:
    base = LoopGainRule()
    rule = LoopGainRule(above_hz=positive(section.get("above_hz", base.above_hz), "loop_gain.above_hz"),
                        limit_db=section.number("limit_db", base.limit_db),
                        rms=positive(section.get("rms", base.rms), "loop_gain.rms"),
                        duration=positive(section.get("duration", base.duration), "loop_gain.duration"),
                        averages=integer_in(section.get("averages", base.averages), 1, 10**4, "loop_gain.averages"))
    section.done()
    return rule


def _test(section: Section) -> BroadbandTest:
    base = BroadbandTest()
    test = BroadbandTest(rms=positive(section.get("rms", base.rms), "test.rms"),
                         band=section.band("band", base.band),
                         channel=section.typed("channel", str, base.channel),
                         period=positive(section.get("period", base.period), "test.period"),
                         settle=non_negative(section.get("settle", base.settle), "test.settle"),
                         seed=integer_in(section.get("seed", base.seed), 0, 2**62, "test.seed"),
                         search_period=positive(section.get("search_period", base.search_period),
                                                "test.search_period"),
                         search_settle=non_negative(section.get("search_settle", base.search_settle),
                                                    "test.search_settle"),
                         search_tolerance=positive(section.get("search_tolerance", base.search_tolerance),
                                                   "test.search_tolerance"))
    section.done()
    return test


def _earthquake(section: Section, base: Path) -> EarthquakeTest | None:
    """``[earthquake]``: ``record`` ("el-centro", the package's, or a file beside the config), the
    ``speed``, its amplitude either set so the uncontrolled peak ``calibrate = { channel, peak }`` is
    reached or given as a fraction of the record's (``amplitude``, with the ``channel`` whose peak is
    reported), ``tail``, ``period``."""
    if not section.table:
        section.done()
        return None
    source = section.typed("record", str, "el-centro")
    try:
        record = el_centro() if source == "el-centro" else load_record(base / source)
    except InputError as exc:
        raise exc.with_field("earthquake.record") from None
    channel, peak, amplitude = _earthquake_level(section)
    base_test = EarthquakeTest(record, channel, 1.0)
    test = EarthquakeTest(record, channel, peak, amplitude=amplitude,
                          speed=positive(section.get("speed", base_test.speed), "earthquake.speed"),
                          tail=non_negative(section.get("tail", base_test.tail), "earthquake.tail"),
                          period=positive(section.get("period", base_test.period), "earthquake.period"))
    section.done()
    return test


def _earthquake_channel_key(test: EarthquakeTest | None) -> str:
    """Where the config named the earthquake's channel: in ``calibrate`` or beside ``amplitude``."""
    return "earthquake.calibrate.channel" if test is not None and test.peak is not None else "earthquake.channel"


def _earthquake_level(section: Section) -> tuple[str, float | None, float | None]:
    """(channel, calibrated peak or None, amplitude or None) from ``calibrate`` or ``amplitude``."""
    amplitude = section.get("amplitude")
    if (amplitude is None) == ("calibrate" not in section.table):
        raise InputError("give one of calibrate = { channel, peak } and amplitude", field="earthquake")
    if amplitude is not None:
        return (section.typed("channel", str, GROUND_ACCELERATION), None,
                positive(amplitude, "earthquake.amplitude"))
    target = section.section("calibrate")
    channel, peak = target.typed("channel", str, required=True), target.get("peak", required=True)
    target.done()
    return channel, positive(peak, "earthquake.calibrate.peak"), None


def _rolloff(section: Section) -> RollOff | None:
    if not section.table:
        section.done()
        return None
    rolloff = RollOff(positive(section.get("corner_hz", required=True), section.field("corner_hz")),
                      positive(section.get("gain", required=True), section.field("gain")))
    section.done()
    return rolloff


def _ground_filter(section: Section) -> tuple[float, float] | None:
    """A design's Kanai–Tajimi filter ``{ omega_g = rad/s, zeta_g }``."""
    if not section.table:
        section.done()
        return None
    found = (positive(section.get("omega_g", required=True), section.field("omega_g")),
             positive(section.get("zeta_g", required=True), section.field("zeta_g")))
    section.done()
    return found


def _weights(section: Section) -> dict:
    """A design's ``weights``: output name = number, or a name for a combination of outputs =
    { output = coefficient, ... } (an interstory drift: ``d2 = { x2 = 1.0, x1 = -1.0 }``)."""
    table = section.typed("weights", dict, required=True)
    weights = {}
    for name, value in table.items():
        field = f"{section.field('weights')}.{name}"
        if isinstance(value, dict):
            weights[name] = {output: _validate.finite_number(coefficient, f"{field}.{output}")
                             for output, coefficient in value.items()}
        else:
            weights[name] = _validate.finite_number(value, field)
    return weights


def _designs(tables, channels) -> tuple[DesignSpec, ...]:
    designs, names = [], set()
    for k, table in enumerate(_design_tables(tables)):
        section = Section(table, f"design[{k}]")
        name = section.typed("name", str, required=True)
        if name in names:
            raise InputError(f"names {name!r} twice", field=f"design[{k}].name")
        names.add(name)
        weights = _weights(section)
        measurements = section.names("measurements", list(channels), choices=(*channels, GROUND_ACCELERATION))
        noise_ratio = positive(section.get("noise_ratio", 50.0), section.field("noise_ratio"))
        weight = section.get("control_weight")
        targets = [(key, channel) for key, channel in (("force_rms", "f"), ("command_rms", "u"))
                   if section.get(key) is not None]
        if len(targets) > 1:
            raise InputError("give one of force_rms and command_rms", field=f"design[{k}]")
        target = [(channel, positive(section.get(key), section.field(key))) for key, channel in targets]
        rolloff = _rolloff(section.section("rolloff", required=False))
        ground_filter = _ground_filter(section.section("ground_filter", required=False))
        section.done()
        try:
            designs.append(DesignSpec(name, weights, tuple(measurements), noise_ratio,
                                      None if weight is None else positive(weight, f"design[{k}].control_weight"),
                                      target[0] if target else None, rolloff, ground_filter))
        except InputError as exc:
            raise exc.with_field(f"design[{k}]") if exc.field == f"design.{name}" else exc from None
    return tuple(designs)


def run(setup: ExperimentSetup, progress=None) -> tuple[ExperimentResult, StudyResult]:
    """The experiment, on its rig or on its laboratory's records, and the tables registered for its
    kind of rig (:mod:`aseismic.lab.tabulation`: the seed's layouts, :mod:`aseismic.dissertation.experiments`)."""
    import aseismic.dissertation.experiments  # noqa: F401  (registers the seed's tables)

    if isinstance(setup.spec, SemiactiveSpec):
        found = run_semiactive_experiment(setup.spec, progress)
        return found, semiactive_tables(found)
    if setup.records is None:
        found = run_experiment(setup.spec, progress)
    else:
        found = run_on_records(setup.spec, setup.records.identification, setup.records.closed_loop, progress)
    return found, tabulate(found)


def write(found: ExperimentResult, result: StudyResult, directory, drives: bool = False) -> list[Path]:
    """The study's outputs, with the records, the identified model and each design's digital
    controller as C99 (``controllers/<name>.h`` and ``.c``, :func:`aseismic.digital.export_c`);
    with ``drives`` every test's drive signal as ``drives/<test>.txt`` for a real table controller
    (:func:`aseismic.io.write_drive`)."""
    from aseismic.digital import export_c
    from aseismic.io import write_drive, write_model, write_tests
    from aseismic.report import write_result

    def extra(staging: Path) -> list[Path]:
        if isinstance(found, SemiactiveResult):
            return [path for control, name in zip(found.controllers.values(), c_names(list(found.controllers)))
                    for path in export_c(control, name, staging / "controllers")]
        signals = [write_drive(staging / "drives" / f"{name}.txt", drive)
                   for name, drive in found.drives.items()] if drives else []
        exports = [path for design, name in zip(found.designs, c_names([d.spec.name for d in found.designs]))
                   for path in export_c(design.digital, name, staging / "controllers")]
        return [write_tests(staging / "records.h5", list(found.records.values())),
                write_model(staging / "model.h5", found.identification.reduced),
                write_tests(staging / "tests.h5", _closed_loop_records(found)), *exports, *signals]

    return write_result(result, directory, extra=extra)


def c_names(names: list[str]) -> list[str]:
    """Each design's name as a C identifier for its exported controller: lower case, every other
    character an underscore, ``design_`` before a leading digit, a number after a repeat.

    Parameters
    ----------
    names : list of str
        The designs' names.

    Returns
    -------
    list of str

    Examples
    --------
    >>> c_names(["Controller A", "controller-a", "5"])
    ['controller_a', 'controller_a_2', 'design_5']
    """
    found: list[str] = []
    for name in names:
        stem = re.sub(r"[^0-9a-z_]", "_", name.lower()) or "design"
        stem = f"design_{stem}" if stem[0].isdigit() else stem
        unique, count = stem, 1
        while unique in found:
            count += 1
            unique = f"{stem}_{count}"
        found.append(unique)
    return found


def _closed_loop_records(found: ExperimentResult) -> list[TestRecord]:
    """The closed-loop tests as lab records, by the names of their logs
    (:meth:`~aseismic.lab.experiment.ExperimentResult.closed_loop_runs`): the measured channels (SI)
    and the command, at the DSP rate."""
    records = []
    for name, run in found.closed_loop_runs().items():
        channels = {**run.measured, "u": run.u}
        units = {key: {"unit": "V" if key == "u" else si_unit(key)} for key in channels if key == "u" or si_unit(key)}
        records.append(TestRecord(name, run.fs, GROUND_ACCELERATION, channels, units))
    return records
