"""The timing cases of ``aseismic bench`` (:mod:`aseismic.workflows.bench`): the seed's Table 8.1
simulations, one after compilation and a batch through one parallel compiled call, the plain
fixed-step RK4 loop they are measured against (``reference/plain-rk4-clipped``), a 300-DOF FE frame
under El Centro, and chapter 3's H2/LQG design with the Lyapunov rms of its closed loop."""

from __future__ import annotations

from collections.abc import Callable

from aseismic._blas import single_threaded_blas
from aseismic.dissertation.chapter_3 import tables as chapter_3
from aseismic.dissertation.chapter_3.examples import bracing
from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.excitation import el_centro
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.simulation import modal_response
from aseismic.simulation.engine import simulate_many
from aseismic.simulation.reference import simulate_plain_rk4
from aseismic.simulation.strategies import StrategyRunner
from aseismic.structures import LinearStructure, ground_influence
from aseismic.structures.frames import plane_frame

__all__ = ["ENSEMBLE_RUNS", "cases"]

ENSEMBLE_RUNS = 64  # clipped-optimal runs per batched call


def _table_8_1_cases() -> dict[str, Callable[[], object]]:
    runner = StrategyRunner(table_8_1.setup(table_8_1.Options()))
    design = runner.design(runner.setup.regulated(), runner.setup.r)
    clipped = dict(devices=[runner.damper(ClippedOptimal(runner.setup.v_max))],
                   controller=runner.controller(design))
    s = runner.setup
    common = dict(plant=runner.plant, step=s.step, sensor_noise=s.sensor_noise, seed=s.seed,
                  output_rate=runner.output_rate(), **clipped)
    calls = iter(range(10**9))

    def ensemble():
        """The El Centro record at amplitudes 1 ± a few per mille, new ones at every call, so each
        run is assembled and integrated afresh."""
        call = next(calls)
        amplitudes = [1.0 + 1e-3 * ((call * ENSEMBLE_RUNS + k) % 97 - 48) / 48 for k in range(ENSEMBLE_RUNS)]
        return simulate_many([dict(excitation=s.excitation.scaled(a)) for a in amplitudes], **common)

    reference = {**runner.arguments(**clipped)}
    reference.pop("step")  # the plain loop's own fixed step

    return {
        "reference/plain-rk4-clipped": lambda: simulate_plain_rk4(**reference),
        "table-8.1/uncontrolled": lambda: runner.simulate(),
        "table-8.1/passive-on": lambda: runner.simulate(devices=[runner.damper(ConstantVoltage(runner.setup.v_max))]),
        "table-8.1/clipped-optimal": lambda: runner.simulate(**clipped),
        "ensemble/table-8.1-clipped": ensemble,
    }


def _lqg_lyapunov_cases() -> dict[str, Callable[[], object]]:
    """Controller 1A of Table 3.2: the H2/LQG design on the 7-state active-bracing Model 1 (two
    Riccati equations) and the rms responses of the 14-state closed loop (one Lyapunov equation),
    with OpenBLAS's default threads and with one thread (what the authority tuning uses)."""
    designer = chapter_3.Designer(bracing(), chapter_3.Options())
    channels = designer.example.channels

    def design_and_rms():
        return designer.responses(designer.closed_loop(1, "A", 1e-5), channels)

    def single_threaded():
        with single_threaded_blas():
            return design_and_rms()

    return {"chapter-3/lqg+lyapunov-14": design_and_rms, "chapter-3/lqg+lyapunov-14/one-blas-thread": single_threaded}


def _frame_cases() -> dict[str, Callable[[], object]]:
    """A 20-story, 4-bay steel frame as an FE program exports it (300 DOFs, 200 after condensing the
    massless rotations, Rayleigh damping 2 % in modes 1 and 3) under the whole El Centro record,
    every output, by the exact modal path a user takes for a linear structure."""
    frame = plane_frame(stories=20, bays=4)
    structure = LinearStructure(frame.mass, frame.stiffness, rayleigh=((1, 3), 0.02), dofs={"roof": frame.roof},
                                ground_influence=ground_influence(frame.mass.shape[0], frame.horizontal))
    plant, record = structure.state_space(), el_centro()
    return {"fe-frame-300-dofs/uncontrolled-el-centro": lambda: modal_response(plant, record)}


def cases() -> dict[str, Callable[[], object]]:
    """Every case by name (``reference/...``, ``table-8.1/...``, ``ensemble/...``, ``fe-frame-...``,
    ``chapter-3/...``): a call to time."""
    return {**_table_8_1_cases(), **_frame_cases(), **_lqg_lyapunov_cases()}
