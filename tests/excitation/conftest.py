"""Fixtures of the excitation tests: the shared data folder and an AT2 file writer."""

import numpy as np
import pytest


def at2_text(values, dt=0.01, npts=None, per_line=5, dt_text=None) -> str:
    """An AT2 file in the PEER NGA layout: 4 header lines, then 5E15.7-style rows."""
    npts = len(values) if npts is None else npts
    dt_text = f"{dt:.4f}" if dt_text is None else dt_text
    header = [
        "PEER NGA STRONG MOTION DATABASE RECORD",
        "TEST RECORD, SYNTHETIC, 180",
        "ACCELERATION TIME SERIES IN UNITS OF G",
        f"NPTS= {npts:7d}, DT= {dt_text} SEC",
    ]
    values = np.asarray(values, dtype=float)
    starts = range(0, values.size, per_line)
    rows = ["".join(f"{v:15.7E}" for v in values[i : i + per_line]) for i in starts]
    return "\n".join(header + rows) + "\n"


@pytest.fixture
def write_at2(tmp_path):
    """write_at2(values, name="rec.AT2", **at2_text options) -> path of the written file."""

    def write(values, name="rec.AT2", **options):
        path = tmp_path / name
        path.write_text(at2_text(values, **options))
        return path

    return write
