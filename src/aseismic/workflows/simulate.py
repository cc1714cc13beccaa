"""``aseismic simulate CONFIG.toml``: a semi-active or passive study on any shear building, or
(:mod:`aseismic.workflows.structure`) any structure's matrices with any number of devices.

The schema is documented in the README; ``examples/mr-benchmark.toml`` is the seed's setup.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from aseismic.errors import InputError, SimulationError
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, StudyResult
from aseismic.semiactive import ConstantVoltage
from aseismic.simulation.engine import MIN_CONTROLLER_SAMPLES, assemble
from aseismic.simulation.strategies import STRATEGIES, SemiActiveSetup, run_strategies, summarize
from aseismic.structures import STRUCTURES, ShearBuilding
from aseismic.workflows import sections
from aseismic.workflows import structure as structure_workflow
from aseismic.workflows.config import Section, read_toml


def _building(section: Section) -> ShearBuilding:
    name = section.typed("preset", str)
    if name is not None:
        building = STRUCTURES.get(name, field=section.field("preset"))
        section.done()
        return building
    matrices = {key: section.get(key, required=True) for key in ("mass", "stiffness", "damping")}
    section.done()
    try:
        return ShearBuilding(**matrices)
    except InputError as exc:
        raise exc.within(section.name) from None


def load(path) -> tuple[SemiActiveSetup, list[str], Path]:
    """The setup, strategies and output directory a config file describes."""
    path = Path(path)
    table = read_toml(path)
    if structure_workflow.is_structure_config(table):
        return structure_workflow.load(table, path.parent)
    root = Section(table, "")
    building = _building(root.section("structure"))
    excitation_section = root.section("excitation")
    excitation = sections.excitation(excitation_section, path.parent)
    device = root.section("device")
    damper = sections.damper_model(device)
    floor, v_max = device.typed("floor", int, 1), device.number("v_max", 2.25)
    device.done()
    control = root.section("control")
    strategies = control.names("strategies", list(STRATEGIES), choices=STRATEGIES)
    settings = {"measurements": control.names("measurements"), "weights": control.table_of_numbers("weights"),
                **{key: control.number(key) for key in ("r", "noise_ratio", "fs")},
                "ideal_active_weights": control.table_of_numbers("ideal_active_weights")}
    control.done()
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, sections.DEFAULT_OUTPUT))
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
    _check_work(setup, device, strategies, "dt" in excitation_section.table)
    return setup, strategies, directory


def _check_device_stiffness(setup: SemiActiveSetup, field: str) -> None:
    """A Bouc-Wen damper is a spring ``k0 + alpha A`` (N/m) at small motion (dz/dx = A at z = 0):
    on its floor's mass it oscillates at ``sqrt(k / m)``, which the loop's explicit step must follow
    (RK4 is stable for ``h omega < 2.8``); a stiffer set would diverge while its sub-steps grow
    without bound, so it is refused here."""
    model = setup.damper
    if not isinstance(model, sections.MODEL_TYPES["bouc-wen"]):
        return
    stiffness = model.k0 + model.alpha * model.A
    mass = float(np.asarray(setup.building.mass)[setup.floor - 1, setup.floor - 1])
    omega = math.sqrt(stiffness / mass)
    if omega * setup.step > 2.0:
        raise InputError(f"the damper's small-motion stiffness k0 + alpha·A = {stiffness:.3g} N/m on floor "
                         f"{setup.floor}'s {mass:.3g} kg oscillates at {omega:.3g} rad/s, too fast for the "
                         f"{setup.step:g} s step (the run would diverge); check alpha and A", field=field)


def _check_work(setup: SemiActiveSetup, device: Section, strategies, dt_given: bool) -> None:
    """The engine's limits on steps and device sub-steps, checked while loading: a run that would
    take minutes or terabytes is refused with the config key behind it."""
    from aseismic.simulation.strategies import StrategyRunner

    field = device.field("parameters" if "parameters" in device.table else "preset")
    duration = setup.excitation.duration
    if duration < 2 * setup.step:
        raise InputError(f"the record lasts {duration:.3g} s, less than two integration steps of {setup.step:g} s",
                         field="excitation.dt" if dt_given else "excitation")
    _check_device_stiffness(setup, field)
    runner = StrategyRunner(setup)
    try:
        assemble(runner.plant, setup.excitation, step=setup.step, output_rate=runner.output_rate(),
                 devices=[runner.damper(ConstantVoltage(setup.v_max))])
    except (InputError, SimulationError) as exc:
        if exc.field == "devices":
            raise exc.with_field(field) from None
        if exc.field == "duration":
            raise type(exc)(f"the record lasts {duration:.3g} s: {exc.message}", field="excitation") from None
        raise
    samples = int(setup.excitation.duration * setup.fs + 1e-9) + 1
    if samples < MIN_CONTROLLER_SAMPLES:  # given for no controller strategy, it is still a mistake
        raise InputError(f"the controller would sample {samples} time(s) in the {setup.excitation.duration:g} s "
                         f"record; it needs at least {MIN_CONTROLLER_SAMPLES}", field="control.fs")


def run(setup: SemiActiveSetup, strategies: list[str], progress=None) -> StudyResult:
    """Run the strategies; the result's data is the ``summary.json`` content."""
    if isinstance(setup, structure_workflow.StructureSetup):
        return structure_workflow.run(setup, strategies, progress)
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
