"""``aseismic simulate CONFIG.toml``: a semi-active or passive study on any shear building.

The schema is documented in the README; ``examples/mr-benchmark.toml`` is the seed's setup.
"""

from __future__ import annotations

from pathlib import Path

from aseismic._validate import one_of, positive
from aseismic.devices import MODEL_CLASSES, preset
from aseismic.errors import InputError
from aseismic.excitation import el_centro, load_record
from aseismic.provenance import provenance
from aseismic.simulate.strategies import STRATEGIES, SemiActiveSetup, run_strategies, summarize
from aseismic.structures import PRESETS as STRUCTURE_PRESETS
from aseismic.structures import ShearBuilding
from aseismic.studies.result import Curve, FigureSpec, Panel, StudyResult
from aseismic.workflows.config import Section, read_toml

MODEL_TYPES = {
    "bingham": MODEL_CLASSES[0], "gamota-filisko": MODEL_CLASSES[1], "bouc-wen": MODEL_CLASSES[2],
    "modified-bouc-wen": MODEL_CLASSES[3], "generalized": MODEL_CLASSES[4],
}
DEFAULT_OUTPUT = "aseismic-out/simulate"


def _building(section: Section) -> ShearBuilding:
    name = section.typed("preset", str)
    if name is not None:
        if name not in STRUCTURE_PRESETS:
            raise InputError(f"unknown preset {name!r}; choose from {sorted(STRUCTURE_PRESETS)}",
                             field=section.field("preset"))
        section.done()
        return STRUCTURE_PRESETS[name]()
    matrices = {key: section.get(key, required=True) for key in ("mass", "stiffness", "damping")}
    section.done()
    try:
        return ShearBuilding(**matrices)
    except InputError as exc:
        raise exc.within(section.name) from None


def _excitation(section: Section, base: Path):
    record = section.typed("record", str, "el-centro")
    if record == "el-centro":
        motion = el_centro()
    else:
        path = Path(record) if Path(record).is_absolute() else base / record
        motion = load_record(path, format=section.typed("format", str), dt=section.get("dt"),
                             units=section.typed("units", str))
    time_scale = positive(section.get("time_scale", 1.0), section.field("time_scale"))
    amplitude = positive(section.get("amplitude", 1.0), section.field("amplitude"))
    section.done()
    return motion.scaled(amplitude).time_compressed(time_scale)


def _damper(section: Section):
    kind = section.typed("type", str, required=True)
    if kind != "mr-damper":
        raise InputError(f"unknown device type {kind!r}; only 'mr-damper'", field=section.field("type"))
    name = section.typed("preset", str)
    parameters = section.get("parameters")
    if (name is None) == (parameters is None):
        raise InputError("give exactly one of 'preset' and 'parameters'", field=section.name)
    if name is not None:
        model = preset(name)
    else:
        model = _explicit_parameters(Section(parameters, section.field("parameters")))
    if section.typed("remove_offset", bool, False):
        model = model.with_offset_removed()
    return model


def _explicit_parameters(section: Section):
    model = section.typed("model", str, required=True)
    if model not in MODEL_TYPES:
        raise InputError(f"unknown model {model!r}; choose from {sorted(MODEL_TYPES)}", field=section.field("model"))
    values = {key: value for key, value in section.table.items() if key != "model"}
    try:
        return MODEL_TYPES[model].from_dict(values)
    except InputError as exc:
        raise exc.within(section.name) from None


def load(path) -> tuple[SemiActiveSetup, list[str], Path]:
    """The setup, strategies and output directory a config file describes."""
    path = Path(path)
    root = Section(read_toml(path), "")
    building = _building(root.section("structure"))
    excitation = _excitation(root.section("excitation"), path.parent)
    device = root.section("device")
    damper = _damper(device)
    floor, v_max = device.get("floor", 1), device.get("v_max", 2.25)
    device.done()
    control = root.section("control")
    strategies = control.typed("strategies", list, list(STRATEGIES))
    for name in strategies:
        one_of(name, STRATEGIES, control.field("strategies"))
    settings = {key: control.get(key) for key in ("measurements", "weights", "r", "noise_ratio", "sample_rate",
                                                   "ideal_active_weights")}
    control.done()
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    output.done()
    root.done()
    given = {key: value for key, value in settings.items() if value is not None}
    if "measurements" in given:
        given["measurements"] = tuple(given["measurements"])
    try:
        setup = SemiActiveSetup(building=building, excitation=excitation, damper=damper, floor=floor,
                                v_max=v_max, **given)
    except InputError as exc:
        section = "device" if exc.field in ("floor", "v_max") else "control"
        raise exc.within(section) from None
    return setup, strategies, directory


def run(setup: SemiActiveSetup, strategies: list[str], progress=None) -> StudyResult:
    """Run the strategies; the result's data is the ``summary.json`` content."""
    runs = run_strategies(setup, strategies, progress)
    n = setup.building.n
    cases = {name: summarize(run, n) for name, run in runs.items()}
    details = provenance(setup.excitation, floor=setup.floor, v_max=setup.v_max, step=setup.step,
                         damper=type(setup.damper).__name__, damper_parameters=setup.damper.to_dict(),
                         strategies=list(strategies))
    return StudyResult(name="simulate", data={"units": "SI", "cases": cases, "provenance": details},
                       figures=_figures(runs, n), provenance=details)


def _figures(runs: dict, n: int) -> dict[str, FigureSpec]:
    top = f"x{n}"
    panels = [Panel(f"{top} (m)", [Curve(name, r.response.time, r.response[top]) for name, r in runs.items()])]
    forced = [Curve(name, r.response.time, r.response["f"]) for name, r in runs.items() if "f" in r.response.channels]
    if forced:
        panels.append(Panel("f (N)", forced))
    return {"time-histories": FigureSpec("Responses by strategy", panels)}
