"""Shared fixtures: where the shared data live (``$ASEISMIC_SHARED`` or shared/ beside the repo)."""

import os
from pathlib import Path

import pytest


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
