"""``aseismic identify-device CONFIG.toml``: MR damper parameters from prescribed-motion tests.

The tests are in the HDF5/.mat layout of :mod:`aseismic.io.records` with channels ``x`` (m),
``v`` (V), ``f`` (N) and optionally ``xdot`` (m/s), or in the CSV layout of the prototype damper
tests, or one file per test (``[[test]]`` entries) read through a channel map
(:mod:`aseismic.workflows.records`). Each model named in ``models`` is fitted to the ``fit`` tests
(or to the first ``split`` of each) and judged on the ``validate`` tests (or the rest of each). The run writes
``parameters-<model>.json`` (a table that ``[device.parameters]`` of ``aseismic simulate``
accepts), ``norms.json`` (error norms, fit times), ``table-error-norms.*`` (as Table 7.1) and
force-time, force-displacement and force-velocity overlays per validation test (Figs. 7.13-7.17).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from aseismic._validate import finite_number, integer_in
from aseismic.devices import preset
from aseismic.errors import IdentificationError, InputError, InputTypeError
from aseismic.identify.damper import PRIOR, DamperFit, DamperTest, damper_norms, fit_damper, predict
from aseismic.measure.faults import Fault, Screen, clean_spans, fault_mask
from aseismic.provenance import provenance
from aseismic.results import Curve, FigureSpec, Panel, Row, StudyResult, Table
from aseismic.units import CM
from aseismic.workflows.config import Section, read_toml
from aseismic.workflows.identify import _fault_option as fault_option
from aseismic.workflows.identify import fault_report
from aseismic.workflows.records import load_source
from aseismic.workflows.sections import MODEL_TYPES

__all__ = ["DeviceSetup", "fit_case", "fit_models", "load", "run", "write"]

DEFAULT_OUTPUT = "aseismic-out/identify-device"
SIGNED_PARAMETERS = ("x0", "f0")  # offsets; every other damper parameter is a coefficient >= 0
DEFAULT_MODELS = ("generalized", "modified-bouc-wen", "bouc-wen", "gamota-filisko", "bingham")
CHANNELS = ("x", "xdot", "v", "f")
"""The channels of a damper test whose faults are left out of the fits and norms."""
COMMANDS = ("v",)
"""Command channels: clipped at 0 V and at the driver's maximum by design, checked for NaN only."""
MOTION = ("x", "xdot", "f")
"""The displacement, velocity and force whose consistency is checked (a fault's onset)."""
SHORTEST_PART = 0.1
"""Seconds: a stretch between faults shorter than this is left out with them."""


@dataclasses.dataclass(frozen=True)
class DeviceSetup:
    """A resolved config: the fitting and validation tests, the models and their fit settings."""

    fit_tests: tuple[DamperTest, ...]
    validation_tests: tuple[DamperTest, ...]
    models: tuple[str, ...]
    starts: dict
    bounds: dict
    fixed: dict
    max_evaluations: int
    directory: Path
    priors: dict = dataclasses.field(default_factory=dict)
    faults: tuple = ()
    """``(fault, left_out)`` for every fault found in the data (see :mod:`aseismic.measure.faults`)."""


def load(path) -> DeviceSetup:
    path = Path(path)
    root = Section(read_toml(path), "")
    source = load_source(root, path)
    models = tuple(root.names("models", list(DEFAULT_MODELS), choices=MODEL_TYPES))
    option = fault_option(root)
    records, faults = source.read(lambda: Screen(commands=COMMANDS, motion=MOTION))
    tests, found = {}, []
    for name, record in records.items():
        test = DamperTest.from_record(record)
        tests[name], left_out = _without_faults(test, faults[name], record.fs, option == "exclude")
        found += [(fault, fault in left_out) for fault in faults[name]]
    fit_names = _test_names(root, "fit_tests", tests, list(tests))
    validation_names = _test_names(root, "validation_tests", tests, [], allow_empty=True)
    fit = root.section("fit", required=False)
    split = fit.get("split")
    fit_tests = [part for name in fit_names for part in tests[name]]
    validation = [part for name in validation_names for part in tests[name]]
    if split is not None:
        fraction = finite_number(split, "fit.split")
        if not 0.0 < fraction < 1.0:
            raise InputError(f"must be between 0 and 1, got {fraction:g}", field="fit.split")
        validation += [t.part(fraction, 1.0, f"{t.name}[{fraction:g}:1]") for t in fit_tests]
        fit_tests = [t.part(0.0, fraction, f"{t.name}[0:{fraction:g}]") for t in fit_tests]
    starts = _per_model(fit.section("start", required=False), models, _start)
    bounds = _per_model(fit.section("bounds", required=False), models, lambda v, f: _table(v, f))
    fixed = _per_model(fit.section("fixed", required=False), models, lambda v, f: _strings(v, f))
    evaluations = integer_in(fit.get("max_evaluations", 60), 1, 10**5, "fit.max_evaluations")
    priors = _priors(fit, models)
    fit.done()
    output = root.section("output", required=False)
    directory = Path(output.typed("directory", str, DEFAULT_OUTPUT))
    output.done()
    root.done()
    return DeviceSetup(tuple(fit_tests), tuple(validation), models, starts, bounds, fixed, evaluations, directory,
                       priors, tuple(found))


def _without_faults(test: DamperTest, faults: list[Fault], fs: float, exclude: bool) -> tuple[list, list]:
    """``test`` as the parts between its faults (one part keeps the test's name, several are
    ``name#1``, ``name#2``, ...), and the faults left out; the whole test when ``exclude`` is
    false or it has no fault in the channels of :data:`CHANNELS`."""
    relevant = [f for f in faults if f.channel in CHANNELS or f.channel == "*"]
    if not exclude or not relevant:
        return [test], []
    mask = fault_mask(relevant, test.time.size)
    spans = clean_spans(mask, max(3, int(SHORTEST_PART * fs)))
    if not spans:
        raise InputError("the faults found leave no stretch to fit (use faults = \"keep\" to fit it as is)",
                         field=f"tests.{test.name}")
    parts = []
    for k, (a, b) in enumerate(spans):
        name = test.name if len(spans) == 1 else f"{test.name}#{k + 1}"
        parts.append(DamperTest(name, test.time[a:b], test.displacement[a:b], test.velocity[a:b],
                                test.voltage[a:b], test.force[a:b]))
    return parts, relevant


def _priors(fit: Section, models) -> dict:
    """``fit.prior``: one weight for every model, or a table of weights per model (default
    :data:`aseismic.identify.damper.PRIOR`)."""
    value = fit.get("prior")
    if value is None:
        return {}
    if isinstance(value, dict):
        section = fit.section("prior", required=False)
        return _per_model(section, models, lambda v, f: _prior(v, f))
    weight = _prior(value, "fit.prior")
    return {name: weight for name in models}


def _prior(value, field: str) -> float:
    weight = finite_number(value, field)
    if weight < 0:
        raise InputError(f"must be >= 0, got {weight:g}", field=field)
    return weight


def _test_names(root: Section, key: str, tests: dict, default: list, allow_empty: bool = False) -> list[str]:
    names = root.names(key, default, allow_empty=allow_empty)
    for name in names:
        if name not in tests:
            raise InputError(f"no test {name!r} in the data (tests: {sorted(tests)})", field=key)
    return names


def _per_model(section: Section, models, convert) -> dict:
    values = {}
    for key in list(section.table):
        if key not in MODEL_TYPES:
            raise InputError(f"unknown model {key!r}", field=section.field(key))
        values[key] = convert(section.get(key), section.field(key))
    section.done()
    return values


def _start(value, field: str):
    if isinstance(value, str):
        try:
            return preset(value)
        except InputError as exc:
            raise exc.with_field(field) from None
    raise InputError(f"must be a preset name, got {value!r}", field=field)


def _table(value, field: str) -> dict:
    if not isinstance(value, dict):
        raise InputTypeError(f"must be a table of name = [low, high], got {value!r}", field=field)
    bounds = {}
    for name, pair in value.items():
        where = f"{field}.{name}"
        if not isinstance(pair, list) or len(pair) != 2:
            raise InputError(f"must be a pair [low, high], got {pair!r}", field=where)
        low, high = (finite_number(v, where) for v in pair)
        if low < 0 and name not in SIGNED_PARAMETERS:
            raise InputError(f"must not go below 0 ({name} is a physical coefficient >= 0), got [{low:g}, {high:g}]",
                             field=where)
        bounds[name] = (low, high)
    return bounds


def _strings(value, field: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputTypeError(f"must be a list of parameter names, got {value!r}", field=field)
    return value


def fit_models(setup: DeviceSetup, progress=None) -> dict[str, DamperFit]:
    """Fit every model of ``setup`` to its fitting tests (what :func:`run` does before it judges
    the fits on the validation tests).

    Parameters
    ----------
    setup : DeviceSetup
        The resolved config (:func:`load`).
    progress : callable, optional
        ``progress(model, evaluation, cost)`` after each evaluation of a model's residuals.

    Returns
    -------
    dict of str to DamperFit
        By model name, in the config's order.

    Raises
    ------
    InputError
        On a fit setting, named as its config key (``fit.bounds.<model>.<name>``).
    IdentificationError
        When a model diverges during its fit or the fitted model gives non-finite error norms.

    Examples
    --------
    >>> import numpy as np, aseismic as asc
    >>> from pathlib import Path
    >>> truth = asc.BinghamParameters(f_f=100.0, c0=50.0, f0=0.0)  # N, N·s/m, N
    >>> motion = asc.sinusoid(1.0, 0.01, 2.0, 200.0)  # 1 Hz, 1 cm, 2 s at 200 Hz
    >>> force = asc.simulate_prescribed(truth, motion.time, motion.displacement, velocity=motion.velocity).force
    >>> test = asc.DamperTest("sine", motion.time, motion.displacement, motion.velocity, np.zeros(401), force)
    >>> setup = DeviceSetup((test,), (), ("bingham",), {}, {}, {}, 60, Path("out"), {"bingham": 0.0})
    >>> fits = fit_models(setup)
    >>> fits["bingham"].converged, bool(fits["bingham"].norms["sine"].E_t < 1e-6)
    (True, True)
    """
    fits = {}
    for name in setup.models:
        def report(evaluation, cost, model=name):
            if progress:
                progress(model, evaluation, cost)

        try:
            fits[name] = fit_damper(setup.fit_tests, MODEL_TYPES[name], setup.starts.get(name),
                                    setup.bounds.get(name), setup.fixed.get(name), setup.max_evaluations, report,
                                    prior=setup.priors.get(name, PRIOR))
        except (InputError, IdentificationError) as exc:
            raise exc.with_field(_config_field(exc.field, name)) from None
        bad = [test for test, norms in fits[name].norms.items() if not all(np.isfinite(list(norms)))]
        if bad:
            raise IdentificationError(f"the fitted {name} model gives non-finite error norms on {bad} (it diverges); "
                                      "tighten the bounds", field=f"fit.bounds.{name}")
    return fits


def fit_case(path) -> Callable[[], dict[str, DamperFit]]:
    """A timing case: the config at ``path`` read once (its tests loaded, split and screened), and
    a callable that fits its models (:func:`fit_models`) at each call, the work of
    ``aseismic identify-device`` less reading, judging and writing.

    Parameters
    ----------
    path : str or os.PathLike
        An ``identify-device`` config (e.g. ``examples/identify-device/ranran.toml``: the generalized
        model on 60 % of the measured test).

    Returns
    -------
    callable
        Without arguments; returns the fits by model name.

    Raises
    ------
    InputError
        As :func:`load`.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from aseismic.dissertation.chapter_7_8.dampers import DAMPERS
    >>> from aseismic.dissertation.chapter_7_8.damper_tests import section_7_4_tests
    >>> from aseismic.io import write_tests
    >>> folder = Path(tempfile.mkdtemp())
    >>> data = write_tests(folder / "tests.h5", section_7_4_tests(DAMPERS["table-7.2"], duration=0.5))
    >>> _ = (folder / "fit.toml").write_text(f'data = "{data.name}"\\nmodels = ["bingham"]\\n')
    >>> case = fit_case(folder / "fit.toml")
    >>> sorted(case())
    ['bingham']
    """
    setup = load(path)
    return lambda: fit_models(setup)


def run(setup: DeviceSetup, progress=None) -> tuple[dict[str, DamperFit], StudyResult]:
    """Fit every model (:func:`fit_models`); ``progress(model, evaluation, cost)`` reports the fits."""
    fits = fit_models(setup, progress)
    validation = {name: {t.name: damper_norms(fit.model, t) for t in setup.validation_tests}
                  for name, fit in fits.items()}
    data = {
        "units": "SI",
        "faults": fault_report(setup.faults),
        "segments": segments(setup.fit_tests + setup.validation_tests),
        "fit_tests": [t.name for t in setup.fit_tests],
        "validation_tests": [t.name for t in setup.validation_tests],
        "models": {name: {"parameters": fit.model.to_dict(), "start": fit.start.to_dict(),
                          "fit": {k: n._asdict() for k, n in fit.norms.items()},
                          "validation": {k: n._asdict() for k, n in validation[name].items()},
                          "prior": setup.priors.get(name, PRIOR),
                          "cost": fit.cost, "evaluations": fit.evaluations, "seconds": fit.seconds,
                          "converged": fit.converged, "message": fit.message}
                   for name, fit in fits.items()},
    }
    table = _norms_table(fits, validation)
    figures = {f"force-{t.name}": overlay(t, {name: fit.model for name, fit in fits.items()})
               for t in (setup.validation_tests or setup.fit_tests)}
    return fits, StudyResult(name="identify-device", tables=[table], figures=figures, data=data,
                             provenance=provenance())


def segments(tests) -> dict:
    """Where each test or part of one (``name#2``, ``name[0:0.6]``) starts and ends in its record
    (s from the record's first sample; the end is one sample past the last): the norms are the
    norms of these stretches, the faults left out between them."""
    out = {}
    for test in tests:
        step = float(test.time[1] - test.time[0])
        out[test.name] = {"start_s": float(test.time[0]), "stop_s": float(test.time[-1] + step),
                          "samples": int(test.time.size)}
    return out


def _config_field(field: str | None, model: str) -> str | None:
    """A fit_damper field (``bounds.eta``) as the config key (``fit.bounds.generalized.eta``)."""
    head, _, rest = (field or "").partition(".")
    if head in ("bounds", "fixed", "start"):
        return ".".join(part for part in ("fit", head, model, rest) if part)
    return field


def _norms_table(fits, validation) -> Table:
    source = "validation" if any(validation[name] for name in fits) else "fit"
    rows = []
    for name, fit in fits.items():
        norms = list((validation[name] if source == "validation" else fit.norms).values())
        rows.append(Row(name, [float(np.mean([getattr(n, k) for n in norms])) for k in ("E_t", "E_x", "E_xdot")],
                        [None, None, None]))
    return Table("error-norms", f"Error norms (eq. 7.12, mean over the {source} tests)", ["E_t", "E_x", "E_xdot"],
                 rows)


def overlay(test: DamperTest, models: dict) -> FigureSpec:
    """Measured and predicted force against time, displacement and velocity (Figs. 7.13-7.17)."""
    predictions = {name: predict(model, test) for name, model in models.items()}

    def curves(x):
        return [Curve("measured", x, test.force, "k-")] + [Curve(name, x, f, "-") for name, f in predictions.items()]

    return FigureSpec(f"{test.name}: measured and predicted force", [
        Panel("force (N)", curves(test.time), "time (s)", "a) force vs. time"),
        Panel("force (N)", curves(test.displacement / CM), "displacement (cm)", "b) force vs. displacement"),
        Panel("force (N)", curves(test.velocity / CM), "velocity (cm/s)", "c) force vs. velocity"),
    ], share_x=False)


def parameters_table(fit: DamperFit, name: str) -> dict:
    """The fitted parameters as ``[device.parameters]`` of ``aseismic simulate`` takes them."""
    return {"model": name, **fit.model.to_dict()}


def write(fits: dict, result: StudyResult, directory) -> list[Path]:
    from aseismic.report import write_result

    def parameters(staging: Path) -> list[Path]:
        paths = [staging / f"parameters-{name}.json" for name in fits]
        for path, (name, fit) in zip(paths, fits.items()):
            path.write_text(json.dumps(parameters_table(fit, name), indent=2))
        return paths

    return write_result(result, directory, data_name="norms.json", extra=parameters)
