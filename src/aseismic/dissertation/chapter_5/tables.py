"""Seed Tables 5.2–5.5: the active tendon experiment on the virtual laboratory (ch. 5).

The procedure runs on the NCEER rig (:func:`~aseismic.dissertation.chapter_5.experiment.spec`):
identification tests 0–50 Hz, the 10-state model, designs A–E of Table 5.1 (A and B on relative
displacements derived from the model's accelerations), the digital controllers, on the rig softened
by 1 %: the 0–10 Hz broadband test (Table 5.2), El Centro at ¼ intensity and 2× speed (Table 5.3),
Taft N21E at ½ and 2× when the user supplies the record (Table 5.4, ``--taft FILE``), the
controlled structure's damping from its closed-loop transfer functions (Table 5.5) and the
disconnected-sensor test. One experiment serves every table; a process computes it once.

The *Simulation* halves (``section`` "Simulation") are the seed's revised model: the identified
model with its three building eigenvalues moved to the frequencies a new ground test measures on the
softened rig (:mod:`aseismic.lab.revised`), each design's digital controller, the ground
acceleration the rig's uncontrolled tests measured; f from the printed tendons, k_0 (x_a + cos θ x_1).
"""

from __future__ import annotations

import dataclasses
import weakref
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aseismic.dissertation.acceptance import reduction_band
from aseismic.dissertation.chapter_5 import experiment
from aseismic.dissertation.chapter_5.rig import PROFILE, SOURCES, tendon_poles
from aseismic.dissertation.chapter_5.seed import DAMPING, ROWS, SUSPECT
from aseismic.dissertation.chapter_5.seed import TABLES as SEED
from aseismic.dissertation.checks import design_checks
from aseismic.dissertation.study import result_name
from aseismic.excitation import GroundMotion
from aseismic.identify.realize import modal_properties
from aseismic.lab.closed_loop import RigRun
from aseismic.lab.controlled import controlled_modes, disconnected_sensor_tests
from aseismic.lab.experiment import EarthquakeTest, ExperimentResult, earthquake_tests
from aseismic.lab.revised import measured_frequencies, model_test, revised_model
from aseismic.provenance import provenance
from aseismic.results import Row, StudyResult, Table
from aseismic.units import INCH, LBF

__all__ = ["CHANNELS", "COLUMNS", "DESIGNS", "Options", "TABLES", "experiment_tables", "run", "run_tables",
           "study_result"]

CHANNELS = ("a1", "a2", "a3", "x1", "x2", "x3", "d2", "d3", "f", "x_a", "u")
COLUMNS = ["ẍa1 (in/s²)", "ẍa2 (in/s²)", "ẍa3 (in/s²)", "x1 (in)", "x2 (in)", "x3 (in)", "x2-x1 (in)",
           "x3-x2 (in)", "f (lbf)", "x_a (in)", "u_c (V)"]
UNIT = {**dict.fromkeys(("a1", "a2", "a3", "x1", "x2", "x3", "d2", "d3", "x_a"), INCH), "f": LBF, "u": 1.0}
DAMPING_COLUMNS = ["Mode 1 (%)", "Mode 2 (%)", "Mode 3 (%)"]
DESIGNS = ROWS[1:]
CALIBRATED_UNCONTROLLED = ("a3", *PROFILE)
REDUCED = CHANNELS[:9]
"""The response columns whose reductions the acceptance judges (every one but x_a and u_c)."""
REDUCTION_POINTS = {"5.2": 10.0, "5.3": 12.0, "5.4": 12.0}
PREDICTED_PERCENT = 20.0
DAMPING_POINTS = 3.0
"""The acceptance's band for an uncontrolled peak, and for every predicted cell it names no band for."""
DISCONNECTED = "E"  # the design whose channels the disconnected-sensor test zeroes in turn
TITLES = {"5.2": "RMS Responses of Controlled System to Broadband Excitation (0–10 Hz)",
          "5.3": "Peak Responses of Controlled System for Quarter Scale El Centro Excitation",
          "5.4": "Peak Response of Controlled System to One-Half Scale Taft Earthquake Excitation",
          "5.5": "Estimated Damping Ratios of Structural Modes"}
TABLES = tuple(TITLES)
TAFT_NOT_RUN = ("not run: the Taft N21E record is not in the repository (experiments.md §7.3); supply it with "
                "`aseismic reproduce table-5.4 --taft FILE` (PEER AT2)")
SIMULATION_NOTE = ("the identified model revised to the frequencies measured on the softened rig, the digital "
                   "controller, the measured ground acceleration; f = k_0 (x_a + cos θ x_1) (printed tendons)")


@dataclass(frozen=True)
class Options:
    """``taft``: the Taft N21E record (full scale), played at ½ intensity and 2× speed (Table 5.4);
    without it Table 5.4 says it was not run."""

    taft: GroundMotion | None = None


_DERIVED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _derived(result: ExperimentResult, key: str, compute: Callable) -> dict:
    """``compute(result)``, once per experiment result and ``key``."""
    found = _DERIVED.setdefault(result, {})
    if key not in found:
        found[key] = compute(result)
    return found[key]


def _extras(result: ExperimentResult) -> dict:
    """Table 5.5's damping and the disconnected-sensor test of E."""
    return _derived(result, "extras", _computed_extras)


def _computed_extras(result: ExperimentResult) -> dict:
    frequencies = [f for f, _ in tendon_poles(result.tested)["building"]]
    modes = {"uncontrolled": controlled_modes(result.tested, None, frequencies)}
    modes |= {d.spec.name: controlled_modes(result.tested, d.controller, frequencies) for d in result.designs}
    best = next((d for d in result.designs if d.spec.name == DISCONNECTED and d.passed), None)
    return {"modes": modes,
            "disconnected": {} if best is None else disconnected_sensor_tests(result.tested, result.spec, best)}


def _simulation(result: ExperimentResult) -> dict:
    """The simulation halves of Tables 5.2 and 5.3 (see the module docstring)."""
    return _derived(result, "simulation", _computed_simulation)


def _computed_simulation(result: ExperimentResult) -> dict:
    plan = result.spec.identification
    identified, _ = modal_properties(result.identification.reduced)
    old = sorted(float(f) for f in identified)[:3]
    new = measured_frequencies(result.tested, plan, old, band=(plan.fit_band[0], result.spec.rule.above_hz))
    model = revised_model(result.design_model, old, new)
    broadband = result.uncontrolled
    period = broadband.period_samples
    steady = np.tile(broadband.measured["xg_dd"][-period:], 3)
    found = {"frequencies_hz": {"identified": old, "measured_on_softened_rig": new},
             "5.2": _simulated(result, model, steady, broadband.fs, "rms", period)}
    if result.earthquake:
        quake = result.earthquake["Uncontrolled"].measured["xg_dd"]
        found["5.3"] = _simulated(result, model, quake, broadband.fs, "peak", None)
    return found


def _simulated(result, model, ground, fs, statistic, last) -> dict[str, list[float | None]]:
    rig = result.tested
    gain = {name: sensor.gain for name, sensor in rig.sensors.items()}
    to_si = {name: 1.0 / gain[name] for name in model.output_labels if name in gain}
    volts = ground * gain["xg_dd"]
    table = {}
    for label, design in (("uncontrolled", None), *((d.spec.name, d) for d in result.designs)):
        series = model_test(model, volts, fs, to_si, None if design is None else design.digital)
        series = _with_derived(series, rig)
        table[label] = [None if label == "uncontrolled" and name == "u" else
                        _statistic(series[name], statistic, last) / UNIT[name] for name in CHANNELS]
    return table


def _statistic(values: np.ndarray, statistic: str, last: int | None) -> float:
    """The rms over the ``last`` samples, or the peak over all."""
    if statistic == "rms":
        return float(np.sqrt(np.mean(values[-last:] ** 2)))
    return float(np.max(np.abs(values)))


def _with_derived(series: dict, rig) -> dict:
    """The interstory drifts and the tendons' force k_0 (x_a + cos θ x_1) from the model's outputs."""
    tendons = rig.tendons
    force = tendons.stiffness * tendons.stretch(series["x_a"], series["x1"])
    return {**series, "d2": series["x2"] - series["x1"], "d3": series["x3"] - series["x2"], "f": force}


def taft_runs(result: ExperimentResult, record: GroundMotion) -> dict[str, RigRun]:
    """Table 5.4's tests: ``record`` at ½ intensity, 2× speed, uncontrolled and each design."""
    played = record.duration / 2.0
    test = EarthquakeTest(record, "a3", None, speed=2.0, amplitude=0.5, period=played + 15.0)
    spec = dataclasses.replace(result.spec, earthquake=test)
    runs, _ = earthquake_tests(result.tested, spec, result.designs)
    return runs


def run_tables(names, options: Options = Options(), progress=None) -> StudyResult:
    """The tables ``names`` (of :data:`TABLES`) from the one experiment; Table 5.4 with ``options.taft``."""
    result = experiment.result(progress=progress)
    taft = taft_runs(result, options.taft) if "5.4" in names and options.taft is not None else None
    return study_result(result, result_name("5", names), tables=tuple(names), taft=taft)


def run(options: Options = Options(), progress=None) -> StudyResult:
    """Every table from one experiment."""
    return run_tables(TABLES, options, progress)


def experiment_tables(found: ExperimentResult) -> StudyResult:
    """Tables 5.2, 5.3 (with an earthquake test) and 5.5 of an experiment on any tendon rig
    (``aseismic experiment``).

    Parameters
    ----------
    found : ExperimentResult
        The experiment.

    Returns
    -------
    StudyResult
        The tables beside the seed's, and the checks.
    """
    tables = ("5.2", "5.3", "5.5") if found.spec.earthquake is not None else ("5.2", "5.5")
    return study_result(found, "experiment", tables=tables)


def study_result(result: ExperimentResult, name: str, tables=TABLES, taft: dict | None = None) -> StudyResult:
    """The tables named in ``tables`` and the experiment's checks."""
    broadband = {"uncontrolled": result.uncontrolled, **{d.spec.name: d.run for d in result.designs if d.run}}
    earthquake = {("uncontrolled" if label == "Uncontrolled" else label): run
                  for label, run in (result.earthquake or {}).items()}
    taft = None if taft is None else {("uncontrolled" if k == "Uncontrolled" else k): v for k, v in taft.items()}
    built = []
    for number, runs, statistic in (("5.2", broadband, "rms"), ("5.3", earthquake, "peak"), ("5.4", taft, "peak")):
        if number in tables:
            built.append(_response_table(number, runs, statistic))
    extras = _extras(result) if "5.5" in tables or name == "chapter-5" else None
    simulation = _simulation(result) if {"5.2", "5.3"} & set(tables) else None
    built = [_with_simulation(t, simulation) for t in built]
    if "5.5" in tables:
        built.append(_damping_table(extras["modes"]))
    return StudyResult(
        name=name, tables=built, data={**checks(result, broadband, earthquake, taft, extras),
                                       "simulation": simulation},
        provenance=provenance(None, rig=result.rig.name, drive_scale=result.drive_scale,
                              drift=result.spec.drift,
                              control_weights={d.spec.name: d.control_weight for d in result.designs}))


def _values(run: RigRun | None, statistic: str, label: str) -> list[float | None]:
    if run is None:
        return [None] * len(CHANNELS)
    values = getattr(run, statistic)
    return [None if label == "uncontrolled" and name == "u" else values[name] / UNIT[name] for name in CHANNELS]


def _response_table(number: str, runs: dict | None, statistic: str) -> Table:
    rows = []
    for label in ROWS:
        run = None if runs is None else runs.get(label)
        rows.append(Row(label, _values(run, statistic, label), SEED[(number, "Experimental")][label],
                        section="Experimental", tolerance=_tolerance(number, "Experimental", label),
                        note=_note(number, label, runs)))
    for label in ROWS:
        rows.append(Row(label, [None] * len(CHANNELS), SEED[(number, "Simulation")][label], section="Simulation",
                        tolerance=_tolerance(number, "Simulation", label), note=_simulation_note(number, runs)))
    return Table(number, TITLES[number], COLUMNS, rows)


def _with_simulation(table: Table, simulation: dict | None) -> Table:
    """``table`` with its Simulation rows' values, where they were computed."""
    if simulation is None or table.name not in simulation:
        return table
    computed = simulation[table.name]
    rows = [dataclasses.replace(r, values=computed[r.label]) if r.section == "Simulation" and r.label in computed
            else r for r in table.rows]
    return dataclasses.replace(table, rows=rows)


def _simulation_note(number: str, runs) -> str:
    if number in ("5.2", "5.3"):
        return SIMULATION_NOTE
    return TAFT_NOT_RUN if runs is None else "not computed: the simulation halves are computed for Tables 5.2 and 5.3"


def _tolerance(number: str, section: str, label: str) -> list[float | None]:
    """Each column's stated tolerance for the row ``label`` of ``section`` (scheme of
    :mod:`~aseismic.dissertation.acceptance`), from issue 10's acceptance: in Table 5.2's experimental
    half the calibrated cells (the uncontrolled test's level and the building's shapes 1 %, each
    design's u_c 5 %); the uncontrolled peaks within 20 %, taken for every uncontrolled cell; each
    design's reduction of every response column within ±10 points in the broadband test and ±12 in
    the earthquakes, read on the seed's uncontrolled value (the suspect cells none: their note); x_a
    and u_c within 20 %, the widest the acceptance states. The simulation halves take the rules of
    their experimental halves, but for the calibrations, which are the rig's."""
    calibrated = number == "5.2" and section == "Experimental"
    seed = SEED[(number, section)]
    suspect = SUSPECT.get((number, section, label), ())
    tolerances = []
    for k, name in enumerate(CHANNELS):
        if name in suspect:
            tolerances.append(None)
        elif label == "uncontrolled":
            tolerances.append(1.0 if calibrated and name in CALIBRATED_UNCONTROLLED else PREDICTED_PERCENT)
        elif name == "u" and calibrated:
            tolerances.append(5.0)
        elif name in REDUCED:
            tolerances.append(reduction_band(REDUCTION_POINTS[number], seed["uncontrolled"][k], seed[label][k]))
        else:
            tolerances.append(PREDICTED_PERCENT)
    return tolerances


def _note(number: str, label: str, runs) -> str:
    if runs is None:
        return TAFT_NOT_RUN
    if label not in runs:
        return "not run: no such design in this experiment"
    suspect = SUSPECT.get((number, "Experimental", label))
    parts = []
    if number == "5.2":
        parts.append("ẍa3 calibrated (the test's level); x1, x2, ẍa1 calibrated (the building's shapes, chapter_5.rig)"
                     if label == "uncontrolled" else "u_c calibrated (authority)")
    if number == "5.3" and label == "uncontrolled":
        parts.append("El Centro N-S at 1/4 intensity, 2x speed: not calibrated")
    if suspect:
        parts.append(f"seed cells {', '.join(suspect)} suspect (experiments.md §3.6)")
    return "; ".join(parts)


def _damping_table(modes: dict) -> Table:
    """Each mode's damping in percent; every cell within ±3 points, the band the acceptance states for E's
    first mode (the only one it states for a damping ratio)."""
    rows = [Row(label, [100.0 * z for _, z in modes[label]], DAMPING[label], tolerance_points=DAMPING_POINTS, note=(
        "from the closed-loop transfer functions of the rig with the continuous controller (DSP delay left out)"
        if label != "uncontrolled" else "tendons in place, u = 0")) for label in ROWS if label in modes]
    return Table("5.5", TITLES["5.5"], DAMPING_COLUMNS, rows)


def reductions(runs: dict, statistic: str) -> dict[str, list[float]]:
    """Percent reduction of every response column from uncontrolled, per design (x_a and u have none)."""
    base = getattr(runs["uncontrolled"], statistic)
    return {label: [100.0 * (1.0 - getattr(run, statistic)[name] / base[name]) for name in CHANNELS[:9]]
            for label, run in runs.items() if label != "uncontrolled"}


MODE_BANDS_HZ = ((0.0, 4.14), (4.14, 9.5), (9.5, 500.0))
"""Hz: the spectrum split between the printed building poles (2.33/7.37/12.24 Hz) at their geometric
means, so each band holds one mode (the last up to the 1 kHz DSP's Nyquist)."""


def mode_band_rms(runs: dict[str, RigRun]) -> dict[str, dict[str, list[float]]]:
    """Per run, the rms of ẍa1–ẍa3 (in/s²) and of the command (V) in each of :data:`MODE_BANDS_HZ`:
    where a design puts its effort, and which modes it leaves as they were."""
    return {label: {name: [run.band_rms(name, band) / UNIT[name] for band in MODE_BANDS_HZ]
                    for name in ("a1", "a2", "a3", "u")}
            for label, run in runs.items()}


def seed_reductions(number: str) -> dict[str, list[float]]:
    """The seed's experimental reductions, recomputed from its printed values."""
    table = SEED[(number, "Experimental")]
    return {label: [100.0 * (1.0 - v / u) for v, u in zip(table[label][:9], table["uncontrolled"][:9])]
            for label in DESIGNS}


def _poles_json(poles: dict) -> dict:
    """:func:`tendon_poles` with the actuator pairs as [real, imaginary] (Hz)."""
    return {**poles, "actuator": [[pole.real, pole.imag] for pole in poles["actuator"]]}


def checks(result: ExperimentResult, broadband, earthquake, taft, extras) -> dict:
    """Sources, calibrations, the identified model, each design's loop gains and stability, the
    reductions beside the seed's, the damping and the disconnected-sensor test."""
    data = {
        "units": "SI unless a key says otherwise",
        "rig_sources": SOURCES.get(result.rig.name, {}),
        "tested_rig_poles": _poles_json(tendon_poles(result.tested)),
        "identified_states": {"full": result.identification.full.nstates,
                              "reduced": result.identification.reduced.nstates},
        "broadband_drive_scale": result.drive_scale,
        "designs": {d.spec.name: design_checks(result, d, result.spec.rule.above_hz) for d in result.designs},
        "reductions_percent": {"5.2": reductions(broadband, "rms")},
        "rms_by_mode_band": {"bands_hz": MODE_BANDS_HZ, "runs": mode_band_rms(broadband)},
        "seed_reductions_percent": {"5.2": seed_reductions("5.2"), "5.3": seed_reductions("5.3")},
    }
    if earthquake:
        data["reductions_percent"]["5.3"] = reductions(earthquake, "peak")
    if taft:
        data["reductions_percent"]["5.4"] = reductions(taft, "peak")
    if extras is not None:
        data["damping_percent"] = {k: [100.0 * z for _, z in v] for k, v in extras["modes"].items()}
        data["disconnected_sensor_E"] = {
            channel: {"reductions_percent": reductions({"uncontrolled": result.uncontrolled, "E": run}, "rms")["E"],
                      "events": len(run.events), "spectral_radius": run.spectral_radius}
            for channel, run in extras["disconnected"].items()}
    return data
