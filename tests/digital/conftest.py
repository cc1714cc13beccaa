"""The chapter 8 LQG controller (eqs. 8.8–8.13) the digital tests emulate, export and run."""

import pytest

from aseismic.design import lqg_controller
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark


@pytest.fixture(scope="module")
def chapter_8():
    plant = three_story_mr_benchmark().state_space({"f": 1})
    return lqg_controller(plant, measurements=["a1", "a2", "a3", "d1"], control="f", disturbance="xg_dd",
                          weights={"a3": 1.0}, control_weight=1e-17, noise_ratio=50.0).controller
