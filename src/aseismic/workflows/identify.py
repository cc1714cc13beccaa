"""``aseismic identify CONFIG.toml``: a control-design model from shake-table tests.

The config names the data file (HDF5 or .mat, one test per excited input), one file per test
(``[[test]]`` entries, CSV/TSV, .mat or HDF5) or an analyzer's measured responses (``[[frf]]``
entries, one CSV/TSV per input, with coherence), and optionally a channel map that turns the lab's
columns into the package's signals in SI (:mod:`aseismic.workflows.records`), the inputs and outputs,
the fit, the reduction (with the refit of the reduced model to the measurements, on unless
``reduction.refit = false``), the CSI option and the output directory; ``docs/identification.md`` has the
schema and ``examples/identify/`` an example. The run writes ``model.h5`` and ``model.mat`` (the
reduced model), ``fit.json`` (modes, column fits, error figures) and one Bode figure per transfer
function (measured, full and reduced).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from aseismic._validate import integer_in, non_negative, positive
from aseismic.errors import InputError, InputTypeError
from aseismic.identify.linear import HOLD_OPTIONS, CsiOption, LinearIdentification, identify_linear, response_errors
from aseismic.identify.realize import modal_properties
from aseismic.io.models import write_model
from aseismic.measure.faults import Fault, Screen, fault_mask
from aseismic.measure.transfer import FrequencyResponse, estimate_transfer
from aseismic.provenance import provenance
from aseismic.report.bode import bode_figures
from aseismic.results import StudyResult
from aseismic.structures import GROUND_INPUT
from aseismic.workflows.config import Section, read_toml
from aseismic.workflows.records import FrfSource, RecordSource, load_frfs, load_source

__all__ = ["IdentifySetup", "load", "run", "write"]

DEFAULT_OUTPUT = "aseismic-out/identify"
COHERENCE_THRESHOLD = 0.9
FAULT_OPTIONS = ("exclude", "keep")
"""``faults = "exclude"`` (default): the faulty stretches of the channels a test's estimate uses
are left out of it; ``"keep"``: they are only reported."""


@dataclasses.dataclass(frozen=True)
class IdentifySetup:
    """Everything a config file says, resolved: paths absolute, defaults filled in."""

    data: RecordSource | FrfSource
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    band: tuple[float, float] | None
    n_poles: dict
    zeros: dict
    averages: int
    overlap: float
    order: int
    weights: dict
    csi: CsiOption | None
    directory: Path
    refit: bool = True
    faults: str = "exclude"
    hold: dict = dataclasses.field(default_factory=dict)


def load(path) -> IdentifySetup:
    """The setup a config file describes (errors name the offending key)."""
    path = Path(path)
    root = Section(read_toml(path), "")
    data = load_frfs(root, path) if "frf" in root.table else load_source(root, path)
    inputs = tuple(_names(root, "inputs"))
    outputs = tuple(_names(root, "outputs"))
    fit = root.section("fit")
    band = fit.band("band")
    poles = _per_input(fit, "poles", inputs, required=True, check=_degree)
    zeros = _per_input(fit, "zeros", inputs, required=False, check=_degree)
    hold = _per_input(fit, "hold", inputs, required=False, check=_hold)
    averages = integer_in(fit.get("averages", required=True), 1, 10**6, "fit.averages")
    overlap = non_negative(fit.get("overlap", 0.0), "fit.overlap")
    if overlap >= 1.0:
        raise InputError(f"must be below 1 (the fraction shared by consecutive segments), got {overlap:g}",
                         field="fit.overlap")
    fit.done()
    reduction = root.section("reduction")
    order = integer_in(reduction.get("order", required=True), 1, 10**6, "reduction.order")
    weights = _per_input(reduction, "weights", inputs, required=False, check=positive)
    refit = reduction.typed("refit", bool, True)
    reduction.done()
    csi = _csi(root.section("csi", required=False), inputs, outputs)
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    output.done()
    faults = _fault_option(root)
    root.done()
    return IdentifySetup(data, inputs, outputs, band, poles, zeros, averages,
                         overlap, order, weights, csi, directory, refit, faults, hold)


def _fault_option(root: Section) -> str:
    value = root.typed("faults", str, "exclude")
    if value not in FAULT_OPTIONS:
        raise InputError(f"must be one of {list(FAULT_OPTIONS)}, got {value!r}", field="faults")
    return value


def _names(section: Section, key: str) -> list[str]:
    names = section.typed(key, list, required=True)
    if not names or not all(isinstance(n, str) for n in names) or len(set(names)) != len(names):
        raise InputTypeError(f"must be a list of distinct channel names, got {names!r}", field=section.field(key))
    return names


def _degree(value, field: str):
    """A polynomial degree: an integer, or a table output = integer (numerator degrees per output)."""
    if isinstance(value, dict):
        return {name: integer_in(v, 0, 200, f"{field}.{name}") for name, v in value.items()}
    return integer_in(value, 0, 200, field)


def _hold(value, field: str) -> str:
    """How an input reached the structure: one of :data:`~aseismic.identify.linear.HOLD_OPTIONS`."""
    if value not in HOLD_OPTIONS:
        raise InputError(f"must be one of {list(HOLD_OPTIONS)}, got {value!r}", field=field)
    return value


def _per_input(section: Section, key: str, inputs, required: bool, check) -> dict:
    """One value per input (a table input = value, or one value for every input), each by ``check``."""
    value = section.get(key, required=required)
    if value is None:
        return {}
    if not isinstance(value, dict):
        check(value, section.field(key))
        value = dict.fromkeys(inputs, value)
    else:
        value = {name: check(v, f"{section.field(key)}.{name}") for name, v in value.items()}
    unknown = sorted(set(value) - set(inputs))
    if unknown:
        raise InputError(f"names {unknown}, which are not among the inputs {list(inputs)}", field=section.field(key))
    if required and set(value) != set(inputs):
        raise InputError(f"needs a value for every input {list(inputs)}", field=section.field(key))
    return value


def _csi(section: Section, inputs, outputs) -> CsiOption | None:
    force = section.typed("force", str)
    if force is None:
        section.done()
        return None
    if force not in outputs:
        raise InputError(f"{force!r} is not among the outputs {list(outputs)}", field="csi.force")
    given = "inputs" in section.table
    commands = section.names("inputs", [name for name in inputs if name != GROUND_INPUT], allow_empty=True)
    for name in commands:
        if name not in inputs:
            raise InputError(f"{name!r} is not among the inputs {list(inputs)}", field="csi.inputs")
    if not [name for name in commands if name != GROUND_INPUT]:
        raise InputError(f"needs a command input (an input other than {GROUND_INPUT!r}) whose force is {force!r}; "
                         f"{'the list names none' if given else 'the inputs have none'}",
                         field="csi.inputs" if given else "csi")
    poles = section.get("poles")
    section.done()
    return CsiOption(force, tuple(commands), None if poles is None else integer_in(poles, 1, 200, "csi.poles"))


def measure(setup: IdentifySetup, faults: list | None = None) -> dict[str, FrequencyResponse]:
    """The H1 estimates, one per input, from the test that excites it. The faults found in the
    tests used (:mod:`aseismic.measure.faults`) are appended to ``faults`` as
    ``(fault, left_out)``; with ``setup.faults == "exclude"`` those in the excited channel or an
    output are left out of the estimate."""
    if isinstance(setup.data, FrfSource):
        return setup.data.responses(setup.inputs, setup.outputs)
    screen = Screen()
    tests, _ = setup.data.read(lambda: screen)
    by_input = {}
    for record in tests.values():
        if record.excited in setup.inputs:
            if record.excited in by_input:
                raise InputError(f"tests {by_input[record.excited].name!r} and {record.name!r} both excite "
                                 f"{record.excited!r}", field="data")
            by_input[record.excited] = record
    responses = {}
    for name in setup.inputs:
        if name not in by_input:
            raise InputError(f"no test excites input {name!r} (tests excite "
                             f"{sorted({r.excited for r in tests.values()})})", field="inputs")
        record = by_input[name]
        missing = [o for o in setup.outputs if o not in record.channels]
        if missing:
            raise InputError(f"test {record.name!r} lacks output channel(s) {missing}", field="outputs")
        found = screen.faults.get(record.name, [])
        used = (record.excited, *setup.outputs)
        mask = fault_mask(found, len(record), channels=used) if setup.faults == "exclude" else None
        if faults is not None:
            faults += [(f, setup.faults == "exclude" and (f.channel in used or f.channel == "*")) for f in found]
        if mask is not None and not mask.any():
            mask = None
        try:
            responses[name] = estimate_transfer(record, setup.outputs, averages=setup.averages,
                                                overlap=setup.overlap, exclude=mask)
        except InputError as exc:
            if exc.field in ("averages", "overlap"):
                raise exc.with_field(f"fit.{exc.field}") from None
            raise
    return responses


def run(setup: IdentifySetup, progress=None) -> tuple[LinearIdentification, StudyResult]:
    """Estimate, fit, stack and reduce; the result's data is the ``fit.json`` content."""
    if progress:
        progress("transfer functions")
    faults: list[tuple[Fault, bool]] = []
    responses = measure(setup, faults)
    if progress:
        progress("rational fits and reduction")
    try:
        found = identify_linear(responses, setup.n_poles, setup.order, setup.zeros, setup.weights, setup.band,
                                setup.csi, refit=setup.refit, hold=setup.hold or "auto")
    except InputError as exc:
        raise exc.with_field(_config_field(exc.field)) from None
    data = summary(setup, found)
    data["faults"] = fault_report(faults)
    return found, StudyResult(name="identify", data=data, figures=bode_figures(found),
                              provenance=provenance(data=str(setup.data)))


def fault_report(faults) -> list[dict]:
    """The ``faults`` entries of the JSON outputs: one per fault, with ``left_out`` (whether its
    samples were left out of the estimates or fits) and ``message`` (the warning line)."""
    return [{**fault.to_dict(), "left_out": bool(left_out)} for fault, left_out in faults]


def _config_field(field: str | None) -> str:
    """The config key of an ``identify_linear`` error's field (its ``n_poles`` is the config's ``poles``)."""
    parts = ["poles" if part == "n_poles" else part for part in (field or "").split(".")]
    return {"poles": "fit.", "zeros": "fit.", "band": "fit.", "hold": "fit.", "order": "reduction.",
            "weights": "reduction.", "csi": ""}.get(parts[0], "") + ".".join(parts)


def summary(setup: IdentifySetup, found: LinearIdentification) -> dict:
    """The ``fit.json`` content."""
    band = found.band
    models = [("full", found.full), ("reduced", found.reduced)]
    if found.refit:
        models.append(("truncated", found.truncated))
    errors = {kind: {name: response_errors(model, response, band, COHERENCE_THRESHOLD)
                     for name, response in found.measured.items()}
              for kind, model in models}
    columns = {}
    for name, fit in found.fits.items():
        frequencies, damping = modal_properties(fit.poles)
        columns[name] = {"poles": len(fit.denominator) - 1, "modes": _modes(frequencies, damping),
                         "real_poles_rad_s": [float(p.real) for p in fit.poles if abs(p.imag) < 1e-9 * abs(p)]}
    data = {
        "units": "SI; frequencies in Hz",
        "inputs": list(setup.inputs), "outputs": list(setup.outputs), "band_hz": list(band),
        "averages": {name: r.averages for name, r in found.measured.items()},
        "full_order": found.full.nstates, "reduced_order": found.reduced.nstates, "refit": found.refit,
        "hold": dict(found.holds),
        "modes": found.modes(), "columns": columns,
        "coherence_threshold": COHERENCE_THRESHOLD, "errors": errors,
    }
    if found.structure_poles.size:
        data["csi"] = {"force": setup.csi.force, "inputs": list(setup.csi.inputs),
                       "structure_modes": _modes(*modal_properties(found.structure_poles))}
    return data


def _modes(frequencies, damping) -> list[dict]:
    return [{"frequency_hz": float(f), "damping_ratio": float(z)} for f, z in zip(frequencies, damping)]


def write(found: LinearIdentification, result: StudyResult, directory) -> list[Path]:
    """Write model.h5, model.mat, fit.json, provenance.json and the Bode figures."""
    from aseismic.report import write_result

    def models(staging: Path) -> list[Path]:
        return [write_model(staging / "model.h5", found.reduced), write_model(staging / "model.mat", found.reduced)]

    return write_result(result, directory, data_name="fit.json", extra=models)
