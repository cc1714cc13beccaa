"""Shared fixtures: where the shared data live (``$ASEISMIC_SHARED`` or shared/ beside the repo)."""

import os
from pathlib import Path

import numpy as np
import pytest


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels():
    """Compile the closed-loop kernel of the Table 8.1 damper's model and the prescribed-motion
    kernel once, in this process, before any test starts ``aseismic`` in subprocesses: numba writes
    its cache beside the sources, and a fresh checkout would otherwise have many subprocesses
    compile the same kernels (~10 s each) at once."""
    from aseismic.devices import preset, simulate_prescribed, sinusoid
    from aseismic.excitation import el_centro
    from aseismic.semiactive import ConstantVoltage
    from aseismic.simulate import Attachment, simulate
    from aseismic.simulate.engine import simulate_many
    from aseismic.structures import three_story_mr_benchmark

    plant = three_story_mr_benchmark().state_space({"f": 1})
    damper = preset("table-7.2").with_offset_removed()
    attached = Attachment(damper, "f", "d1", "d1_dot", ConstantVoltage(2.25))
    record = el_centro().time_compressed(5)
    simulate(plant, record, devices=[attached], duration=0.01)
    simulate_many([dict(duration=0.01), dict(duration=0.02)], plant=plant, excitation=record, devices=[attached])
    motion = sinusoid(2.0, 0.01, 0.05, 1000.0)
    simulate_prescribed(damper, motion.time, motion.displacement, 1.0, velocity=motion.velocity)


def shared_data_dir() -> Path:
    """``$ASEISMIC_SHARED/data`` if set, else ``<repo>/../shared/data``."""
    if os.environ.get("ASEISMIC_SHARED"):
        return Path(os.environ["ASEISMIC_SHARED"]) / "data"
    return (Path(__file__).resolve().parents[1] / ".." / "shared" / "data").resolve()


def shared_file(*parts: str) -> Path:
    """A file of the shared data, or skip the test when it is not there."""
    path = shared_data_dir().joinpath(*parts)
    if not path.is_file():
        pytest.skip(f"shared data not found: {path}")
    return path


@pytest.fixture
def peknold_path() -> Path:
    return shared_file("elcentro_peknold.dat")


@pytest.fixture(scope="session")
def ranran_csv() -> Path:
    """The measured test of the seed's prototype MR damper."""
    return shared_file("mr-damper", "ranran_50.csv")


ONSET_CLASSES = ("burst", "step", "flat", "derivative", "saturated")
FAULT_SAMPLES = 479  # the onset's 250 samples (83 ms at 3004.8 Hz) and the load cell's 229 at its rail


def with_fault(channels: dict, onset: int, classes=("burst", "step", "flat", "saturated")) -> dict:
    """Issue 24's fault of the second measured damper test, from sample ``onset`` of ``channels``
    (SI: ``x`` m, ``xdot`` m/s, ``f`` N; others carried) for FAULT_SAMPLES samples, the record
    cut there: ``burst``, the velocity to 15 times its rms within 5 samples and back over 15;
    ``step``, the displacement up by 1.5 cm within 9 samples; ``flat``, the displacement held and
    the velocity at 0 while the force swings by ±2 kN at 40 Hz (250 samples from the onset);
    ``derivative``, the velocity three times what the displacement does for 150 samples;
    ``saturated``, the load cell at 4545.45 N for the 229 samples after the swing."""
    end = onset + FAULT_SAMPLES
    out = {name: np.array(values[:end], dtype=float) for name, values in channels.items()}
    x, v, f = out["x"], out["xdot"], out["f"]
    if x.size < end:
        raise ValueError("the record is too short for the fault")
    rms = float(np.sqrt(np.mean(v[:onset] ** 2)))
    if "burst" in classes:
        v[onset:onset + 15] = 15 * rms * np.sin(np.pi * np.arange(15) / 15)
    if "step" in classes:
        x[onset:] += 0.015 * np.clip(np.arange(end - onset) / 9, 0.0, 1.0)
    if "derivative" in classes:
        v[onset:onset + 150] *= 3.0
    if "flat" in classes:
        x[onset + 9:onset + 250] = x[onset + 9]
        v[onset + 15:onset + 250] = 0.0
        f[onset + 9:onset + 250] = 2000.0 * np.sin(2 * np.pi * 40.0 * np.arange(241) / 3004.8)
    if "saturated" in classes:
        f[onset + 250:end] = 4545.45
    return out
