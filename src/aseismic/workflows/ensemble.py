"""``aseismic ensemble CONFIG.toml``: a study crossed with records, amplitudes and parameter samples,
run on Dask, stored run by run so that an interrupted ensemble resumes.

A *run* is one (record, amplitude, parameter sample, strategy) simulation. :func:`plan` lists them
in a fixed order with a stable key and a digest of their inputs; :func:`run` computes those the
store lacks, in chunks, one Dask task per chunk (:func:`compute_chunk`, which runs a few runs at a
time through the batched engine and writes each run's result to the store as its batch finishes),
then reads the statistics from the store alone, so a resumed ensemble and an uninterrupted one give
identical statistics.

The config schema, the store and the Dask setup are in ``docs/ensemble.md``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import logging
import math
import os
import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aseismic._blas import single_threaded_blas
from aseismic.design import ResponseHistory
from aseismic.errors import AseismicError, InputError
from aseismic.signals import FORCE
from aseismic.simulation.engine import simulate_many
from aseismic.simulation.strategies import SemiActiveSetup, StrategyRun, StrategyRunner, run_strategies, summarize
from aseismic.structures import ShearBuilding
from aseismic.workflows.ensemble_config import Ensemble, load
from aseismic.workflows.ensemble_stats import result_of, write
from aseismic.workflows.ensemble_store import RunStore, run_file_name

__all__ = ["Ensemble", "RunContext", "RunSpec", "compute_chunk", "default_workers", "load", "plan", "run", "write"]

CHUNKS_PER_WORKER = 8  # tasks per worker: small enough to balance, and a kill loses at most a chunk each
MAX_CHUNK = 32
BATCH = 8  # runs per batched engine call in a chunk
SCHEDULER_TIMEOUT_S = 10


@dataclass(frozen=True)
class RunSpec:
    """One run's place in the ensemble and the digest of its inputs."""

    key: str
    digest: str
    record: int
    amplitude: int
    sample: int
    strategy: str

    @property
    def file_name(self) -> str:
        return run_file_name(self.key, self.digest)


def plan(ensemble: Ensemble) -> list[RunSpec]:
    """Every run, ordered by record, amplitude, sample, strategy."""
    specs = []
    for r, record_digest in enumerate(ensemble.record_digests):
        for a, amplitude in enumerate(ensemble.amplitudes):
            for s in range(ensemble.samples):
                factors = ensemble.sample(s)
                for strategy in ensemble.strategies:
                    inputs = {"study": ensemble.study_digest, "record": record_digest, "amplitude": repr(amplitude),
                              "factors": {name: repr(value) for name, value in factors.items()},
                              "strategy": strategy}
                    digest = hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()
                    specs.append(RunSpec(f"r{r:03d}-a{a:02d}-s{s:04d}-{strategy}", digest, r, a, s, strategy))
    return specs


@dataclass(frozen=True)
class RunContext:
    """What a worker needs to compute any run of the ensemble (sent to each worker once)."""

    setup: SemiActiveSetup
    records: list
    amplitudes: list[float]
    parameters: list[str]
    factors: np.ndarray
    design: str
    study_digest: str

    @classmethod
    def of(cls, ensemble: Ensemble) -> "RunContext":
        return cls(ensemble.setup, ensemble.records, ensemble.amplitudes, [u.parameter for u in ensemble.uncertain],
                   ensemble.factors, ensemble.design, ensemble.study_digest)

    def setup_for(self, spec: RunSpec) -> SemiActiveSetup:
        """The study with this run's record, amplitude and parameter factors."""
        setup = self.setup
        building, damper = setup.building, setup.damper
        structure = {"mass": building.mass, "stiffness": building.stiffness, "damping": building.damping}
        device = damper.to_dict()
        for name, factor in zip(self.parameters, self.factors[spec.sample]):
            part = name.split(".")
            if part[0] == "structure":
                structure[part[1]] = structure[part[1]] * factor
            else:
                device[part[2]] = device[part[2]] * factor
        if self.parameters:
            building = ShearBuilding(name=building.name, **structure)
            damper = type(damper).from_dict(device)
        excitation = self.records[spec.record].scaled(self.amplitudes[spec.amplitude])
        return dataclasses.replace(setup, building=building, damper=damper, excitation=excitation)


_NOMINAL_DESIGNS: dict[str, object] = {}  # study digest → the clipped-optimal design on the nominal model


def _nominal_design(context: RunContext):
    if context.study_digest not in _NOMINAL_DESIGNS:
        runner = StrategyRunner(context.setup)
        _NOMINAL_DESIGNS[context.study_digest] = runner.design(context.setup.regulated(), context.setup.r)
    return _NOMINAL_DESIGNS[context.study_digest]


def _simulate(context: RunContext, setup: SemiActiveSetup, strategy: str) -> StrategyRun:
    """One run alone."""
    if strategy == "clipped-optimal" and context.design == "nominal":
        return StrategyRunner(setup).clipped_optimal(_nominal_design(context))
    # ideal-active tunes itself to the clipped-optimal peak force on the sampled model
    return run_strategies(setup, [strategy])[strategy]


def _one_simulation(context: RunContext, setup: SemiActiveSetup, strategy: str) -> tuple[dict, object] | None:
    """``simulate``'s arguments and the design of a run that is one simulation, the same as
    ``_simulate`` runs; None for ideal-active (it tunes its design by simulating)."""
    runner = StrategyRunner(setup)
    if strategy == "none":
        return runner.arguments(), None
    if strategy in ("passive-off", "passive-on"):
        return runner.passive_arguments(setup.v_max if strategy == "passive-on" else 0.0), None
    if strategy == "clipped-optimal":
        design = _nominal_design(context) if context.design == "nominal" else runner.clipped_optimal_design()
        return runner.clipped_optimal_arguments(design), design
    return None


def _simulate_all(context: RunContext, runs: list[tuple[SemiActiveSetup, str]]) -> list:
    """Each (setup, strategy) run's StrategyRun, or the AseismicError that ended it. The runs that
    are one simulation go through the batched engine together (``simulate_many``); ideal-active
    runs, and every run of a batch in which one failed (the batch raises the first failure), run
    alone (``_simulate``). Either way a run's response is the same, bit for bit."""
    outcomes, batch = [None] * len(runs), []
    for position, (setup, strategy) in enumerate(runs):
        try:
            prepared = _one_simulation(context, setup, strategy)
        except AseismicError as exc:  # an impossible design
            outcomes[position] = exc
            continue
        if prepared is not None:
            batch.append((position, strategy, *prepared))
    try:
        responses = simulate_many([arguments for _, _, arguments, _ in batch])
    except AseismicError:
        responses = None
    if responses is not None:
        for (position, strategy, _, design), response in zip(batch, responses):
            outcomes[position] = StrategyRun(strategy, response, design)
    for position, (setup, strategy) in enumerate(runs):
        if outcomes[position] is None:
            try:
                outcomes[position] = _simulate(context, setup, strategy)
            except AseismicError as exc:  # a diverged simulation or an impossible design
                outcomes[position] = exc
    return outcomes


def _header(context: RunContext, spec: RunSpec) -> dict:
    return {"key": spec.key, "digest": spec.digest, "record": context.records[spec.record].name,
            "record_index": spec.record, "amplitude": context.amplitudes[spec.amplitude],
            "amplitude_index": spec.amplitude, "sample": spec.sample,
            "factors": {name: float(f) for name, f in zip(context.parameters, context.factors[spec.sample])},
            "strategy": spec.strategy}


def compute_runs(context: RunContext, specs: list[RunSpec]) -> list[dict]:
    """The runs' results, in order: peaks and rms of every response (SI), or the failure's message
    (a diverged simulation or an impossible design is a result, not a crash)."""
    results, runs = [_header(context, spec) for spec in specs], []
    for result, spec in zip(results, specs):
        try:
            runs.append((context.setup_for(spec), spec.strategy))
        except AseismicError as exc:
            result.update(status="failed", error=str(exc))
    pending = [result for result in results if "status" not in result]
    for result, (setup, _), outcome in zip(pending, runs, _simulate_all(context, runs)):
        if isinstance(outcome, AseismicError):
            result.update(status="failed", error=str(outcome))
        else:
            result.update(status="ok", **summarize(outcome, setup.building.n), measures=_measures(setup, outcome),
                          counts=_counts(outcome))
    return results


def _measures(setup: SemiActiveSetup, run: StrategyRun) -> dict:
    """What the evaluation criteria read of a run (``design.RecordMeasures``, as JSON): the
    building's drifts, absolute accelerations, displacements and velocities, the base shear
    ``V = 1ᵀ M ẍ_abs`` and the device's force, stroke (its story's drift) and stroke rate."""
    response, n, floor = run.response, setup.building.n, setup.floor

    def rows(*names: str) -> np.ndarray:
        return np.array([response[name] for name in names]).reshape(len(names), len(response.time))

    def floors(prefix: str) -> np.ndarray:
        return rows(*(f"{prefix}{i}" for i in range(1, n + 1)))

    accelerations = floors("a")
    device = FORCE in response.channels
    history = ResponseHistory(
        float(response.time[1] - response.time[0]), drifts=floors("d"), accelerations=accelerations,
        displacements=floors("x"), velocities=floors("v"),
        base_shear=(setup.building.mass @ accelerations).sum(axis=0)[None, :],
        forces=rows(FORCE) if device else rows(), strokes=rows(f"d{floor}") if device else rows(),
        stroke_rates=rows(f"d{floor}_dot") if device else rows())
    return history.measures().to_dict()


def _counts(run: StrategyRun) -> dict[str, int]:
    """The criteria's counts: devices, sensors (the controller's inputs) and controller states."""
    controller = getattr(run.design, "controller", None)
    return {"devices": 0 if run.strategy == "none" else 1,
            "sensors": 0 if controller is None else int(controller.ninputs),
            "controller_states": 0 if controller is None else int(controller.nstates)}


def compute_chunk(context: RunContext, specs: list[RunSpec], store: str | None = None) -> list[dict]:
    """Compute a chunk of runs (one Dask task), ``BATCH`` at a time through the batched engine;
    with ``store``, write each run's result there atomically as soon as its batch is done (a kill
    loses at most the batch in flight, which no store holds), and take the runs the store already
    holds whole from it: a chunk that Dask runs again after its worker died redoes only the runs
    that worker lost. Returns the results in the order of ``specs``."""
    target = RunStore(Path(store)) if store is not None else None
    done, stored = {}, set() if target is None else target.completed()
    for spec in specs:  # runs a worker that died wrote before it did
        result = target.load(spec.key, spec.digest)[0] if spec.file_name in stored else None
        if result is not None:
            done[spec.file_name] = result
    todo = [spec for spec in specs if spec.file_name not in done]
    with single_threaded_blas():
        for start in range(0, len(todo), BATCH):
            for spec, result in zip(todo[start:start + BATCH], compute_runs(context, todo[start:start + BATCH])):
                if target is not None:
                    target.write(result)
                done[spec.file_name] = result
    return [done[spec.file_name] for spec in specs]


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def dask_setup(worker) -> None:
    """Run by each local worker process as it starts (Dask's preload): Ctrl-C reaches the whole
    process group, and the client, not each worker, stops the cluster."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _chunks(specs: list[RunSpec], workers: int) -> list[list[RunSpec]]:
    size = max(1, min(MAX_CHUNK, math.ceil(len(specs) / (workers * CHUNKS_PER_WORKER))))
    return [specs[i:i + size] for i in range(0, len(specs), size)]


def _connect(workers: int, scheduler: str | None, processes: bool):
    """A client and the local cluster it owns (None with ``scheduler``)."""
    from dask.distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            return Client(scheduler, timeout=SCHEDULER_TIMEOUT_S), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the Dask scheduler at {scheduler!r} ({exc})", field="--scheduler") from None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=processes, dashboard_address=None,
                           silence_logs=logging.CRITICAL + 1, preload=[__name__] if processes else [])
    try:
        return Client(cluster), cluster
    except BaseException:
        cluster.close()
        raise


def _compute(context: RunContext, todo: list[RunSpec], store: RunStore, workers: int, scheduler: str | None,
             processes: bool, progress: Callable[[int], None] | None) -> int:
    """Compute ``todo`` on Dask, one task per chunk; returns how many runs were computed. The
    cluster (when local) is shut down however this ends: done, an error, or an interrupt."""
    from dask.distributed import as_completed

    with _quiet_dask():
        client, cluster = _connect(workers, scheduler, processes)
        futures = []
        try:
            if scheduler is not None:
                workers = max(1, sum(client.nthreads().values()))
            shared = client.scatter(context, broadcast=True)
            futures = [client.submit(compute_chunk, shared, chunk, str(store.directory), pure=False)
                       for chunk in _chunks(todo, workers)]
            computed = 0
            for future in as_completed(futures):
                count = len(future.result())  # a worker's exception is raised here
                computed += count
                if progress:
                    progress(count)
            return computed
        finally:
            if futures:
                client.cancel(futures)
            client.close()
            if cluster is not None:
                cluster.close()


@contextlib.contextmanager
def _quiet_dask():
    """Dask's own log lines off while it runs (a run's failure reaches the caller as an exception;
    an interrupted cluster logs its shutdown, which would break the one-line error contract)."""
    loggers = [logging.getLogger(name) for name in ("distributed", "asyncio", "tornado")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL + 1)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def run(ensemble: Ensemble, workers: int | None = None, scheduler: str | None = None, processes: bool = True,
        progress: Callable[[int], None] | None = None, started: Callable[[int, int], None] | None = None):
    """Compute the runs the store lacks; returns the ensemble's result (statistics from the store
    alone) and the stored runs, in plan order.

    ``workers``: local Dask worker processes (threads with ``processes=False``), default one per
    core; ``scheduler``: the address of an existing Dask cluster instead (its workers must see the
    store's directory). ``started(done, total)`` is called once before computing; ``progress(n)``
    as each chunk of ``n`` runs finishes.
    """
    workers = default_workers() if workers is None else workers
    if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
        raise InputError(f"must be a whole number >= 1, got {workers!r}", field="--workers")
    store = RunStore.check(ensemble.store, ensemble.study_digest)
    specs = plan(ensemble)
    stored = store.checked(specs)  # a truncated or corrupt run file is reported and computed again
    todo = [spec for spec in specs if spec.file_name not in stored]
    if started:
        started(len(specs) - len(todo), len(specs))
    computed = 0
    if todo:
        store.create(ensemble.study_digest, {"config": str(ensemble.config), "study": str(ensemble.study)})
        computed = _compute(RunContext.of(ensemble), todo, store, workers, scheduler, processes, progress)
    results = [store.read(spec.key, spec.digest) for spec in specs]
    return result_of(ensemble, results, computed), results
