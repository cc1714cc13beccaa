"""The ``aseismic`` command.

Exit codes: 0 success; 2 bad input, a usage error or an environment fault (one line on stderr,
``aseismic: error: FIELD: what is wrong``); 130 interrupted (``aseismic: interrupted``); 1 a bug (one
line saying so; the traceback with ``--debug`` or ``ASEISMIC_DEBUG=1``). Outputs are staged and
put in place only when complete (:mod:`aseismic.atomic`).
"""

import _signal  # the C module: ``signal`` imports enum, a tenth of the start-up before the handler is set
import os
import sys


def _exit_interrupted(signum, frame) -> None:
    """SIGINT: end at once with 130. A KeyboardInterrupt raised where the handler happens to run can
    be inside numba's return path from a compiled loop (its ``_numba_unpickle`` callback), which then
    crashes (SIGSEGV) instead of unwinding; ending here is safe, and leaves at most a staging
    directory without a manifest, which is the marker of an incomplete run. Worker processes
    (``reproduce all``) are ended first, so that none outlives the command."""
    print("aseismic: interrupted", file=sys.stderr, flush=True)
    processes = sys.modules.get("multiprocessing")
    for child in processes.active_children() if processes is not None else ():
        child.kill()
    os._exit(130)


def _catch_interrupts() -> None:
    """SIGINT ends the command with 130 (:func:`_exit_interrupted`), where the parent has not told
    the process to ignore it; nothing outside the main thread (where handlers cannot be set)."""
    if _signal.getsignal(_signal.SIGINT) is _signal.default_int_handler:
        try:
            _signal.signal(_signal.SIGINT, _exit_interrupted)
        except ValueError:  # not the main thread (an embedding application)
            pass


if __name__ == "__main__" or os.path.basename(sys.argv[0]) == "aseismic":
    _catch_interrupts()  # the command's start-up (the imports below, the parser) ends on Ctrl-C like its run

import argparse  # noqa: E402 (after the handler: an interrupt during these imports is the command's)
import json  # noqa: E402
import signal  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402
import traceback  # noqa: E402
import warnings  # noqa: E402
from contextlib import contextmanager  # noqa: E402
from pathlib import Path  # noqa: E402

from aseismic.errors import AseismicError, InputError  # noqa: E402

DEFAULT_OUT = Path("aseismic-out")
INTERRUPT_GRACE_S = 1.5  # how long a compiled loop may keep an interrupted run alive
_WAKEUP: list = []  # the watchdog's socket pair, held for the life of the process


class _Parser(argparse.ArgumentParser):
    """argparse with the package's one-line usage errors (the usage at the end of the line), exit 2."""

    def error(self, message):
        usage = " ".join(self.format_usage().split())
        print(f"aseismic: error: {message} ({usage}; --help for more)", file=sys.stderr)
        sys.exit(2)


def _path(text: str) -> Path:
    """A path argument; an empty one is an error (``Path("")`` would silently be the current directory)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a path, got an empty one")
    return Path(text)


def _console():
    from rich.console import Console

    return Console(stderr=True)


@contextmanager
def _progress(total: int | None, describe=lambda name: f"running {name}"):
    """A progress display on stderr (only on a terminal); yields a callback taking what to show."""
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    console = _console()
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=console,
                  transient=True, disable=not console.is_terminal) as progress:
        task = progress.add_task("starting", total=total)

        def advance(*what) -> None:
            progress.update(task, description=describe(*what), advance=1)

        yield advance


def _wrote(paths: list[Path]) -> None:
    print(f"wrote {len(paths)} files to {paths[0].parent}" if paths else "wrote no files", file=sys.stderr)


def _output_directory(out, configured) -> Path:
    """The run's output directory, checked and locked for the rest of the run (two runs at once on
    one directory: the second is an error naming it)."""
    from aseismic.atomic import check_output_directory, lock_directory

    field = "--out" if out is not None else "output.directory"
    directory = check_output_directory(configured if out is None else out, field)
    lock_directory(directory, field)
    return directory


def _html(args, directory: Path) -> None:
    """With ``--html``: the run's page, ``DIRECTORY/report.html``."""
    if args.html:
        from aseismic.report.html import write_html

        print(f"page: {write_html(directory, field='--out')}", file=sys.stderr)


def _simulate(args) -> None:
    from aseismic.report import summary_markdown, write_result
    from aseismic.workflows import simulate as workflow

    setup, strategies, configured = workflow.load(args.config)
    directory = _output_directory(args.out, configured)
    with _progress(len(strategies)) as progress:
        result = workflow.run(setup, strategies, progress)
    paths = write_result(result, directory)
    print(summary_markdown(result.data["cases"]))
    _wrote(paths)
    _html(args, directory)


def _warn_faults(faults) -> None:
    """One line on stderr per fault found in the data, saying whether it was left out."""
    for fault in faults:
        action = "left out" if fault["left_out"] else "kept"
        print(f"aseismic: warning: {fault['message']}; {action}", file=sys.stderr)


def _identify(args) -> None:
    from aseismic.workflows import identify as workflow

    setup = workflow.load(args.config)
    directory = _output_directory(args.out, setup.directory)
    with _progress(2) as progress:
        found, result = workflow.run(setup, progress)
    _warn_faults(result.data["faults"])
    paths = workflow.write(found, result, directory)
    print("| mode | frequency (Hz) | damping ratio |\n| --- | --- | --- |")
    for k, mode in enumerate(result.data["modes"], 1):
        print(f"| {k} | {mode['frequency_hz']:.4g} | {mode['damping_ratio']:.4g} |")
    _wrote(paths)
    _html(args, directory)


def _write_rig(rig, path: Path) -> None:
    """``--write-rig PATH``: the config's rig (its preset or file, with its parameters) as TOML."""
    from aseismic.atomic import check_writable_file
    from aseismic.lab.rig_file import write_rig

    print(f"wrote {write_rig(check_writable_file(path, '--write-rig'), rig)}", file=sys.stderr)


def _experiment(args) -> None:
    from aseismic.lab.damper_rig import DamperRig
    from aseismic.lab.experiment import progress_steps
    from aseismic.lab.rig import Rig
    from aseismic.lab.semiactive_experiment import SemiactiveSpec
    from aseismic.report import to_markdown
    from aseismic.workflows import experiment as workflow

    setup = workflow.load(args.config)
    if args.write_rig is not None:
        if not isinstance(setup.spec.rig, (Rig, DamperRig)):
            raise InputError("the config has no rig file to write: it runs on a laboratory's records",
                             field="--write-rig")
        _write_rig(setup.spec.rig, args.write_rig)
        return
    directory = _output_directory(args.out, setup.directory)
    semiactive = isinstance(setup.spec, SemiactiveSpec)
    with _progress(None if semiactive else progress_steps(setup.spec), lambda step: step) as progress:
        found, result = workflow.run(setup, progress)
    paths = workflow.write(found, result, directory, drives=setup.drives)
    for calibration in () if semiactive else found.calibrations:
        print(calibration.line())
    print(to_markdown(result.tables[0]))
    for design in () if semiactive else found.designs:
        if design.note:
            print(f"aseismic: warning: design {design.spec.name}: {design.note}", file=sys.stderr)
    _wrote(paths)
    _html(args, directory)


def _identify_device(args) -> None:
    from aseismic.report import to_markdown
    from aseismic.workflows import identify_device as workflow

    setup = workflow.load(args.config)
    _warn_faults(workflow.fault_report(setup.faults))
    directory = _output_directory(args.out, setup.directory)

    def describe(model: str, runs: int, cost: float) -> str:
        return f"fitting {model}: {runs} model runs, sum of E_t² {cost:.4g}"

    with _progress(None, describe) as progress:
        fits, result = workflow.run(setup, progress)
    paths = workflow.write(fits, result, directory)
    print(to_markdown(result.tables[0]))
    _wrote(paths)
    _html(args, directory)


@contextmanager
def _runs_progress():
    """Runs done of the total, rate and ETA on stderr: a bar on a terminal, else a line every 10 %."""
    import time

    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    console = _console()
    state = {"done": 0, "total": 0, "computed": 0, "start": time.monotonic(), "shown": -1}
    columns = (TextColumn("ensemble"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[rate]}"),
               TextColumn("ETA"), TimeRemainingColumn())
    with Progress(*columns, console=console, transient=True, disable=not console.is_terminal) as bar:
        task = bar.add_task("ensemble", total=None, rate="")

        def started(done: int, total: int) -> None:
            state.update(done=done, total=total, start=time.monotonic())
            bar.update(task, total=total, completed=done, rate="starting workers" if done < total else "")
            if not console.is_terminal:
                print(f"ensemble: {done}/{total} runs in the store, {total - done} to compute", file=sys.stderr)

        def advance(count: int) -> None:
            state["done"] += count
            state["computed"] += count
            rate = state["computed"] / max(time.monotonic() - state["start"], 1e-9)
            bar.update(task, advance=count, rate=f"{60 * rate:.0f} runs/min")
            tenth = 10 * state["done"] // max(state["total"], 1)
            if not console.is_terminal and tenth > state["shown"]:
                state["shown"] = tenth
                eta = (state["total"] - state["done"]) / rate
                print(f"ensemble: {state['done']}/{state['total']} runs, {60 * rate:.0f} runs/min, ETA {eta:.0f} s",
                      file=sys.stderr, flush=True)

        yield started, advance


def _ensemble(args) -> None:
    from aseismic.atomic import lock_directory
    from aseismic.report import to_markdown
    from aseismic.workflows import ensemble as workflow

    ensemble = workflow.load(args.config, out=args.out)
    directory = _output_directory(args.out, ensemble.directory)
    lock_directory(ensemble.store, "output.store")  # two ensembles on one store: the second waits for none
    with _runs_progress() as (started, advance):
        result, runs = workflow.run(ensemble, workers=args.workers, scheduler=args.scheduler,
                                    processes=not args.threads, progress=advance, started=started)
    paths = workflow.write(result, runs, directory)
    print(to_markdown(result.tables[0]))
    data = result.data
    print(f"{data['runs']} runs in the store ({data['computed']} computed now, {data['failed']} failed); "
          f"store {ensemble.store}", file=sys.stderr)
    _wrote(paths)
    _html(args, directory)


def _record_options_apply(args, entry) -> None:
    record_only = {"--dt": args.dt, "--units": args.units, "--format": args.record_format}
    given = [name for name, value in record_only.items() if value is not None]
    if args.record is None and given:
        raise InputError("applies only with --record", field=given[0])
    if args.record is not None and not entry.takes_record:
        raise InputError(f"{entry.name} is not driven by a ground-motion record", field="--record")
    if args.taft is not None and not entry.takes_taft:
        raise InputError(f"{entry.name} does not run the Taft record (table-5.4 and chapter-5 do)", field="--taft")


def _run_study(entry, options, progress):
    """``entry``'s result; Python warnings raised while it runs go to stderr and into its provenance
    (``warnings``), where its page shows them."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        result = entry.run(options, progress)
    lines = list(dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught))
    for line in lines:
        print(f"aseismic: warning: {entry.name}: {line}", file=sys.stderr)
    if lines:
        result.provenance = {**result.provenance, "warnings": [*result.provenance.get("warnings", []), *lines]}
    return result


def _reproduce_out(args) -> Path:
    """``--out``, or the DIR of ``--html DIR`` (the same directory)."""
    if isinstance(args.html, Path):
        if args.out is not None and args.out != args.html:
            raise InputError(f"names {args.html}, --out names {args.out}: give one output directory",
                             field="--html")
        return args.html
    return DEFAULT_OUT if args.out is None else args.out


def _reproduce(args) -> None:
    from aseismic.dissertation.registry import ALL, REPRODUCIBLE, reproducible

    if args.target is None and isinstance(args.html, Path):
        raise InputError(f"takes a directory, got {args.html}: name the target first (reproduce TARGET --html)",
                         field="--html")
    if args.list or args.target is None:
        for name, entry in REPRODUCIBLE.items():
            print(f"{name}\t{entry.description}")
        print(f"{ALL}\tevery target once, and OUT/index.html: the fidelity dashboard")
        return
    out = _reproduce_out(args)
    if args.target == ALL:
        return _reproduce_all(args, out)
    entry = reproducible(args.target)
    _record_options_apply(args, entry)
    from aseismic.atomic import check_writable_file, write_text

    directory = _output_directory(out / args.target, None)
    json_path = check_writable_file(args.json, "--json") if args.json is not None else None
    from aseismic.excitation import load_record
    from aseismic.report import to_markdown, write_result

    values = {}
    if args.record is not None:
        record = load_record(args.record, format=args.record_format, dt=args.dt, units=args.units)
        if len(record) < 2:
            raise InputError(f"is too short: {len(record)} sample(s); a record needs at least 2", field="--record")
        values["record"] = record
    if args.taft is not None:
        try:
            values["taft"] = load_record(args.taft)
        except InputError as exc:  # the file's own fault, named by the option that gave it
            raise exc.with_field("--taft") from None
    options = entry.options(**values)
    try:
        with _progress(5) as progress:
            result = _run_study(entry, options, progress)
    except AseismicError as exc:  # the record's length in time (samples times --dt) is what the run can't take
        if args.record is not None and exc.field in ("duration", "fs"):
            raise type(exc)(f"the record lasts {record.duration:.3g} s: {exc.message}",
                            field="--dt" if args.dt is not None else "--record") from None
        raise
    for table in result.tables:
        print(to_markdown(table))
    if not result.tables:
        print(json.dumps(result.data, indent=2))
    write_result(result, directory, data_name="summary.json")
    if json_path is not None:
        tables = [table.to_json() for table in result.tables]
        content = tables[0] if len(tables) == 1 else tables or {"figure": args.target, "data": result.data}
        write_text(json_path, json.dumps(content, indent=2), "--json")
    print(f"figures and tables in {directory}", file=sys.stderr)
    _html(args, directory)


def _reproduce_all(args, out: Path) -> None:
    """Every target once (:func:`aseismic.dissertation.registry.everything`), each into OUT/TARGET/, then
    OUT/index.html and OUT/fidelity.json: the fidelity dashboard. The targets run in ``--workers``
    processes (default: one per core), each study on one BLAS thread as when run alone."""
    from aseismic.atomic import check_writable_file
    from aseismic.dissertation.registry import everything

    for flag, value in {"--record": args.record, "--dt": args.dt, "--units": args.units,
                        "--format": args.record_format, "--taft": args.taft}.items():
        if value is not None:
            raise InputError("does not apply to `reproduce all`", field=flag)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out} exists and is not a directory", field="--out")
    entries = everything()
    workers = _reproduce_workers(args.workers, len(entries))
    directories = {entry.name: _output_directory(out / entry.name, None) for entry in entries}
    json_path = check_writable_file(args.json, "--json") if args.json is not None else None
    from aseismic.report.dashboard import write_index

    seconds = {}
    started = time.perf_counter()
    for name, tables, figures, took in _run_targets([entry.name for entry in entries], directories, bool(args.html),
                                                    workers):
        seconds[name] = took
        print(f"{name}: {tables} tables, {figures} figures, {took:.1f} s", file=sys.stderr)
    index, board = write_index(out, directories, seconds, json_path)
    print("| target | seed numbers | within | outside | no stated tolerance | not reproduced | s |\n"
          "| --- | --- | --- | --- | --- | --- | --- |")
    for target in [*board["targets"], {"target": "all", "counts": board["counts"],
                                       "seconds": time.perf_counter() - started}]:
        counts = target["counts"]
        print(f"| {target['target']} | {counts['seed numbers']} | {counts['within']} | {counts['outside']} | "
              f"{counts['no stated tolerance']} | {counts['not reproduced']} | {target['seconds']:.1f} |")
    print(f"fidelity dashboard: {index}", file=sys.stderr)


def _reproduce_workers(workers, targets: int) -> int:
    """``--workers``: at least 1; by default one per core this process may use, at most one per target."""
    if workers is None:
        return max(1, min(len(os.sched_getaffinity(0)), targets))
    if workers < 1:
        raise InputError(f"must be at least 1, got {workers}", field="--workers")
    return min(workers, targets)


def _run_targets(names: list[str], directories: dict, html: bool, workers: int):
    """Each target's (name, tables, figures, seconds) as it finishes: in this process with one worker,
    else in ``workers`` forked processes (each study computes its own shared experiments)."""
    if workers == 1:  # one progress bar at a time: the target's own
        for name in names:
            with _progress(None, lambda *what, name=name: " ".join([name, *map(str, what)])) as progress:
                done = _reproduce_target(name, directories[name], html, progress)
            yield done
        return
    import concurrent.futures
    import multiprocessing

    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork")) as pool:
        futures = [pool.submit(_reproduce_target, name, directories[name], html) for name in names]
        for future in concurrent.futures.as_completed(futures):
            yield future.result()


def _reproduce_target(name: str, directory: Path, html: bool, progress=None) -> tuple[str, int, int, float]:
    """One target of ``reproduce all``: its study run (``progress`` told its steps), its outputs (and
    with ``html`` its page) written."""
    from aseismic.dissertation.registry import reproducible
    from aseismic.report import write_result
    from aseismic.report.html import write_html

    entry = reproducible(name)
    start = time.perf_counter()
    result = _run_study(entry, entry.options(), progress)
    write_result(result, directory, data_name="summary.json")
    if html:
        write_html(directory, field="--out")
    return name, len(result.tables), len(result.figures), time.perf_counter() - start


def _report(args) -> None:
    from aseismic.report.html import write_html

    print(write_html(args.directory, field="DIR"))


def _bench(args) -> None:
    from aseismic.workflows import bench as benchmarks

    for line in benchmarks.run(args.runs, args.case):
        print(json.dumps(line), flush=True)


def _export_controller(args) -> None:
    from aseismic.digital import Converter, DigitalController, export_c
    from aseismic.io import read_model

    model = read_model(args.model)
    if args.discrete:
        import control as ct

        from aseismic.linear_systems import matrices

        model = ct.ss(*matrices(model), 1.0 / _positive(args.rate, "--rate"),
                      inputs=list(model.input_labels), outputs=list(model.output_labels))
    converters = {"--adc": _converters(args.adc, "--adc", Converter),
                  "--dac": _converters(args.dac, "--dac", Converter)}
    try:
        controller = DigitalController(model, fs=_positive(args.rate, "--rate"), prewarp_hz=args.prewarp,
                                       adc=converters["--adc"], dac=converters["--dac"],
                                       latency=args.latency, limits=_assignments(args.limit, "--limit"),
                                       name=args.name)
    except AseismicError as exc:
        option = {"fs": "--rate", "prewarp_hz": "--prewarp", "latency": "--latency", "limits": "--limit",
                  "adc": "--adc", "dac": "--dac"}.get((exc.field or "").split(".")[0])
        raise (exc.with_field(option) if option else exc) from None
    try:
        paths = export_c(controller, args.name, args.out, precision=args.precision)
    except AseismicError as exc:
        option = {"name": "--name", "directory": "--out"}.get(exc.field or "")
        raise (exc.with_field(option) if option else exc) from None
    print(f"{args.name}: {controller.A.shape[0]} states, inputs {', '.join(controller.inputs)}, outputs "
          f"{', '.join(controller.outputs)}, {controller.fs:g} Hz, {args.precision} precision")
    _wrote(paths)


def _positive(value: float, field: str) -> float:
    if not value > 0:
        raise InputError(f"must be > 0, got {value:g}", field=field)
    return value


def _assignments(items, field: str) -> dict[str, float]:
    """``NAME=VALUE`` options as a dict of floats."""
    found = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        try:
            found[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name.strip():
            raise InputError(f"must read NAME=VALUE, got {item!r}", field=field)
    return found


def _converters(items, field: str, kind):
    """``NAME=SPAN[:BITS]`` options as a dict of converters."""
    found = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        span, _, bits = value.partition(":")
        try:
            found[name.strip()] = kind(float(span), int(bits) if bits else None)
        except ValueError:
            sep = ""
        except AseismicError as exc:
            raise InputError(f"{item!r}: {exc.message}", field=field) from None
        if not sep or not name.strip():
            raise InputError(f"must read NAME=SPAN or NAME=SPAN:BITS, got {item!r}", field=field)
    return found


def _version() -> str:
    from aseismic import __version__

    return f"aseismic {__version__}"


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="aseismic",
                     description="Seismic structural control with acceleration feedback (Dyke 1996, reproduced).")
    parser.add_argument("--version", action="version", version=_version())
    parser.add_argument("--debug", action="store_true", help="print the traceback of an unexpected error")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND", parser_class=_Parser)

    def command(name, handler, help_text):
        sub = commands.add_parser(name, help=help_text, description=help_text)
        sub.set_defaults(handler=handler)
        return sub

    def config_command(name, handler, help_text, schema):
        sub = command(name, handler, help_text)
        sub.add_argument("config", type=_path, help=f"TOML file; schema in {schema}")
        sub.add_argument("--out", type=_path, help="output directory (overrides output.directory)")
        sub.add_argument("--html", action="store_true", help="also write the run's page, report.html")
        return sub

    config_command("simulate", _simulate, "Run the strategies a config describes; writes summary.json and figures.",
                   "the README")
    config_command("identify", _identify, "Identify a reduced state-space model from shake-table tests; writes "
                   "model.h5/.mat, fit.json, Bode plots.", "docs/identification.md")
    experiment = config_command("experiment", _experiment, "Run the seed's experimental procedure on a laboratory "
                                "rig: calibration, identification, designs, loop gains, digital closed-loop tests.",
                                "docs/laboratory.md")
    experiment.add_argument("--write-rig", type=_path, metavar="PATH", help="write the config's rig (preset or file, "
                            "with its parameters) as a TOML rig file and stop; [rig] file = PATH reads it")
    config_command("identify-device", _identify_device, "Fit MR damper models to prescribed-motion tests; writes "
                   "parameters-*.json, norms.json, force overlays.", "docs/identification.md")

    ensemble = config_command("ensemble", _ensemble, "Run a study over records, amplitudes and parameter samples on "
                              "Dask; resumes from its store; writes summary.json, tables, figures, runs.csv.",
                              "docs/ensemble.md")
    ensemble.add_argument("--workers", type=int, help="local Dask workers (default: one per core)")
    ensemble.add_argument("--threads", action="store_true", help="local workers are threads, not processes")
    ensemble.add_argument("--scheduler", metavar="ADDRESS", help="use the Dask cluster at ADDRESS (its workers "
                          "must see the store's directory)")

    reproduce = command("reproduce", _reproduce, "Reproduce a table of the seed beside the seed's values, "
                        "with figures.")
    reproduce.add_argument("target", nargs="?", help="e.g. table-8.1, or all (see --list)")
    reproduce.add_argument("--list", action="store_true", help="list what can be reproduced")
    reproduce.add_argument("--json", type=_path, help="write the table (for all: the dashboard) as JSON here")
    reproduce.add_argument("--record", type=_path, help="rerun on this full-scale record file")
    reproduce.add_argument("--dt", type=float, help="sample interval of --record (s)")
    reproduce.add_argument("--taft", type=_path, help="the Taft N21E record (PEER AT2) for table-5.4 / chapter-5")
    reproduce.add_argument("--units", help="units of --record: g, m/s2, cm/s2")
    reproduce.add_argument("--format", dest="record_format", help="text or at2 (default: by extension)")
    reproduce.add_argument("--out", type=_path, help=f"figures and tables go to OUT/TARGET/ (default {DEFAULT_OUT})")
    reproduce.add_argument("--html", nargs="?", const=True, default=False, type=_path, metavar="DIR",
                           help="also write each run's page, OUT/TARGET/report.html; DIR, if given, is OUT")
    reproduce.add_argument("--workers", type=int, help="for all: targets run at once, in processes (default: one "
                           "per core)")

    report = command("report", _report, "Write DIR/report.html: a finished run's tables (beside the seed's, "
                     "against the stated tolerances), figures, provenance and warnings, in one self-contained page.")
    report.add_argument("directory", type=_path, metavar="DIR", help="a finished run's directory (with manifest.json)")

    bench = command("bench", _bench, "Time whole closed-loop runs after compilation; prints one JSON line per case.")
    bench.add_argument("--runs", type=int, default=20, help="timed runs per case")
    bench.add_argument("--case", action="append", help="only this case (repeatable)")

    export = command("export-controller", _export_controller, "Write a controller as C99 for a DSP: NAME.h and "
                     "NAME.c (state, step function, supervisory limits); see docs/digital.md.")
    export.add_argument("model", type=_path, help="controller model written by aseismic.io.write_model (.h5/.mat)")
    export.add_argument("--name", required=True, help="C identifier prefixing the files, types and functions")
    export.add_argument("--rate", type=float, required=True, help="loop rate (Hz); a continuous model is "
                        "discretized by Tustin at it")
    export.add_argument("--out", type=_path, required=True, help="directory for NAME.h and NAME.c")
    export.add_argument("--discrete", action="store_true", help="the model is already discrete at --rate")
    export.add_argument("--prewarp", type=float, help="pre-warp the Tustin transform at this frequency (Hz)")
    export.add_argument("--precision", choices=["double", "single"], default="double", help="C arithmetic")
    export.add_argument("--latency", type=float, default=0.0, help="computation latency (s); whole periods "
                        "become a delay line")
    export.add_argument("--adc", action="append", metavar="NAME=SPAN[:BITS]", help="A/D converter of an input")
    export.add_argument("--dac", action="append", metavar="NAME=SPAN[:BITS]", help="D/A converter of an output")
    export.add_argument("--limit", action="append", metavar="NAME=MAX", help="supervisory limit |input| <= MAX")
    return parser


def _interrupt_watchdog() -> None:
    """End the process with exit 130 if an interrupt is not handled within INTERRUPT_GRACE_S.

    Python handles Ctrl-C between bytecodes, never inside a compiled loop; the loops release the
    GIL, so this thread, woken by the signal's wakeup byte, can end the run from outside. Nothing is
    left that looks complete: outputs are only put in place at the end of a successful run.
    """
    import socket

    receiver, sender = socket.socketpair()
    sender.setblocking(False)
    try:
        signal.set_wakeup_fd(sender.fileno(), warn_on_full_buffer=False)
    except ValueError:  # not the main thread (an embedding application): no watchdog
        return

    for previous in _WAKEUP[1:]:  # main ran before in this process: end that watchdog (its receiver sees EOF)
        previous.close()
    _WAKEUP[:] = [receiver, sender]  # the sockets must outlive this function: a collected sender closes its fd,
    # and the signal's byte would then go to whatever file reuses the number (seen: a segfault in numba)

    _catch_interrupts()

    def watch():
        while True:
            woken = receiver.recv(16)
            if not woken:  # end of file: main ran again in this process and replaced the sockets
                receiver.close()
                return
            if signal.SIGINT in woken:
                break
        threading.Event().wait(INTERRUPT_GRACE_S)
        print("aseismic: interrupted", file=sys.stderr, flush=True)
        os._exit(130)

    threading.Thread(target=watch, name="aseismic-interrupt", daemon=True).start()


def main(argv: list[str] | None = None) -> None:
    """Entry point: parse, run, and map the outcome to the exit codes of the module docstring."""
    _interrupt_watchdog()  # first: an interrupt while the parser is built ends the command like one in the run
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:  # where SIGINT was not the watchdog's to handle (not the main thread)
        _fail(130, "aseismic: interrupted", False)
    debug = args.debug or os.environ.get("ASEISMIC_DEBUG", "") not in ("", "0")
    if not hasattr(args, "handler"):
        parser.print_help(sys.stderr)
        sys.exit(2)
    try:
        with warnings.catch_warnings(record=True) as held:
            warnings.simplefilter("default")  # each distinct warning once
            args.handler(args)
        for warning in held:  # printed only after a successful run; an error's line stands alone
            print(f"aseismic: warning: {warning.category.__name__}: {_one_line(warning.message)}", file=sys.stderr)
    except AseismicError as exc:
        _fail(2, f"aseismic: error: {exc}", debug)
    except KeyboardInterrupt:
        _fail(130, "aseismic: interrupted", debug)
    except OSError as exc:  # the environment: a full disk, a permission, a vanished file
        where = f"{exc.filename}: " if exc.filename else ""
        _fail(2, f"aseismic: error: {where}{exc.strerror or exc}", debug)
    except Exception as exc:
        _fail(1, f"aseismic: bug: {type(exc).__name__}: {_one_line(exc)} (run with --debug for the traceback)",
              debug)
    finally:
        if "aseismic.atomic" in sys.modules:  # the output directories this run locked
            sys.modules["aseismic.atomic"].release_directories()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _fail(code: int, line: str, debug: bool) -> None:
    if debug:
        traceback.print_exc()
    print(" ".join(line.split()), file=sys.stderr)
    sys.exit(code)


if __name__ == "__main__":
    main()
