"""The measured MR damper test of the shared data (``$ASEISMIC_SHARED`` or shared/ beside the repo)."""

import os
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def ranran_csv() -> Path:
    root = Path(os.environ["ASEISMIC_SHARED"]) if os.environ.get("ASEISMIC_SHARED") else \
        Path(__file__).resolve().parents[2] / ".." / "shared"
    path = (root / "data" / "mr-damper" / "ranran_50.csv").resolve()
    if not path.is_file():
        pytest.skip(f"shared data not found: {path}")
    return path
