"""``aseismic simulate`` on any structure: an FE model's matrices and any number of devices.

Chosen by ``aseismic simulate`` when the config's ``[structure]`` reads matrices from files or
names DOFs, or when it lists devices as ``[[device]]``::

    [structure]
    mass = "M.txt"             # a matrix file (aseismic.io.read_matrix) or an inline matrix / list
    stiffness = "K.txt"
    damping = "C.txt"          # or rayleigh = { modes = [1, 6], ratio = 0.02 }, or modal = 0.02
    ground_dofs = [2, 7, 10]   # 1-based rows moved by the ground; or ground_influence = "r.txt"
    modes = 20                 # optional: keep this many modes for the runs with nonlinear devices
    [structure.dofs]           # outputs x_NAME, v_NAME, a_NAME (absolute)
    roof = 64
    [structure.drifts]         # NAME, NAME_dot: [upper, lower], 0 = the ground
    d1 = [7, 0]
    [[device]]
    type = "viscous"           # or "mr-damper" (preset or parameters, voltage, v_max, count)
    name = "brace-1"           # optional, default device1, device2, …: its force is f_NAME
    coefficient = 5.0e6        # N·s/m
    between = [7, 0]           # 1-based DOFs, 0 = the ground
    [[story]]                  # a yielding story (Bouc-Wen): its hysteretic part leaves K
    between = [7, 0]
    stiffness = 2.0e8          # N/m, the story's initial stiffness inside K
    yield_drift = 0.01         # m
    post_yield_ratio = 0.1     # and n = 2, beta_share = 0.5 by default

DOFs are 1-based here, as an FE program numbers its rows; the Python API is 0-based. Viscous
dampers are linear and go into the damping matrix, so a structure with only those is solved
exactly, mode by mode, at the record's step (:func:`aseismic.simulation.modal_response`). MR
dampers run in the compiled loop on the structure (or its ``modes`` lowest modes). Strategies:
``none`` (every device passive at its ``voltage``, default 0 V), ``passive-off`` (0 V),
``passive-on`` (``v_max``), and one controller for all the dampers: ``clipped-optimal`` (an LQG
design with one control input per ``[[device]]`` entry, the ``count`` dampers of an entry sharing
it), ``lyapunov``, ``maximum-energy``, ``bang-bang`` and ``modulated-friction`` (the laws of
:mod:`aseismic.design.switching`). Without a ``[control]`` section the run is ``none``. Yielding
stories run in the compiled loop beside the dampers; the result then holds their hysteresis loops
(``hysteresis-loops``) and the energy balance of each run (``energy``: input, kinetic, strain,
damping, devices and stories' work, hysteretic dissipation, balance; J).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aseismic._validate import non_negative, positive
from aseismic.design import CRITERIA, ResponseHistory, evaluation_criteria, lqg_controller
from aseismic.design.switching import (
    absolute_rate_demands,
    deformation_demands,
    lyapunov_demands,
    stroke_rate_demands,
)
from aseismic.digital import DigitalController
from aseismic.errors import InputError
from aseismic.io.matrices import read_matrix
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.semiactive import ClippedOptimal, ConstantVoltage, DissipativeSwitch, ModulatedFriction
from aseismic.signals import GROUND_ACCELERATION
from aseismic.simulation import PlacedDevice, modal_response, simulate
from aseismic.simulation.energy import energy_balance
from aseismic.structures import (
    BilinearStory,
    BoucWenStory,
    LinearStructure,
    RayleighDamping,
    ground_influence,
    hysteretic_energy,
)
from aseismic.units import G
from aseismic.workflows.config import Section
from aseismic.workflows.sections import DEFAULT_OUTPUT, CriteriaSettings, criteria_settings, damper_model, excitation

PASSIVE = ("none", "passive-off", "passive-on")
CONTROLLED = ("clipped-optimal", "lyapunov", "maximum-energy", "bang-bang", "modulated-friction")
ACTIVE = "active"  # the actuators driven by an H2/LQG controller, the MR dampers at 0 V
STRATEGIES = (*PASSIVE, *CONTROLLED, ACTIVE)
DEVICE_TYPES = ("viscous", "mr-damper", "actuator")
STRUCTURE_KEYS = {"ground_dofs", "ground_influence", "dofs", "drifts", "rayleigh", "modal", "modes"}


def is_structure_config(table: dict) -> bool:
    """Whether a config describes a structure by its matrices and DOFs (this module) rather than a
    shear building with one device (:mod:`aseismic.workflows.simulate`)."""
    structure = table.get("structure")
    if isinstance(table.get("device"), list):
        return True
    if not isinstance(structure, dict):
        return False
    return bool(STRUCTURE_KEYS & set(structure)) or any(isinstance(structure.get(key), str)
                                                        for key in ("mass", "stiffness", "damping"))


@dataclass(frozen=True)
class MrDevice:
    """An MR damper entry: ``count`` identical dampers in parallel between two DOFs."""

    name: str
    model: object
    between: tuple
    count: int
    voltage: float
    v_max: float


@dataclass(frozen=True)
class ActuatorEntry:
    """An ``actuator`` entry: ``count`` identical ideal force actuators between two DOFs, each
    exerting the force (N) its controller demands; idle (no force) but under ``"active"``."""

    name: str
    between: tuple
    count: int


@dataclass(frozen=True)
class YieldingStory:
    """A ``[[story]]`` entry: a Bouc–Wen or bilinear story between two DOFs (its force channel
    ``f_NAME``)."""

    name: str
    between: tuple
    story: BoucWenStory | BilinearStory


@dataclass(frozen=True)
class ControlSettings:
    """``[control]``: what the controlled strategies measure and weigh.

    ``measurements`` (default: every named DOF's absolute acceleration), ``weights`` on named
    outputs (default: the last named DOF's acceleration; Q of the clipped-optimal LQG design and of
    the Lyapunov law), ``r`` (the LQG control weight, required for clipped-optimal), ``noise_ratio``
    (γ of the Kalman estimators), ``fs`` (Hz, the controller's ZOH rate) and
    ``friction_gain`` (``g_n``, N/m, required for modulated-friction).
    """

    measurements: tuple[str, ...]
    weights: dict
    r: float | None = None
    noise_ratio: float = 50.0
    fs: float = 1000.0
    friction_gain: float | None = None


@dataclass(frozen=True)
class StructureSetup:
    """What a structure config describes: the structure with its viscous dampers folded in, its MR
    dampers, the record, the strategies, the structure used for the nonlinear runs and the control
    settings."""

    structure: LinearStructure
    nonlinear_structure: LinearStructure
    dampers: tuple[MrDevice, ...]
    excitation: object
    strategies: tuple[str, ...]
    control: ControlSettings | None = None
    bare_structure: LinearStructure | None = None
    criteria: CriteriaSettings | None = None
    viscous_count: int = 0
    stories: tuple[YieldingStory, ...] = ()
    design_structure: LinearStructure | None = None
    actuators: tuple[ActuatorEntry, ...] = ()


def _matrix(section: Section, key: str, base: Path, required: bool = True):
    value = section.get(key, required=required)
    if isinstance(value, str):
        return read_matrix(value, base=base, field=section.field(key))
    return value


def _one_based(value, field: str, allow_ground: bool = False) -> int | None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"must be a 1-based DOF number, got {value!r}", field=field)
    if value == 0 and allow_ground:
        return None
    if value < 1:
        raise InputError(f"must be a DOF number >= 1{' (0: the ground)' if allow_ground else ''}, got {value}",
                         field=field)
    return value - 1


def _pair(value, field: str) -> tuple:
    if not isinstance(value, list) or len(value) != 2:
        raise InputError(f"must be [upper, lower] DOF numbers (0: the ground), got {value!r}", field=field)
    return tuple(_one_based(dof, field, allow_ground=True) for dof in value)


def _damping_options(section: Section, base: Path) -> dict:
    rayleigh = section.get("rayleigh")
    if rayleigh is not None:
        table = Section(rayleigh, section.field("rayleigh"))
        modes = table.get("modes", required=True)
        ratio = table.number("ratio", required=True)
        table.done()
        if not isinstance(modes, list) or len(modes) != 2:
            raise InputError(f"must be two mode numbers, e.g. [1, 6], got {modes!r}", field=table.field("modes"))
        rayleigh = RayleighDamping(tuple(modes), ratio)
    return {"damping": _matrix(section, "damping", base, required=False), "rayleigh": rayleigh,
            "modal_damping": section.get("modal")}


def _structure(section: Section, base: Path) -> tuple[LinearStructure, int | None]:
    mass, stiffness = _matrix(section, "mass", base), _matrix(section, "stiffness", base)
    damping = _damping_options(section, base)
    ground = {"ground_influence": _matrix(section, "ground_influence", base, required=False)}
    dofs_given = section.get("ground_dofs")
    dofs = Section(section.get("dofs", {}), section.field("dofs"))
    drifts = Section(section.get("drifts", {}), section.field("drifts"))
    modes = section.typed("modes", int)
    section.done()
    named = {key: _one_based(value, dofs.field(key)) for key, value in dofs.table.items()}
    named_drifts = {key: _pair(value, drifts.field(key)) for key, value in drifts.table.items()}
    try:
        if dofs_given is not None:
            if ground["ground_influence"] is not None:
                raise InputError("give one of ground_dofs and ground_influence", field=section.field("ground_dofs"))
            rows = [_one_based(dof, f"{section.field('ground_dofs')}[{k}]") for k, dof in enumerate(dofs_given)]
            ground["ground_influence"] = ground_influence(len(mass), rows)
        structure = LinearStructure(mass, stiffness, **damping, **ground, dofs=named, drifts=named_drifts)
    except InputError as exc:
        raise _within(exc, section.name) from None
    return structure, modes


def _within(exc: InputError, prefix: str) -> InputError:
    """A structure's own field (``mass``, ``dofs.roof``) as the config key ``structure.…``."""
    return exc if (exc.field or "").startswith(prefix) else exc.within(prefix)


def _devices(entries, structure: LinearStructure) -> tuple[dict, list[MrDevice], list[ActuatorEntry], int]:
    """The viscous dampers (name → (between, total coefficient)), the MR damper entries, the
    actuator entries, and the number of viscous dampers (their counts summed)."""
    if isinstance(entries, dict):
        entries = [entries]
    viscous, dampers, actuators, viscous_count = {}, [], [], 0
    for number, entry in enumerate(entries or [], start=1):
        section = Section(entry, f"device[{number}]")
        kind = section.typed("type", str, required=True)
        if kind not in DEVICE_TYPES:
            raise InputError(f"unknown device type {kind!r}; choose from {list(DEVICE_TYPES)}",
                             field=section.field("type"))
        between = _pair(section.get("between", required=True), section.field("between"))
        structure.force_location(between, section.field("between"))  # in range, both ends with mass
        count = section.typed("count", int, 1)
        if count < 1:
            raise InputError(f"must be >= 1, got {count}", field=section.field("count"))
        name = section.typed("name", str, f"device{number}")
        if name in viscous or name in {entry.name for entry in [*dampers, *actuators]}:
            raise InputError(f"names another device too: {name!r}", field=section.field("name"))
        if kind == "viscous":
            coefficient = non_negative(section.number("coefficient", required=True), section.field("coefficient"))
            viscous[name] = (between, count * coefficient)
            viscous_count += count
        elif kind == "actuator":
            actuators.append(ActuatorEntry(name, between, count))
        else:
            model = damper_model(section)
            dampers.append(MrDevice(name, model, between, count, section.number("voltage", 0.0),
                                    section.number("v_max", 2.25)))
        section.done()
    return viscous, dampers, actuators, viscous_count


STORY_TYPES = {"bouc-wen": (BoucWenStory, ("n", "beta_share")), "bilinear": (BilinearStory, ())}
"""``[[story]]`` types: the class and its keys beyond ``stiffness``, ``yield_drift`` and ``post_yield_ratio``."""


def _stories(entries, structure: LinearStructure) -> list[YieldingStory]:
    """``[[story]]``: yielding stories with ``between``, ``stiffness`` (N/m, initial),
    ``yield_drift`` (m) and ``post_yield_ratio``; ``type = "bouc-wen"`` (the default, with ``n``
    and ``beta_share``: :class:`aseismic.structures.BoucWenStory`) or ``"bilinear"``
    (:class:`aseismic.structures.BilinearStory`)."""
    stories = []
    for number, entry in enumerate(entries or [], start=1):
        section = Section(entry, f"story[{number}]")
        kind = section.typed("type", str, "bouc-wen")
        if kind not in STORY_TYPES:
            raise InputError(f"unknown story type {kind!r}; one of {sorted(STORY_TYPES)}",
                             field=section.field("type"))
        story_class, extra = STORY_TYPES[kind]
        name = section.typed("name", str, f"story{number}")
        between = _pair(section.get("between", required=True), section.field("between"))
        structure.force_location(between, section.field("between"))
        values = {key: section.number(key, required=key in ("stiffness", "yield_drift"))
                  for key in ("stiffness", "yield_drift", "post_yield_ratio", *extra)}
        try:
            story = story_class(**{key: value for key, value in values.items() if value is not None})
        except InputError as exc:
            raise exc.within(section.name) from None
        section.done()
        stories.append(YieldingStory(name, between, story))
    return stories


def _yielding(structure: LinearStructure, stories: list[YieldingStory]) -> LinearStructure:
    """The structure with each yielding story's hysteretic part ``(1 − a) k`` taken out of ``K``:
    the given matrix is the elastic one, and that part now acts through the story's element."""
    for number, entry in enumerate(stories, start=1):
        hysteretic = entry.story.stiffness - entry.story.linear_stiffness
        structure = structure.with_stiffness_removed(entry.between, hysteretic, f"story[{number}].stiffness")
    return structure


def load(table: dict, base: Path) -> tuple[StructureSetup, list[str], Path]:
    """The setup, strategies and output directory of a structure config (see the module docstring).

    Parameters
    ----------
    table : dict
        The config file's content.
    base : pathlib.Path
        The config's folder: relative matrix and record paths are taken from it.

    Returns
    -------
    tuple
        The :class:`StructureSetup`, the strategy names and the output directory.

    Raises
    ------
    InputError
        Any bad key, named as written (``structure.dofs.roof``, ``device[2].between``, …).
    """
    root = Section(table, "")
    structure, modes = _structure(root.section("structure"), base)
    bare = structure
    motion = excitation(root.section("excitation"), base)
    viscous, dampers, actuators, viscous_count = _devices(root.get("device", []), structure)
    structure = structure.with_viscous_dampers(viscous)
    stories = _stories(root.get("story", []), structure)
    elastic, structure = structure, _yielding(structure, stories)
    try:
        nonlinear = structure.reduced(modes) if modes else structure
        design = elastic.reduced(modes) if modes else elastic
    except InputError as exc:
        raise exc.within("structure") from None
    control = root.section("control", required=False)
    strategies = control.names("strategies", ["none"], choices=STRATEGIES)
    settings = _control_settings(control, structure, strategies, dampers, actuators)
    control.done()
    criteria = criteria_settings(root.section("criteria", required=False), len(structure.drifts),
                                 G * structure.ground_mass[GROUND_ACCELERATION], "named drift ([structure.drifts])")
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    output.done()
    root.done()
    setup = StructureSetup(structure, nonlinear, tuple(dampers), motion, tuple(strategies), settings, bare,
                           criteria, viscous_count, tuple(stories), design, tuple(actuators))
    return setup, list(strategies), directory


def _control_settings(control: Section, structure: LinearStructure, strategies, dampers,
                      actuators) -> ControlSettings:
    controlled = [name for name in strategies if name in CONTROLLED]
    if controlled and not dampers:
        raise InputError(f"{controlled} need at least one mr-damper [[device]]", field=control.field("strategies"))
    if ACTIVE in strategies and not actuators:
        raise InputError(f"{ACTIVE!r} needs at least one actuator [[device]]", field=control.field("strategies"))
    controlled += [ACTIVE] if ACTIVE in strategies else []
    dofs = list(structure.dofs)
    measurements = control.names("measurements", [f"a_{name}" for name in dofs])
    weights = control.table_of_numbers("weights", {f"a_{dofs[-1]}": 1.0} if dofs else None)
    r = control.number("r")
    for strategy in ("clipped-optimal", ACTIVE):
        if strategy in strategies and r is None:
            raise InputError(f"is required for {strategy}: the LQG control weight (its scale is the structure's)",
                             field=control.field("r"))
    friction_gain = control.number("friction_gain")
    if "modulated-friction" in strategies and friction_gain is None:
        raise InputError("is required for modulated-friction: g_n, the friction force per metre of the last excursion "
                         "(N/m)", field=control.field("friction_gain"))
    if controlled and (not measurements or not weights):
        raise InputError("name DOFs ([structure.dofs]) or give measurements and weights", field=control.name)
    return ControlSettings(tuple(measurements), dict(weights or {}), r, control.number("noise_ratio", 50.0),
                           control.number("fs", 1000.0),
                           None if friction_gain is None else positive(friction_gain, control.field("friction_gain")))


def _voltage(damper: MrDevice, strategy: str) -> float:
    return {"none": damper.voltage, "passive-off": 0.0, "passive-on": damper.v_max}[strategy]


LAWS = {"clipped-optimal": ClippedOptimal, "lyapunov": DissipativeSwitch, "maximum-energy": DissipativeSwitch,
        "bang-bang": DissipativeSwitch, "modulated-friction": ModulatedFriction}
"""Each controlled strategy's command law; its controller's outputs are the laws' demands."""


def _laws(setup: StructureSetup, plant, forces: list[str], strategy: str):
    """Each damper's command law and the controller computing their demands, for ``strategy``."""
    if strategy in PASSIVE:
        return [ConstantVoltage(_voltage(damper, strategy)) for damper in setup.dampers], None
    system = _demand_system(setup, plant, forces, strategy)
    laws = [LAWS[strategy](damper.v_max, demand) for damper, demand in zip(setup.dampers, system.output_labels)]
    return laws, DigitalController(system, fs=setup.control.fs, method="zoh")


def _demand_system(setup: StructureSetup, plant, forces: list[str], strategy: str):
    """The linear controller whose outputs (one per damper, in ``forces``' order) ``strategy``'s law
    reads: the LQG desired forces, or a switching law's signals (:mod:`aseismic.design.switching`)."""
    settings = setup.control
    rates = {force: f"stroke_{force}_dot" for force in forces}
    if strategy == "clipped-optimal":
        return lqg_controller(plant, measurements=list(settings.measurements), control=forces,
                              disturbance=GROUND_ACCELERATION, weights=settings.weights, control_weight=settings.r,
                              noise_ratio=settings.noise_ratio).controller
    if strategy == "lyapunov":
        return lyapunov_demands(plant, controls=forces, measurements=list(settings.measurements),
                                disturbance=GROUND_ACCELERATION, weights=settings.weights,
                                noise_ratio=settings.noise_ratio)
    if strategy == "maximum-energy":
        return stroke_rate_demands(rates)
    if strategy == "modulated-friction":
        return deformation_demands({force: f"stroke_{force}" for force in forces},
                                   {force: settings.friction_gain for force in forces})
    gains = {force: setup.nonlinear_structure.ground_gain(damper.between)
             for force, damper in zip(forces, setup.dampers)}
    return absolute_rate_demands(rates, gains, f"a_{GROUND_ACCELERATION}")  # bang-bang


def _run_one(setup: StructureSetup, strategy: str):
    """The response under ``strategy`` and its controller (None for a passive one). The
    controllers are designed on the elastic structure (the yielding stories' initial stiffness)."""
    if not setup.dampers and not setup.stories and not setup.actuators:
        return modal_response(setup.structure.state_space(), setup.excitation), None
    dampers = {f"f_{damper.name}": damper.between for damper in setup.dampers}
    stories = {f"f_{entry.name}": entry.between for entry in setup.stories}
    actuators = {f"f_{entry.name}": entry.between for entry in setup.actuators}
    counts = {f"f_{entry.name}": entry.count for entry in [*setup.dampers, *setup.actuators]}
    plant = _in_parallel(setup.nonlinear_structure.state_space({**dampers, **stories, **actuators}), counts)
    design_plant = _in_parallel(setup.design_structure.state_space({**dampers, **actuators}), counts)
    if strategy == ACTIVE:
        laws = [ConstantVoltage(0.0)] * len(dampers)
        controller, direct = _active(setup, design_plant, list(actuators))
    else:
        (laws, controller), direct = _laws(setup, design_plant, list(dampers), strategy), {}
    models = [damper.model for damper in setup.dampers] + [entry.story.model() for entry in setup.stories]
    laws = laws + [ConstantVoltage(0.0)] * len(setup.stories)
    devices = [PlacedDevice(model, force_input=force, displacement=f"stroke_{force}", velocity=f"stroke_{force}_dot",
                            law=law) for model, force, law in zip(models, [*dampers, *stories], laws)]
    return simulate(plant, setup.excitation, devices=devices, controller=controller, direct=direct), controller


def _active(setup: StructureSetup, plant, forces: list[str]):
    """The H2/LQG controller driving the actuators (one control input per ``actuator`` entry, from
    ``[control]``'s measurements, weights and r) and its demand of each actuator force."""
    settings = setup.control
    design = lqg_controller(plant, measurements=list(settings.measurements), control=forces,
                            disturbance=GROUND_ACCELERATION, weights=settings.weights, control_weight=settings.r,
                            noise_ratio=settings.noise_ratio)
    controller = DigitalController(design.controller, fs=settings.fs, method="zoh")
    return controller, dict(zip(forces, design.controller.output_labels))


def _in_parallel(plant, counts: dict[str, int]):
    """The plant with each damper's force input multiplied by its ``count``: ``count`` identical
    dampers between the same DOFs move alike and carry one force each, so the structure feels
    ``count·f`` while the device channel reports one damper's ``f``."""
    import control as ct

    gains = np.array([counts.get(name, 1) for name in plant.input_labels], dtype=float)
    return ct.ss(plant.A, np.asarray(plant.B) * gains, plant.C, np.asarray(plant.D) * gains,
                 inputs=plant.input_labels, outputs=plant.output_labels, states=plant.state_labels, name=plant.name)


def run(setup: StructureSetup, strategies: list[str], progress=None) -> StudyResult:
    """Run the strategies; the result's data is the ``summary.json`` content: each strategy's peaks
    and rms of every named output and device force (SI).

    Parameters
    ----------
    setup : StructureSetup
        From :func:`load`.
    strategies : list of str
        Names from ``STRATEGIES``.
    progress : callable, optional
        Called with each strategy's name as it starts.

    Returns
    -------
    StudyResult
        ``data = {"units": "SI", "cases": {strategy: {"peaks": …, "rms": …}}, "provenance": …}``.
    """
    cases, criteria, energy, responses = {}, {}, {}, {}
    uncontrolled = _history(setup, _uncontrolled(setup), {}) if setup.criteria is not None else None
    for strategy in strategies:
        if progress is not None:
            progress(strategy)
        response, controller = _run_one(setup, strategy)
        responses[strategy] = response
        names = [name for name in response.channels if not name.endswith("_command")]
        cases[strategy] = {"peaks": response.peaks(names), "rms": response.rms(names)}
        if setup.criteria is not None:
            criteria[strategy] = _criteria(setup, _history(setup, response, _strokes(setup)), uncontrolled, controller)
        if setup.stories:
            energy[strategy] = _energy(setup, response)
    details = provenance(setup.excitation, structure=setup.structure.name, dofs=setup.structure.n_dofs,
                         coordinates=setup.structure.n_coordinates,
                         nonlinear_coordinates=setup.nonlinear_structure.n_coordinates,
                         viscous_dampers={k: v[1] for k, v in setup.structure.viscous_dampers.items()},
                         mr_dampers=[d.name for d in setup.dampers], strategies=list(strategies))
    data = {"units": "SI", "cases": cases, **({"criteria": criteria} if criteria else {}),
            **({"energy": energy} if energy else {}), "provenance": details}
    tables = [_criteria_table(criteria)] if criteria else []
    return StudyResult(name="simulate", tables=tables, data=data, figures=_loops(setup, responses),
                       provenance=details)


def _criteria_table(criteria: dict[str, dict[str, float]]) -> Table:
    """The benchmark criteria by strategy, one row per criterion (``aseismic.design.criteria``)."""
    strategies = list(criteria)
    keys = [key for key in CRITERIA if key in criteria[strategies[0]]]
    rows = [Row(key, [criteria[strategy][key] for strategy in strategies], [None] * len(strategies)) for key in keys]
    return Table("criteria", "Evaluation criteria (controlled / uncontrolled; counts)", strategies, rows)


def _uncontrolled(setup: StructureSetup):
    """The bare structure's response (no device; its yielding stories, if any), the reference of
    the criteria."""
    if not setup.stories:
        return modal_response(setup.bare_structure.state_space(), setup.excitation)
    bare = _yielding(setup.bare_structure, list(setup.stories))
    alone = dataclasses.replace(setup, dampers=(), structure=bare, nonlinear_structure=bare, design_structure=bare)
    return _run_one(alone, "none")[0]


def _energy(setup: StructureSetup, response) -> dict[str, float] | None:
    """The energy balance at the end of the run (J), when every DOF with mass is named; the
    devices' term holds the MR dampers' and the yielding stories' work (the viscous dampers are in
    the damping term, being in C), ``hysteretic`` what the stories dissipated by yielding."""
    elements = [*[damper.name for damper in setup.dampers], *[entry.name for entry in setup.stories]]
    channels = {f"f_{name}": f"stroke_f_{name}" for name in elements}
    try:
        energies = energy_balance(setup.structure, response, setup.excitation, channels)
    except InputError:
        return None
    final = {key: float(values[-1]) for key, values in energies.items()}
    final["hysteretic"] = sum(hysteretic_energy(entry.story, response[f"stroke_f_{entry.name}"],
                                                response[f"f_{entry.name}"], response.time)
                              for entry in setup.stories)
    return final


def _loops(setup: StructureSetup, responses: dict) -> dict[str, FigureSpec]:
    """Each yielding story's force (its linear and hysteretic parts) against its drift, by strategy."""
    if not setup.stories:
        return {}
    panels = []
    for entry in setup.stories:
        force, stroke = f"f_{entry.name}", f"stroke_f_{entry.name}"
        curves = [Curve(strategy, r[stroke], r[force] + entry.story.linear_stiffness * r[stroke])
                  for strategy, r in responses.items()]
        panels.append(Panel(f"{entry.name} force (N)", curves, xlabel="drift (m)"))
    return {"hysteresis-loops": FigureSpec("Yielding stories: hysteresis loops", panels, share_x=False)}


def _strokes(setup: StructureSetup) -> dict[str, str]:
    """Each device's force channel → its stroke channel."""
    strokes = {f"f_{name}": f"stroke_{name}" for name in setup.structure.viscous_dampers}
    strokes.update({f"f_{entry.name}": f"stroke_f_{entry.name}" for entry in [*setup.dampers, *setup.actuators]})
    return strokes


def _history(setup: StructureSetup, response, strokes: dict[str, str]) -> ResponseHistory | None:
    """The run's responses as the benchmark criteria read them (None without ``[criteria]``); an
    idle actuator (no force channel: the run did not drive it) is left out of the devices' rows."""
    if setup.criteria is None:
        return None
    dofs = list(setup.structure.dofs)
    strokes = {force: stroke for force, stroke in strokes.items() if force in response.channels}

    def rows(names):
        return np.array([response[name] for name in names]).reshape(len(names), len(response.time))

    energies = [hysteretic_energy(entry.story, response[f"stroke_f_{entry.name}"], response[f"f_{entry.name}"],
                                  response.time) for entry in setup.stories] or None
    return ResponseHistory(float(response.time[1] - response.time[0]), drifts=rows(list(setup.structure.drifts)),
                           accelerations=rows([f"a_{d}" for d in dofs]), displacements=rows([f"x_{d}" for d in dofs]),
                           velocities=rows([f"v_{d}" for d in dofs]), base_shear=rows(["base_shear"]),
                           forces=rows(list(strokes)), strokes=rows(list(strokes.values())),
                           stroke_rates=rows([f"{name}_dot" for name in strokes.values()]),
                           hysteretic_energy=energies)


def _criteria(setup: StructureSetup, history, uncontrolled, controller) -> dict[str, float]:
    devices = setup.viscous_count + sum(entry.count for entry in [*setup.dampers, *setup.actuators])
    sensors = 0 if controller is None else len(controller.inputs)
    states = 0 if controller is None else controller.A.shape[0]
    return evaluation_criteria([history], [uncontrolled], story_heights=setup.criteria.story_heights,
                               seismic_weight=setup.criteria.seismic_weight, devices=devices, sensors=sensors,
                               controller_states=states, yield_drifts=_yield_drifts(setup))


def _yield_drifts(setup: StructureSetup) -> list[float] | None:
    """Each named drift's yield drift, when every named drift is a yielding story's (the ductility
    criterion); None otherwise."""
    yielding = {entry.between: entry.story.yield_drift for entry in setup.stories}
    drifts = list(setup.structure.drifts.values())
    if not drifts or any(pair not in yielding for pair in drifts):
        return None
    return [yielding[pair] for pair in drifts]
