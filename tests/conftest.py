"""Shared fixtures: where the shared data live (``$ASEISMIC_SHARED`` or shared/ beside the repo)."""

import os
from pathlib import Path

import pytest

import aseismic.dissertation  # noqa: F401  (registers its presets, as its entry point does once installed)


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels():
    """Compile the closed-loop kernel of the Table 8.1 damper's model and the prescribed-motion
    kernel once, in this process, before any test starts ``aseismic`` in subprocesses: numba writes
    its cache beside the sources, and a fresh checkout would otherwise have many subprocesses
    compile the same kernels (~10 s each) at once."""
    from aseismic.devices import preset, simulate_prescribed, sinusoid
    from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
    from aseismic.excitation import el_centro
    from aseismic.semiactive import ConstantVoltage
    from aseismic.simulation import PlacedDevice, simulate
    from aseismic.simulation.engine import simulate_many

    plant = three_story_mr_benchmark().state_space({"f": 1})
    damper = preset("table-7.2").with_offset_removed()
    attached = PlacedDevice(damper, "f", "d1", "d1_dot", ConstantVoltage(2.25))
    record = el_centro().time_compressed(5)
    simulate(plant, record, devices=[attached], duration=0.01)
    simulate_many([dict(duration=0.01), dict(duration=0.02)], plant=plant, excitation=record, devices=[attached])
    motion = sinusoid(2.0, 0.01, 0.05, 1000.0)
    simulate_prescribed(damper, motion.time, motion.displacement, 1.0, velocity=motion.velocity)


def shared_dir() -> Path:
    """``$ASEISMIC_SHARED`` if set, else ``<repo>/../shared``."""
    if os.environ.get("ASEISMIC_SHARED"):
        return Path(os.environ["ASEISMIC_SHARED"])
    return (Path(__file__).resolve().parents[1] / ".." / "shared").resolve()


def shared_data_dir() -> Path:
    """The shared data: ``shared/data``."""
    return shared_dir() / "data"


def shared_file(*parts: str, folder: str = "data") -> Path:
    """A file of the shared folder's ``folder`` (data, or cases), or skip the test when it is not there."""
    path = shared_dir().joinpath(folder, *parts)
    if not path.is_file():
        pytest.skip(f"shared {folder} not found: {path}")
    return path


@pytest.fixture
def peknold_path() -> Path:
    return shared_file("elcentro_peknold.dat")


@pytest.fixture(scope="session")
def ranran_csv() -> Path:
    """The measured test of the seed's prototype MR damper."""
    return shared_file("mr-damper", "ranran_50.csv")


@pytest.fixture(scope="session")
def rig_a_script() -> Path:
    """The disclosed identification case: ``shared/cases/identify_rig_a.py``."""
    return shared_file("identify_rig_a.py", folder="cases")
