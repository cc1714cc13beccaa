"""The Table 7.2 model against measured data of the prototype damper (random motion and voltage).

Uses ``shared/data/mr-damper/ranran_50.csv`` when present (see its README), else skips.
"""

import numpy as np
import pytest
from conftest import shared_file

from aseismic.devices import preset, simulate_prescribed
from aseismic.identify import error_norms
from aseismic.units import CM


@pytest.fixture(scope="module")
def record():
    # the header has a trailing comma
    table = np.genfromtxt(shared_file("mr-damper", "ranran_50.csv"), delimiter=",", names=True)
    fs = float(table["fs"][0])
    # the t column is rounded to 0.1 ms; the samples are uniform at fs
    time = np.arange(table.size) / fs
    return dict(
        time=time,
        displacement=table["D"] * CM,
        velocity=table["V"] * CM,
        voltage=np.maximum(table["Y"], 0.0),  # the current driver makes no negative current
        force=table["F"],
    )


def test_table_7_2_predicts_measured_force(record):
    """E_t ~ 0.237 over the full 24.6 s record (0.229 if the model's mean force is matched to the
    measured mean); the accumulator offset k1 (x - x0) of Table 7.2 is kept as it is."""
    result = simulate_prescribed(
        preset("table-7.2"), record["time"], record["displacement"], record["voltage"], velocity=record["velocity"]
    )
    norms = error_norms(record["time"], record["force"], result.force, record["displacement"], record["velocity"])
    assert 0.15 < norms.E_t < 0.3, norms
    assert norms.E_x < norms.E_t
    assert result.step < 3e-5  # 0.6 m/s needs tens of microseconds (data README)
