"""The ``aseismic`` command. Errors of the package become one line on stderr and exit code 2."""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

from aseismic.errors import AseismicError, InputError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Seismic structural control with acceleration feedback (Dyke 1996, reproduced).")
stderr = Console(stderr=True)
DEFAULT_OUT = Path("aseismic-out")


def _show_version(value: bool) -> None:
    if value:
        from aseismic import __version__

        typer.echo(f"aseismic {__version__}")
        raise typer.Exit()


@app.callback()
def _options(version: bool = typer.Option(False, "--version", callback=_show_version, is_eager=True,
                                          help="print the version and exit")):
    """Seismic structural control with acceleration feedback (Dyke 1996, reproduced)."""


@contextmanager
def _progress(total: int):
    """A progress display on stderr; yields a callback taking the name of the step starting."""
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=stderr,
                  transient=True, disable=not stderr.is_terminal) as progress:
        task = progress.add_task("starting", total=total)

        def advance(name: str) -> None:
            progress.update(task, description=f"running {name}", advance=1)

        yield advance


@app.command()
def simulate(config: Path = typer.Argument(..., help="TOML file; schema in the README"),
             out: Optional[Path] = typer.Option(None, help="output directory (overrides output.directory)")):
    """Run the strategies a config describes; writes summary.json and figures."""
    from aseismic.report import summary_markdown, write_result
    from aseismic.workflows import simulate as workflow

    setup, strategies, directory = workflow.load(config)
    with _progress(len(strategies)) as progress:
        result = workflow.run(setup, strategies, progress)
    paths = write_result(result, out or directory)
    typer.echo(summary_markdown(result.data["cases"]))
    stderr.print(f"wrote {len(paths)} files to {paths[0].parent}")


@contextmanager
def _fit_progress():
    """A progress display on stderr for damper fits; yields a callback (model, runs, cost)."""
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(), console=stderr,
                  transient=True, disable=not stderr.is_terminal) as progress:
        task = progress.add_task("starting", total=None)

        def update(model: str, runs: int, cost: float) -> None:
            progress.update(task, description=f"fitting {model}: {runs} model runs, sum of E_t² {cost:.4g}")

        yield update


def _warn_faults(faults) -> None:
    """One line on stderr per fault found in the data, saying whether it was left out."""
    for fault in faults:
        action = "left out" if fault["left_out"] else "kept"
        print(f"aseismic: warning: {fault['message']}; {action}", file=sys.stderr)


@app.command()
def identify(config: Path = typer.Argument(..., help="TOML file; schema in docs/identification.md"),
             out: Optional[Path] = typer.Option(None, help="output directory (overrides output.directory)")):
    """Identify a reduced state-space model from shake-table tests; writes model.h5/.mat, fit.json, Bode plots."""
    from aseismic.workflows import identify as workflow

    setup = workflow.load(config)
    with _progress(2) as progress:
        found, result = workflow.run(setup, progress)
    _warn_faults(result.data["faults"])
    paths = workflow.write(found, result, out or setup.directory)
    typer.echo("| mode | frequency (Hz) | damping ratio |\n| --- | --- | --- |")
    for k, mode in enumerate(result.data["modes"], 1):
        typer.echo(f"| {k} | {mode['frequency_hz']:.4g} | {mode['damping_ratio']:.4g} |")
    stderr.print(f"wrote {len(paths)} files to {paths[0].parent}")


@app.command("identify-device")
def identify_device(config: Path = typer.Argument(..., help="TOML file; schema in docs/identification.md"),
                    out: Optional[Path] = typer.Option(None, help="output directory (overrides output.directory)")):
    """Fit MR damper models to prescribed-motion tests; writes parameters-*.json, norms.json, force overlays."""
    from aseismic.report import to_markdown
    from aseismic.workflows import identify_device as workflow

    setup = workflow.load(config)
    _warn_faults(workflow.fault_report(setup.faults))
    with _fit_progress() as progress:
        fits, result = workflow.run(setup, progress)
    paths = workflow.write(fits, result, out or setup.directory)
    typer.echo(to_markdown(result.tables[0]))
    stderr.print(f"wrote {len(paths)} files to {paths[0].parent}")


@app.command()
def reproduce(target: Optional[str] = typer.Argument(None, help="e.g. table-8.1"),
              list_targets: bool = typer.Option(False, "--list", help="list what can be reproduced"),
              json_path: Optional[Path] = typer.Option(None, "--json", help="write the table as JSON here"),
              record: Optional[Path] = typer.Option(None, help="rerun on this full-scale record file"),
              dt: Optional[float] = typer.Option(None, help="sample interval of --record (s)"),
              units: Optional[str] = typer.Option(None, help="units of --record: g, m/s2, cm/s2"),
              record_format: Optional[str] = typer.Option(None, "--format", help="text or at2 (default: by extension)"),
              out: Path = typer.Option(DEFAULT_OUT, help="figures and tables go to OUT/TARGET/")):
    """Reproduce a table of the seed beside the seed's values, with figures."""
    from aseismic.excitation import load_record
    from aseismic.report import to_markdown, write_result
    from aseismic.studies.registry import REPRODUCIBLE, reproducible

    if list_targets or target is None:
        for name, entry in REPRODUCIBLE.items():
            typer.echo(f"{name}\t{entry.description}")
        return
    entry = reproducible(target)
    if record and not entry.takes_record:
        raise InputError(f"{target} is not driven by a ground-motion record", field="record")
    options = entry.options(record=load_record(record, format=record_format, dt=dt, units=units)) if record \
        else entry.options()
    with _progress(5) as progress:
        result = entry.run(options, progress)
    for table in result.tables:
        typer.echo(to_markdown(table))
    if not result.tables:
        typer.echo(json.dumps(result.data, indent=2))
    write_result(result, out / target, data_name="summary.json")
    if json_path:
        tables = [table.to_json() for table in result.tables]
        content = tables[0] if len(tables) == 1 else tables or {"figure": target, "data": result.data}
        json_path.write_text(json.dumps(content, indent=2))
    stderr.print(f"figures and tables in {out / target}")


@app.command()
def bench(runs: int = typer.Option(20, help="timed runs per case"),
          case: Optional[list[str]] = typer.Option(None, help="only these cases")):
    """Time whole closed-loop runs after compilation; prints one JSON line per case."""
    from aseismic import bench as benchmarks

    for line in benchmarks.run(runs, case):
        typer.echo(json.dumps(line))


def main(argv: list[str] | None = None) -> None:
    """Entry point: runs the app, turning package errors into one line and exit code 2."""
    try:
        app(args=argv, standalone_mode=False)
    except AseismicError as exc:
        print(f"aseismic: error: {exc}", file=sys.stderr)
        sys.exit(2)
    except typer.Abort:
        sys.exit(130)
    except Exception as exc:  # click usage errors arrive here with standalone_mode off
        import click

        if isinstance(exc, click.exceptions.ClickException):
            exc.show()
            sys.exit(exc.exit_code)
        raise


if __name__ == "__main__":
    main()
