"""Seed chapter 3: control–structure interaction in the design of active control (Tables 3.2–3.7,
Figs. 3.11–3.12).

For each example the uncontrolled and zeroed-control configurations, then controllers of type A
(relative displacements weighted) or B (absolute accelerations weighted) designed by H2/LQG on
Model 1, 2 or 3 of the actuator and structure, each tuned so that its rms actuator force equals the
seed's Case 1 (low authority) and Case 2 (high authority) levels. Every response is computed on
Model 1 (the seed: "the model for which the responses are calculated is Model 1"), in closed loop,
by the Lyapunov equation for the seed's two-sided white-noise spectral density S0.

Where the seed is silent: the estimator takes the ground acceleration as white noise and the
measurement noises identically distributed *in the seed's units* (in, in/s², lb) with
S_ẍg/S_v = γ = 25: in SI the force channel's noise intensity is (N/lb ÷ m/in)² = (4.448/0.0254)²
times that of the displacement and acceleration channels. (γ = 10, 25 and 50 were tried on
Tables 3.4–3.5; 25 is the compromise, chapter 8 uses 50. Noise alike in SI instead makes the bracing
2B design diverge from 1B, which the seed finds "very close".)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import control as ct
import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic._validate import integer_in, positive
from aseismic.actuators import COMMAND, FORCE, csi_models, dc_force_gain, model_1
from aseismic.design import (
    AuthorityMatch,
    H2Problem,
    close_loop,
    h2_design,
    is_stable,
    match_authority,
    modal_properties,
    rms_response,
)
from aseismic.dissertation.chapter_3.actuators import seed_actuator, seed_tendon_building, seed_tendons
from aseismic.dissertation.chapter_3.examples import EXAMPLES, TABLE_EXAMPLES, Example
from aseismic.dissertation.chapter_3.seed import SECTIONS, UNCONTROLLED, ZEROED
from aseismic.dissertation.chapter_3.seed import TABLES as SEED
from aseismic.dissertation.study import result_name
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.signals import index
from aseismic.structures import GROUND_INPUT
from aseismic.units import CM, CM_PER_S2, INCH, LBF

TABLES = tuple(SEED)  # "3.2" … "3.7"
NOISE_RATIO = 25.0
FORCE_NOISE_SCALE = (LBF / INCH) ** 2  # force-channel noise intensity over the others', alike in lb and in
WEIGHT_RANGE = {"A": (1.0, 1e-20), "B": (1e6, 1e-14)}  # control weight r scanned, SI (m or m/s² per V)


@dataclass(frozen=True)
class Options:
    """``noise_ratio`` γ = S_ẍg/S_v of the estimator; ``steps_per_decade`` of the authority scan.
    Chapter 3 uses white noise through the Lyapunov equation, not a record."""

    noise_ratio: float = NOISE_RATIO
    steps_per_decade: int = 2

    def __post_init__(self):
        positive(self.noise_ratio, "noise_ratio")
        integer_in(self.steps_per_decade, 1, 20, "steps_per_decade")


@dataclass(frozen=True)
class ControllerResult:
    """A controller at one force level: rms responses (SI) when it reaches the force stably."""

    name: str  # "1A"
    case: int  # 1 or 2
    reached: bool
    weight: float
    rms: dict[str, float] | None
    largest_stable_force: float | None  # when not reached: the force at the last stable weight
    least_damping: float  # the closed loop's least modal damping ratio
    margin: float | None  # relative weight distance to the nearest unstable design met


@dataclass
class ExampleRun:
    example: Example
    uncontrolled: dict[str, float]
    zeroed: dict[str, float] | None
    controllers: list[ControllerResult] = field(default_factory=list)
    force_gain: float = 0.0  # K0 of Model 3


class Designer:
    """Designs and evaluates the controllers of one example."""

    def __init__(self, example: Example, options: Options):
        self.example, self.options = example, options
        self.models = csi_models(example.mechanism, seed_actuator())
        self.truth = self.models[1]

    def problem(self, model: int, kind: str, weight: float) -> H2Problem:
        noise = {name: FORCE_NOISE_SCALE if name == FORCE else 1.0 for name in self.example.measurements}
        return H2Problem(self.models[model], control=COMMAND, disturbance=GROUND_INPUT,
                         measurements=self.example.measurements, regulated=self.example.weights[kind],
                         control_weight=weight, relative_weight=math.sqrt(self.options.noise_ratio), noise=noise)

    def controller(self, model: int, kind: str, weight: float) -> ct.StateSpace:
        return h2_design(self.problem(model, kind, weight)).controller

    def closed_loop(self, model: int, kind: str, weight: float) -> ct.StateSpace:
        return close_loop(self.truth, self.controller(model, kind, weight))

    def responses(self, system: ct.StateSpace, channels) -> dict[str, float]:
        return rms_response(system, disturbance=GROUND_INPUT, spectral_density=self.example.spectral_density,
                            outputs=[c for c in channels if c in system.output_labels])

    def force(self, model: int, kind: str, weight: float) -> float | None:
        system = self.closed_loop(model, kind, weight)
        return self.responses(system, [FORCE])[FORCE] if is_stable(system) else None

    def match(self, model: int, kind: str) -> list[ControllerResult]:
        """The controller at both force levels. The Case 2 search starts where Case 1's ended: the
        force first reaches the higher level after the lower one, and an instability met before
        Case 1 comes before Case 2 as well."""
        start, stop = WEIGHT_RANGE[kind]
        results = []
        for case, target in enumerate(self.example.forces, start=1):
            if results and not results[-1].reached:
                results.append(replace(results[-1], case=case))
                continue
            found = match_authority(lambda r: self.force(model, kind, r), target, start=start, stop=stop,
                                    steps_per_decade=self.options.steps_per_decade)
            results.append(self._result(f"{model}{kind}", case, found))
            start = found.weight
        return results

    def _result(self, name: str, case: int, found: AuthorityMatch) -> ControllerResult:
        system = self.closed_loop(int(name[0]), name[1], found.weight)
        least = float(modal_properties(system).damping_ratio.min())
        rms = self.responses(system, self.example.channels) if found.reached else None
        return ControllerResult(name, case, found.reached, found.weight, rms,
                                None if found.reached else found.value, least, found.margin)


def run_example(example: Example, kinds, options: Options, progress: Callable[[str], None] | None = None,
                ) -> ExampleRun:
    designer = Designer(example, options)
    uncontrolled = designer.responses(example.uncontrolled.state_space(), example.channels)
    zeroed = designer.responses(designer.truth, example.channels) if example.has_zeroed else None
    run = ExampleRun(example, uncontrolled, zeroed, force_gain=dc_force_gain(designer.truth))
    for kind in kinds:
        for model in (1, 2, 3):
            if progress:
                progress(f"{example.name}: controller {model}{kind}")
            run.controllers += designer.match(model, kind)
    run.controllers.sort(key=lambda r: (r.name[1], r.case, r.name))
    return run


def _in_seed_units(channel: str, value: float | None) -> float | None:
    if value is None:
        return None
    return value if channel == FORCE else value / (CM_PER_S2 if channel.startswith("a") else CM)


FORCE_TOLERANCE = 1.0  # percent: every controller that reaches its case delivers the case's rms force
BRACING = ("deviation: the bracing stand-in (Chung et al.'s matrices are not printed) matches only the uncontrolled "
           "row; its zeroed and controlled rows are indicative (docs/chapter-3.md)")
# The stated acceptance of the rows of Tables 3.2–3.7 (tests/dissertation/chapter_3/test_chapter_3.py), percent of the
# seed's value, by (table, label, case) (case 0 for the nominal rows, None for both cases), all columns
# but the force; rows not listed have none, and their note says why.
ACCEPTANCE = {("3.2", UNCONTROLLED, 0): 1e-4, ("3.3", UNCONTROLLED, 0): 1e-4,
              **{(name, UNCONTROLLED, 0): 3.0 for name in ("3.4", "3.5", "3.6", "3.7")},
              ("3.4", ZEROED, 0): 10.0, ("3.5", ZEROED, 0): 10.0,
              ("3.4", "Controller 1A", None): 15.0, ("3.4", "Controller 3A", None): 15.0,
              ("3.5", "Controller 1B", None): 15.0, ("3.5", "Controller 2B", 1): 2.0}
NOTES = {("3.2", UNCONTROLLED, 0): "the bracing stand-in is fitted to this row: equal by construction",
         ("3.3", UNCONTROLLED, 0): "the bracing stand-in is fitted to this row: equal by construction",
         ("3.4", "Controller 2A", 1): "seed misprint: σx = 3.692e-2 is ten times what its σa and σẍa imply; "
                                      "ours is within 10% of 3.692e-3",
         ("3.4", "Controller 2A", 2): "seed dash (unstable); reached here at the edge of stability: 10% more "
                                      "authority is unstable",
         ("3.2", "Controller 3A", 2): "seed dash (unstable); reached here at the edge of stability: 10% more "
                                      "authority is unstable",
         ("3.5", "Controller 2B", 2): "no acceptance stated (within 14%, docs/chapter-3.md)",
         ("3.5", "Controller 3B", None): "seed misprint: its σẍa contradicts its text (3B has little effect at low "
                                         "authority, increases σẍa at high); ours follows the text",
         ("3.6", "Controller 2A", 1): "deviation: Model 2's 2A goes unstable at 25.1 N, before the case's force",
         ("3.7", "Controller 2B", None): "deviation: Model 2's 2B meets the force only within 1e-5 of its "
                                         "instability, reported as unstable",
         ("3.7", "Controller 3B", 2): "deviation: meets 46.84 N only 0.07% from its instability, reported as "
                                      "unstable",
         **{(name, f"Controller 1{kind}", None): "deviation: the AMD's Model 1 designs reduce x1 more than the "
            "seed's, with 3.1–3.5 times its stroke" for name, kind in (("3.6", "A"), ("3.7", "B"))},
         **{(name, f"Controller 3{kind}", None): "no acceptance stated" for name, kind in (("3.6", "A"), ("3.7", "B"))}}


def acceptance(name: str, label: str, case: int, columns: int) -> tuple[list[float | None], str | None]:
    """The stated tolerance of each column of a row (percent; None where none is stated) and the
    row's note: the force column of a controller takes FORCE_TOLERANCE."""
    def find(table):
        return table.get((name, label, case), table.get((name, label, None)))

    stated = find(ACCEPTANCE)
    tolerances = [stated] * columns
    if label.startswith("Controller"):
        tolerances[-1] = FORCE_TOLERANCE
    if (name, label, case) == ("3.4", "Controller 2A", 1):
        tolerances[1:3] = [15.0, 15.0]  # σa and σẍa; σx is the seed's misprint
    note = find(NOTES)
    if note is None and name in ("3.2", "3.3") and stated is None:
        note = BRACING
    return tolerances, note


def table(run: ExampleRun, name: str) -> Table:
    """Table ``name`` (3.2 … 3.7) of an example run, the seed's values beside."""
    seed, kind = SEED[name], TABLE_EXAMPLES[name][1]
    channels = run.example.channels

    def values(rms):
        return [_in_seed_units(c, None if rms is None else rms.get(c)) for c in channels]

    def stated(label, case):
        tolerance, note = acceptance(name, label, case, len(channels))
        return {"tolerance": tolerance, "note": note}

    rows = [Row(UNCONTROLLED, values(run.uncontrolled), seed.nominal[UNCONTROLLED], SECTIONS[0],
                **stated(UNCONTROLLED, 0))]
    if run.zeroed is not None:
        rows.append(Row(ZEROED, values(run.zeroed), seed.nominal[ZEROED], SECTIONS[0], **stated(ZEROED, 0)))
    for result in run.controllers:
        if result.name.endswith(kind):
            label = f"Controller {result.name}"
            rows.append(Row(label, values(result.rms), seed.cases[result.case - 1][result.name],
                            SECTIONS[result.case], **stated(label, result.case)))
    return Table(name, seed.title, list(run.example.columns), rows)


def _summary(run: ExampleRun) -> dict:
    return {
        "force_gain_K0_N_per_V": run.force_gain,
        "uncontrolled": run.uncontrolled, "zeroed": run.zeroed,
        "controllers": [{"controller": r.name, "case": r.case, "reached": r.reached, "weight": r.weight,
                         "rms": r.rms, "largest_stable_force": r.largest_stable_force,
                         "least_damping_ratio": r.least_damping, "margin_to_instability": r.margin}
                        for r in run.controllers],
    }


def tendon_figures(frequency_hz=None) -> dict[str, FigureSpec]:
    """Figs. 3.11 and 3.12: the tendon system's G_au, and G_fu with G_f0u (Model 1), magnitude and phase."""
    frequency_hz = np.logspace(-1, np.log10(200.0), 600) if frequency_hz is None else np.asarray(frequency_hz)
    response = model_1(seed_tendons().mechanism(seed_tendon_building()), seed_actuator()).frequency_response(
        2 * np.pi * frequency_hz, squeeze=False)
    outputs = list(response.output_labels)

    def transfer(output: str) -> np.ndarray:
        return np.asarray(response.complex)[index(output, outputs, "output"), 1, :]

    g_au, g_fu, g_f0u = transfer("xp") / CM, transfer(FORCE), transfer("f0")

    def magnitude(label, values, style):
        return Curve(label, frequency_hz, np.abs(values), style)

    def phase(label, values, style):
        return Curve(label, frequency_hz, np.degrees(np.unwrap(np.angle(values))), style)

    axis = dict(xlabel="frequency (Hz)", xscale="log")
    return {
        "figure-3.11": FigureSpec("Fig. 3.11: actuator command to actuator displacement, active tendon (Model 1)",
                                  [Panel("|G_au| (cm/V)", [magnitude("G_au", g_au, "C0")], yscale="log", **axis)]),
        "figure-3.12": FigureSpec("Fig. 3.12: actuator command to tendon force and to actuator force (Model 1)", [
            Panel("magnitude (N/V)", [magnitude("G_fu", g_fu, "C0"), magnitude("G_f0u", g_f0u, "C3--")],
                  yscale="log", **axis),
            Panel("phase (deg)", [phase("G_fu", g_fu, "C0"), phase("G_f0u", g_f0u, "C3--")], **axis)]),
    }


def _provenance(options: Options, runs: list[ExampleRun]) -> dict:
    return provenance(
        excitation="white noise, two-sided spectral density S0 per rad/s",
        spectral_density_m2_per_s3={run.example.name: run.example.spectral_density for run in runs},
        noise_ratio=options.noise_ratio, noise_units="identically distributed in in, in/s², lb",
        steps_per_decade=options.steps_per_decade, responses_on="Model 1", weight_range=WEIGHT_RANGE)


def run_tables(names, options: Options = Options(), progress=None) -> StudyResult:
    """The tables ``names`` (of "3.2" … "3.7"), each example run once for the types it needs; with a
    tendon table, Figs. 3.11–3.12."""
    by_example: dict[str, list[str]] = {}
    for name in names:
        example, kind = TABLE_EXAMPLES[name]
        by_example.setdefault(example, []).append(kind)
    with single_threaded_blas():
        runs = {example: run_example(EXAMPLES[example](), kinds, options, progress)
                for example, kinds in by_example.items()}
    tables = [table(runs[TABLE_EXAMPLES[name][0]], name) for name in names]
    figures = tendon_figures() if "active-tendon" in by_example else {}
    return StudyResult(name=result_name("3", names), tables=tables, figures=figures,
                       data={"units": "SI", "examples": {name: _summary(run) for name, run in runs.items()}},
                       provenance=_provenance(options, list(runs.values())))


def run(options: Options = Options(), progress=None) -> StudyResult:
    """All of chapter 3: Tables 3.2–3.7 and Figs. 3.11–3.12."""
    return run_tables(TABLES, options, progress)
