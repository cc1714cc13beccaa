"""Seed Table 8.1: peak responses of the three-story model with an MR damper to El Centro.

The building of eq. 8.5, the damper of Table 7.2 with x0 = 0 under the first floor, V_max =
2.25 V, the H2/LQG design of eqs. 8.8–8.13 (Q33 = 1 on ẍa3, r = 1e-17 in SI, γ = 50) sampled at
1 kHz, and the record played five times faster (the model's 1:5 time scale).
"""

from __future__ import annotations

from dataclasses import dataclass

from aseismic.dissertation.chapter_7_8.dampers import DAMPERS
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.excitation import GroundMotion, el_centro
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.simulation import DEFAULT_STEP
from aseismic.simulation.strategies import STRATEGIES, SemiActiveSetup, run_strategies, summarize
from aseismic.units import CM

COLUMNS = ["Uncontrolled", "Passive-Off", "Passive-On", "Clipped-Optimal", "Ideal Active"]
TIME_SCALE = 5.0

# The seed's Table 8.1, for comparison only, in its units (cm, cm/s², N); columns as COLUMNS.
SEED = {
    "x1": [0.538, 0.211, 0.076, 0.114, 0.108],
    "x2": [0.820, 0.357, 0.196, 0.185, 0.154],
    "x3": [0.962, 0.455, 0.306, 0.212, 0.236],
    "d1": [0.538, 0.211, 0.076, 0.114, 0.108],
    "d2": [0.319, 0.153, 0.158, 0.090, 0.132],
    "d3": [0.201, 0.103, 0.110, 0.101, 0.082],
    "a1": [856, 420, 281, 696, 445],
    "a2": [1030, 480, 494, 739, 393],
    "a3": [1400, 717, 767, 703, 569],
    "f": [None, 258, 979, 941, 941],
}
LABELS = {**{f"x{i}": f"x{i} (cm)" for i in (1, 2, 3)}, **{f"d{i}": f"d{i} (cm)" for i in (1, 2, 3)},
          **{f"a{i}": f"ẍa{i} (cm/sec²)" for i in (1, 2, 3)}, "f": "f (N)"}
SEED_UNIT = {"x": CM, "d": CM, "a": CM, "f": 1.0}  # SI per seed unit, by channel letter
UNSTATED_NOTE = "uncontrolled: no acceptance stated (uncontrolled peaks are 4–6% low, README)"


def tolerance(strategy: str, channel: str) -> float | None:
    """The acceptance of a peak, percent of the seed's (tests/dissertation/chapter_7_8/test_table_8_1.py): uncontrolled
    displacements 6%; controlled displacements, drifts and force 25%, accelerations 35% (50% for the
    ideal active controller, whose weights the seed does not give); None where none is stated."""
    if strategy == "none":
        return 6.0 if channel.startswith("x") else None
    if channel.startswith("a"):
        return 50.0 if strategy == "ideal-active" else 35.0
    return 25.0


@dataclass(frozen=True)
class Options:
    """``record``: a full-scale ground motion (default: El Centro N–S), played ``time_scale`` times
    faster; ``step``: integration step (s)."""

    record: GroundMotion | None = None
    time_scale: float = TIME_SCALE
    step: float = DEFAULT_STEP


def setup(options: Options) -> SemiActiveSetup:
    record = options.record or el_centro()
    return SemiActiveSetup(
        building=three_story_mr_benchmark(),
        excitation=record.time_compressed(options.time_scale),
        damper=DAMPERS["table-7.2"].with_offset_removed(),
        floor=1, v_max=2.25, r=1e-17, noise_ratio=50.0, fs=1000.0, step=options.step,
    )


def run(options: Options = Options(), progress=None) -> StudyResult:
    study = setup(options)
    runs = run_strategies(study, STRATEGIES, progress)
    summaries = {name: summarize(run, 3) for name, run in runs.items()}
    return StudyResult(
        name="table-8.1",
        tables=[_table(summaries)],
        figures=_figures(runs),
        data={"units": "SI", "cases": summaries},
        provenance=provenance(study.excitation, time_scale=options.time_scale, step=options.step,
                              damper="table-7.2 with x0 = 0", ideal_active_weights=study.ideal_active_regulated(),
                              ideal_active_r=runs["ideal-active"].design.control_weight),
    )


def _table(summaries: dict) -> Table:
    rows = []
    for channel, seed in SEED.items():
        unit = SEED_UNIT[channel[0]]
        values = [summaries[s]["peaks"].get(channel) for s in STRATEGIES]
        tolerances = [tolerance(s, channel) for s in STRATEGIES]
        unstated = any(t is None and v is not None for t, v in zip(tolerances, seed))
        rows.append(Row(LABELS[channel], [None if v is None else v / unit for v in values], seed,
                        tolerance=tolerances, note=UNSTATED_NOTE if unstated else None))
    return Table("8.1", "Peak Responses due to the El Centro Earthquake", COLUMNS, rows)


def _figures(runs: dict) -> dict[str, FigureSpec]:
    unc, clipped, on = (runs[s].response for s in ("none", "clipped-optimal", "passive-on"))

    def pair(channel: str) -> list[Curve]:
        return [Curve("uncontrolled", unc.time, unc[channel] / CM, "0.6"),
                Curve("clipped-optimal", clipped.time, clipped[channel] / CM, "C0")]

    peak = max(abs(clipped["f"]).max(), 1.0)
    forces = [Curve("passive-on", on.time, on["f"], "0.6"), Curve("clipped-optimal", clipped.time, clipped["f"], "C0"),
              Curve("command voltage (scaled)", clipped.time, clipped["f_command"] / 2.25 * peak, "C3:")]
    return {
        "figure-8.5": FigureSpec("Fig. 8.5: uncontrolled and semi-actively controlled responses to El Centro",
                                 [Panel("x3 (cm)", pair("x3")), Panel("ẍa3 (cm/s²)", pair("a3"))]),
        "figure-8.6": FigureSpec("Fig. 8.6: command signal and control force, clipped-optimal and passive-on",
                                 [Panel("force (N)", forces)], window=(0.0, 3.0)),
    }
