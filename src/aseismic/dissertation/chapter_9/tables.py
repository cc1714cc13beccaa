"""Seed Tables 9.3–9.7: the MR damper experiment on the virtual laboratory (ch. 9).

On the chapter 9 rig (:func:`~aseismic.dissertation.chapter_9.rig.notre_dame_damper`): the structure identified
from its records (:func:`~aseismic.lab.damper_structure.identify_structure`, 6 states), the four
clipped-optimal designs of Table 9.2 on it (:mod:`aseismic.lab.damper_design`; A weights x3,
B–D ẍa3), each weight r calibrated to its peak force (about the rest value: the force ring reads no
static preload) at 120 % El Centro (Table 9.3), run on the rig's compiled loop at the DSP's 1 kHz;
El Centro at 5× speed at 80 % and 120 % (Tables 9.3–9.4)
and broadband 0–20 Hz at 0.06, 0.13 and 0.20 g rms (Tables 9.5–9.7), against uncontrolled (the
damper detached; run at 50 % and scaled ×2 as the seed did, and at 100 % beside), passive-off
(0 V) and passive-on (2.25 V); and, beside the seed's columns, both passive cases with the seed's
other printed damper, Table 7.2's, in Table 9.1's place (:data:`PRINTED_ALTERNATIVE`).

**The random tests' level.** Table 9.5's uncontrolled x3 (0.467 cm at 0.20 g) is below a flat
0–20 Hz spectrum's (0.674 cm on this rig, whose table interaction already damps the first mode;
1.68 cm on the chapter 8 model). The seed's uncontrolled accelerations say which number to move:
ẍa2 (576 cm/s²) is below ẍa1 and ẍa3 (1020, 999), the signature of the second mode (17.5 Hz, its
shape small at floor 2), where a flat acceleration spectrum makes the first mode dominate (623 <
774 < 955 cm/s² here) — more energy near 20 Hz than near 6 Hz, not a wider band (a band beyond
20 Hz would lower every floor alike). So the table's acceleration density rises as ``f^p`` over
0–20 Hz, and ``p`` is the one calibrated number, pinned by Table 9.5's uncontrolled x3 (p ≈ 1.5,
between flat acceleration and flat velocity; in the 200 s records it gives ẍa1 664 < ẍa3 785,
ẍa2 562 the lowest) and kept for every level and case.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from aseismic import _validate
from aseismic.digital import DigitalController
from aseismic.dissertation.acceptance import reduction_band
from aseismic.dissertation.chapter_7_8.dampers import DAMPERS
from aseismic.dissertation.chapter_9 import table_9_1
from aseismic.dissertation.chapter_9.experiment import identification_plan
from aseismic.dissertation.chapter_9.rig import SOURCES, notre_dame_damper
from aseismic.dissertation.study import result_name, shared
from aseismic.errors import InputError
from aseismic.excitation import el_centro
from aseismic.lab.damper_design import clipped_optimal, design_model
from aseismic.lab.damper_experiment import (
    CaseResult,
    DamperDesign,
    calibrate_design,
    earthquake_drive,
    integrated_model_check,
    random_drive,
    run_case,
    spectrum_exponent,
)
from aseismic.lab.damper_structure import identify_structure
from aseismic.provenance import provenance
from aseismic.results import Row, StudyResult, Table
from aseismic.units import CM, G

__all__ = ["ALTERNATIVE_DAMPER", "COLUMNS", "DESIGNS", "Options", "PRINTED_ALTERNATIVE", "ROWS", "SEED_COLUMNS",
           "TABLES", "experiment", "run", "run_tables", "study_result"]

SEED_COLUMNS = ["Uncontrolled", "Passive-off", "Passive-on", "Clipped-opt. A", "Clipped-opt. B", "Clipped-opt. C",
                "Clipped-opt. D"]
ALTERNATIVE_DAMPER = "table-7.2"
PRINTED_ALTERNATIVE = {"Passive-off, Table 7.2": "Passive-off", "Passive-on, Table 7.2": "Passive-on"}
"""The passive cases with the seed's other printed damper, Table 7.2's (section 7.4), in the rig's
place of Table 9.1's (issue 21, finding 3: the seed's passive columns ask for a stronger 0 V damper
than Table 9.1 prints), each beside the seed's passive column it stands for."""
COLUMNS = [*SEED_COLUMNS, *PRINTED_ALTERNATIVE]
ROWS = {**{f"x{i}": f"x{i} (cm)" for i in (1, 2, 3)}, **{f"d{i}": f"d{i} (cm)" for i in (1, 2, 3)},
        **{f"a{i}": f"ẍa{i} (cm/s²)" for i in (1, 2, 3)}, "x_d": "x_d (cm)", "f": "f (N)"}
UNIT = {name: (1.0 if name == "f" else CM) for name in ROWS}
OMEGA_1 = 2 * math.pi * 5.88
"""rad/s: the first mode; A weights x3 by ω1⁴, which makes it alike to ẍa3 in that mode (ẍ ≈ ω1² x), so
the four weights r are comparable."""
DESIGNS = (DamperDesign("Clipped-opt. A", {"x3": OMEGA_1**4}, 696.0),
           DamperDesign("Clipped-opt. B", {"a3": 1.0}, 668.0),
           DamperDesign("Clipped-opt. C", {"a3": 1.0}, 769.0),
           DamperDesign("Clipped-opt. D", {"a3": 1.0}, 754.0))
EARTHQUAKES = {"9.3": 1.2, "9.4": 0.8}
RANDOM = {"9.5": 0.20, "9.6": 0.13, "9.7": 0.06}
BAND = (0.0, 20.0)
VALIDATION_S = 40.0
"""s of the integrated model's validation test (0.20 g rms, controller A; Figs. 9.10–9.11)."""
REDUCED = ("x3", "d1", "d2", "d3")
"""The rows whose reductions the acceptance judges: x3 and the largest drift (every story's drift, since
which story drifts most can change between cases)."""
REDUCTION_POINTS = 10.0
PREDICTED_PERCENT = 25.0
"""The acceptance's band for a passive peak, and for every predicted cell it names no band for."""
UNCONTROLLED_X3 = 0.467 * CM  # Table 9.5, the one number the random tests' spectrum is calibrated to
TITLES = {"9.3": "Peak Responses due to the 120% El Centro Earthquake",
          "9.4": "Peak Responses due to the 80% El Centro Earthquake",
          "9.5": "RMS Responses due to the High-Amplitude Random Excitation (0.20 g rms)",
          "9.6": "RMS Responses due to the Medium-Amplitude Random Excitation (0.13 g rms)",
          "9.7": "RMS Responses due to the Low-Amplitude Random Excitation (0.06 g rms)"}
TABLES = tuple(TITLES)
# The seed's tables (experiments.md §5.8), for comparison only: rows as ROWS, columns as SEED_COLUMNS.
_ = None
SEED = {
    "9.3": [[0.710, 0.236, 0.126, 0.127, 0.157, 0.153, 0.151], [1.068, 0.362, 0.312, 0.229, 0.264, 0.215, 0.213],
            [1.249, 0.436, 0.420, 0.318, 0.335, 0.283, 0.280], [0.710, 0.236, 0.126, 0.127, 0.157, 0.153, 0.151],
            [0.362, 0.167, 0.196, 0.139, 0.139, 0.124, 0.123], [0.205, 0.106, 0.110, 0.092, 0.081, 0.089, 0.087],
            [879, 666, 920, 711, 874, 936, 957], [1110, 714, 808, 642, 673, 932, 859],
            [1500, 804, 897, 786, 653, 766, 748], [_, 0.214, 0.095, 0.112, 0.133, 0.129, 0.133],
            [_, 258, 1030, 696, 668, 769, 754]],
    "9.4": [[0.473, 0.119, 0.074, 0.084, 0.087, 0.087, 0.089], [0.712, 0.197, 0.196, 0.157, 0.148, 0.134, 0.136],
            [0.833, 0.240, 0.267, 0.213, 0.192, 0.183, 0.184], [0.473, 0.119, 0.074, 0.084, 0.087, 0.087, 0.089],
            [0.241, 0.099, 0.132, 0.086, 0.085, 0.076, 0.077], [0.137, 0.067, 0.083, 0.066, 0.060, 0.060, 0.059],
            [586, 388, 595, 462, 542, 647, 657], [740, 481, 546, 457, 579, 739, 759],
            [1000, 500, 594, 482, 521, 538, 545], [_, 0.112, 0.049, 0.063, 0.071, 0.070, 0.071],
            [_, 224, 768, 537, 580, 615, 630]],
    "9.5": [[0.250, 0.070, 0.027, 0.036, 0.036, 0.038, 0.038], [0.382, 0.112, 0.070, 0.066, 0.065, 0.066, 0.066],
            [0.467, 0.139, 0.103, 0.091, 0.088, 0.089, 0.089], [0.250, 0.070, 0.027, 0.036, 0.036, 0.037, 0.038],
            [0.156, 0.048, 0.049, 0.039, 0.036, 0.036, 0.036], [0.123, 0.035, 0.036, 0.031, 0.027, 0.029, 0.029],
            [1020, 274, 226, 228, 209, 228, 225], [576, 184, 178, 159, 153, 179, 176],
            [999, 292, 292, 250, 223, 244, 241], [_, 0.066, 0.020, 0.033, 0.032, 0.034, 0.034],
            [_, 112, 311, 219, 209, 223, 220]],
    "9.6": [[0.164, 0.036, 0.018, 0.022, 0.022, 0.023, 0.023], [0.248, 0.059, 0.049, 0.043, 0.043, 0.043, 0.044],
            [0.304, 0.077, 0.073, 0.062, 0.060, 0.061, 0.061], [0.163, 0.036, 0.018, 0.022, 0.022, 0.023, 0.023],
            [0.101, 0.028, 0.035, 0.028, 0.026, 0.027, 0.027], [0.080, 0.022, 0.026, 0.022, 0.020, 0.021, 0.021],
            [663, 168, 162, 154, 149, 161, 161], [374, 112, 134, 115, 113, 127, 126],
            [649, 176, 208, 174, 162, 172, 172], [_, 0.031, 0.010, 0.018, 0.019, 0.020, 0.020],
            [_, 105, 237, 174, 161, 171, 170]],
    "9.7": [[0.075, 0.013, 0.009, 0.009, 0.010, 0.010, 0.010], [0.115, 0.026, 0.026, 0.024, 0.023, 0.023, 0.023],
            [0.140, 0.035, 0.037, 0.034, 0.033, 0.033, 0.033], [0.075, 0.013, 0.009, 0.009, 0.010, 0.010, 0.010],
            [0.047, 0.016, 0.020, 0.017, 0.016, 0.017, 0.017], [0.037, 0.012, 0.014, 0.012, 0.012, 0.012, 0.012],
            [306, 88.3, 114, 102, 102, 105, 105], [173, 68.3, 88.1, 78.3, 76.8, 78.4, 78.7],
            [300, 92.5, 113, 102, 95.6, 96.8, 96.9], [_, 0.017, 0.007, 0.010, 0.012, 0.014, 0.014],
            [_, 85.0, 140, 121, 111, 113, 113]],
}


@dataclass(frozen=True)
class Options:
    """``random_duration``: the broadband records (s; the seed's 200 s); ``seed``: their draw."""

    random_duration: float = 200.0
    seed: int = 9

    def __post_init__(self):
        _validate.positive(self.random_duration, "random_duration")
        _validate.integer_in(self.seed, 0, 2**31 - 1, "seed")


@dataclass(frozen=True, eq=False)
class Chapter9:
    """What one run computes: the rig (and ``alternative``, the rig with Table 7.2's damper for the
    :data:`PRINTED_ALTERNATIVE` columns), the identification and design model, each design's
    calibrated weight and controller (``shortfalls``: the peak force, N, of each design whose printed
    one is beyond reach, :func:`~aseismic.lab.damper_experiment.calibrate_design`), the random
    spectrum's exponent, the integrated model's check against the rig
    (:func:`~aseismic.lab.damper_experiment.integrated_model_check`, Figs. 9.10–9.11), every case's
    results by table (with the uncontrolled run at 100 % under ``"Uncontrolled (100 %)"``; filled
    per group of tables as they are asked for, :func:`results`) and timings (s)."""

    rig: object
    identification: object
    model: object
    weights: dict
    controllers: dict
    exponent: float
    options: Options
    validation: dict
    alternative: object
    shortfalls: dict
    results: dict = dataclasses.field(default_factory=dict)
    seconds: dict = dataclasses.field(default_factory=dict)


def _say(progress):
    return progress or (lambda message: None)


def experiment(options: Options = Options(), progress: Callable | None = None, tables=TABLES) -> Chapter9:
    """The chapter 9 procedure once per options within a process, its runs for ``tables`` done
    (the identification and designs first; ``progress`` is told each step as it starts).

    Parameters
    ----------
    options : Options
        The broadband records' length and draw.
    progress : callable, optional
        Told each step as it starts.
    tables : sequence of str
        The tables (of :data:`TABLES`) whose runs are done before returning.

    Returns
    -------
    Chapter9
        The same object for equal ``options`` within a process.

    Raises
    ------
    InputError
        ``options`` is not an :class:`Options`.
    """
    if not isinstance(options, Options):
        raise InputError(f"must be chapter_9.Options, got {type(options).__name__}", field="options")
    found = _designed(options, progress=progress)
    for number in tables:
        results(found, number, _say(progress))
    return found


@shared
def _designed(options: Options, progress: Callable | None = None) -> Chapter9:
    """The identification and the designs (no table's runs yet), once per ``options``."""
    clock, say = time.perf_counter(), _say(progress)
    rig = notre_dame_damper()
    say("structure identification (0-50 Hz, 6 + 6 -> 6 states)")
    found = identify_structure(rig, identification_plan())
    model = design_model(found, rig)
    drive = earthquake_drive(rig, el_centro(), speed=5.0, amplitude=EARTHQUAKES["9.3"])
    weights, controllers, shortfalls = {}, {}, {}
    for design in DESIGNS:
        say(f"{design.name}: weight calibrated to its peak force {design.peak_force:g} N at 120 % El Centro")
        weights[design.name], match = calibrate_design(rig, model, design, drive)
        if not match.reached:
            shortfalls[design.name] = match.value
        controllers[design.name] = DigitalController(clipped_optimal(model, design.weights, weights[design.name]),
                                                     fs=1000.0)
    exponent = spectrum_exponent(rig, channel="x3", target=UNCONTROLLED_X3, rms=RANDOM["9.5"] * G, band=BAND)
    say("integrated model (structure + device identified in place) against the rig under controller A")
    _, _, fit, _ = table_9_1.identification(table_9_1.Options())
    drive = random_drive(rig, rms=RANDOM["9.5"] * G, band=BAND, duration=VALIDATION_S, exponent=exponent,
                         seed=options.seed + 1)
    # The model's force is the ring's, about the rest value: the identified device without its
    # accumulator offset (x0 = 0, chapter 8's translation of coordinates, L2432).
    device = dataclasses.replace(fit.model, x0=0.0)
    validation = integrated_model_check(rig, model, device, controllers["Clipped-opt. A"], drive)
    alternative = dataclasses.replace(rig, damper=DAMPERS[ALTERNATIVE_DAMPER])
    return Chapter9(rig, found, model, weights, controllers, exponent, options, validation, alternative, shortfalls,
                    seconds={"identification_and_designs": time.perf_counter() - clock})


def results(found: Chapter9, number: str, progress: Callable | None = None) -> dict[str, CaseResult]:
    """Every case's run for Table ``number`` (computed once: the earthquake tables together, the
    random tables together, which share one drive)."""
    if number not in TABLES:
        raise InputError(f"must be one of {list(TABLES)}, got {number!r}", field="table")
    if number not in found.results:
        clock, say = time.perf_counter(), _say(progress)
        group = "earthquakes" if number in EARTHQUAKES else "random"
        found.results.update(_earthquakes(found, say) if group == "earthquakes" else _random(found, say))
        found.seconds[group] = time.perf_counter() - clock
    return found.results[number]


def _earthquakes(found: Chapter9, say) -> dict:
    runs = {}
    for number, level in EARTHQUAKES.items():
        say(f"Table {number}: El Centro at {100 * level:g} %")
        runs[number] = _cases(found, earthquake_drive(found.rig, el_centro(), speed=5.0, amplitude=level),
                              transient=True,
                              half=earthquake_drive(found.rig, el_centro(), speed=5.0, amplitude=level / 2))
    return runs


def _random(found: Chapter9, say) -> dict:
    duration = found.options.random_duration
    unit = random_drive(found.rig, rms=1.0, band=BAND, duration=duration, exponent=found.exponent,
                        seed=found.options.seed)
    runs = {}
    for number, level in RANDOM.items():
        say(f"Table {number}: broadband 0-20 Hz at {level:g} g rms, {duration:g} s")
        drive = unit * level * G
        runs[number] = _cases(found, drive, transient=False, half=drive / 2)
    return runs


def _cases(found: Chapter9, drive, *, transient: bool, half) -> dict[str, CaseResult]:
    """Every column's run under ``drive``; uncontrolled from the ``half`` drive scaled ×2, and at 100 %."""
    rig, other = found.rig, found.alternative
    full = run_case(rig, drive, None, transient=transient)
    halved = run_case(rig, half, None, transient=transient)
    bound = full.velocity
    runs = {"Uncontrolled": dataclasses.replace(halved, peak={k: 2 * v for k, v in halved.peak.items()},
                                                rms={k: 2 * v for k, v in halved.rms.items()}),
            "Uncontrolled (100 %)": full,
            "Passive-off": run_case(rig, drive, 0.0, transient=transient, velocity_bound=bound),
            "Passive-on": run_case(rig, drive, rig.v_max, transient=transient, velocity_bound=bound),
            "Passive-off, Table 7.2": run_case(other, drive, 0.0, transient=transient, velocity_bound=bound),
            "Passive-on, Table 7.2": run_case(other, drive, other.v_max, transient=transient, velocity_bound=bound)}
    for name, control in found.controllers.items():
        runs[name] = run_case(rig, drive, control, transient=transient, velocity_bound=bound)
    return runs


def run_tables(names, options: Options = Options(), progress=None) -> StudyResult:
    """The tables ``names`` (of :data:`TABLES`) from the one experiment per ``options``."""
    return study_result(experiment(options, progress, tables=tuple(names)), result_name("9", names),
                        tables=tuple(names))


def run(options: Options = Options(), progress=None) -> StudyResult:
    """Tables 9.3–9.7 from one experiment."""
    return run_tables(TABLES, options, progress)


def study_result(found: Chapter9, name: str, tables=TABLES) -> StudyResult:
    """The tables ``tables`` of ``found``, its checks and provenance."""
    return StudyResult(
        name=name,
        tables=[_table(found, number) for number in tables],
        data=checks(found, tables),
        provenance=provenance(None, rig=found.rig.name, control_weights=found.weights,
                              random_spectrum_exponent=found.exponent, seconds=found.seconds),
    )


def _statistic(number: str) -> str:
    return "peak" if number in EARTHQUAKES else "rms"


def values(found: Chapter9, number: str, column: str) -> list[float | None]:
    """One column of Table ``number`` in the seed's units (blank x_d and f uncontrolled)."""
    run = results(found, number)[column]
    stats = getattr(run, _statistic(number))
    return [None if column.startswith("Uncontrolled") and name in ("x_d", "f") else stats[name] / UNIT[name]
            for name in ROWS]


def _seed_column(column: str) -> int:
    """The seed's column ``column`` stands for (an alternative's: the passive case it runs)."""
    return SEED_COLUMNS.index(PRINTED_ALTERNATIVE.get(column, column))


def _table(found: Chapter9, number: str) -> Table:
    seed = SEED[number]
    rows = []
    for i, (name, label) in enumerate(ROWS.items()):
        ours = [values(found, number, column)[i] for column in COLUMNS]
        printed = [seed[i][_seed_column(column)] for column in COLUMNS]
        rows.append(Row(label, ours, printed, tolerance=_tolerance(number, name, printed),
                        note=_note(found, number, name)))
    return Table(number, TITLES[number], COLUMNS, rows)


def _tolerance(number: str, name: str, printed: list[float | None]) -> list[float | None]:
    """Each column's stated tolerance for the row ``name`` (scheme of :mod:`~aseismic.dissertation.acceptance`),
    from issue 11's acceptance: the uncontrolled peaks within 15 % (taken for the random tests' too;
    Table 9.5's x3 is calibrated, 1 %); the passive peaks of x3, the drifts and ẍa3 within 25 %; the
    controlled x3 and drift reductions within ±10 points (in the random tests every case's), read on
    the seed's uncontrolled value (``printed[0]``); each design's peak force at 120 % within 5 % (its
    calibration); every other predicted cell within 25 %, the widest the acceptance states."""
    earthquake = number in EARTHQUAKES
    tolerances = []
    for column, seed in zip(COLUMNS, printed):
        controlled = column.startswith("Clipped-opt.")
        if column == "Uncontrolled":
            tolerances.append(1.0 if (number, name) == ("9.5", "x3") else 15.0)
        elif name in REDUCED and (controlled or not earthquake):
            tolerances.append(reduction_band(REDUCTION_POINTS, printed[0], seed))
        elif controlled and number == "9.3" and name == "f":
            tolerances.append(5.0)
        else:
            tolerances.append(PREDICTED_PERCENT)
    return tolerances


def _note(found: Chapter9, number: str, name: str) -> str | None:
    if number == "9.5" and name == "x3":
        return "uncontrolled calibrated: the random spectrum's exponent (module docstring)"
    if number == "9.3" and name == "f":
        names = " and ".join(name.removeprefix("Clipped-opt. ") for name in found.shortfalls)
        forces = ", ".join(f"{force:.0f}" for force in found.shortfalls.values())
        short = f"; {names} short of it at their most (r = 1e-9, the law bang-bang): {forces} N" if names else ""
        return f"clipped-optimal columns calibrated: each design's weight r, about the rest value{short}"
    return None


def reduction(found: Chapter9, number: str, column: str, name: str) -> float:
    """Percent reduction of ``name`` (``x3`` or the largest drift ``d``) from uncontrolled."""
    def value(label):
        stats = getattr(results(found, number)[label], _statistic(number))
        return max(stats[f"d{i}"] for i in (1, 2, 3)) if name == "d" else stats[name]

    return 100.0 * (1.0 - value(column) / value("Uncontrolled"))


def seed_reduction(number: str, column: str, name: str) -> float:
    """The seed's :func:`reduction`, from its table."""
    j = _seed_column(column)
    rows = list(ROWS)
    pick = (lambda c: max(SEED[number][rows.index(f"d{i}")][c] for i in (1, 2, 3))) if name == "d" else \
        (lambda c: SEED[number][rows.index(name)][c])
    return 100.0 * (1.0 - pick(j) / pick(0))


def checks(found: Chapter9, tables=TABLES) -> dict:
    """The rig's sources, the identified modes, the calibrated numbers, the timings, the uncontrolled
    runs at full level (the tables' column is the 50 % run ×2) and the reductions beside the seed's."""
    return {
        "units": "SI unless a key says otherwise",
        "rig_sources": SOURCES.get(found.rig.name, {}),
        "identified_modes": found.identification.modes(),
        "control_weights": found.weights,
        "peak_forces_beyond_reach_N": found.shortfalls,
        "random_spectrum_exponent": found.exponent,
        "integrated_model_rms_under_controller_a": found.validation,
        "seconds": found.seconds,
        "uncontrolled_at_100_percent": {number: dict(zip(ROWS, values(found, number, "Uncontrolled (100 %)")))
                                        for number in tables},
        "reductions_percent": {number: {column: {name: {"rig": reduction(found, number, column, name),
                                                        "seed": seed_reduction(number, column, name)}
                                                 for name in ("x3", "d")} for column in COLUMNS[1:]}
                               for number in tables},
    }
