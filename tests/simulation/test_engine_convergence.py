"""Order of convergence of the closed-loop engine's predictor-corrector in the sub-step."""

import numpy as np
import pytest

from aseismic.devices import preset
from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.excitation import el_centro
from aseismic.semiactive import ConstantVoltage
from aseismic.simulation import PlacedDevice, simulate


def observed_orders(errors) -> np.ndarray:
    """log2 of the error ratios when the step is halved."""
    errors = np.asarray(errors)
    return np.log2(errors[:-1] / errors[1:])


@pytest.mark.parametrize("name", ["bouc-wen-1.5v", "table-7.2"])
def test_predictor_corrector_converges_at_second_order(name):
    """An MR damper under the first floor, the first second of the 5x El Centro record: halving
    the step divides the error of x3 and of the damper force by 2^2.

    Every step divides the record's sample interval (4 ms), so the plant's first-order hold is exact
    for the excitation and the error is the device coupling's; the devices' own RK4 error is of
    fourth order and far smaller. Reference: 16 times finer than the finest step tested.
    """
    plant = three_story_mr_benchmark().state_space({"f": 1})
    record = el_centro().time_compressed(5)
    model = preset(name)
    if name == "table-7.2":
        model = model.with_offset_removed()
    damper = PlacedDevice(model, "f", "d1", "d1_dot", ConstantVoltage(1.5))

    def run(step):
        response = simulate(plant, record, devices=[damper], step=step, duration=1.0)
        return response["x3"], response["f"]

    base = 1e-3
    reference = run(base / 128)
    runs = [run(base / n) for n in (1, 2, 4, 8)]
    for k, channel in enumerate(("x3", "f")):
        errors = [np.max(np.abs(result[k] - reference[k])) for result in runs]
        orders = observed_orders(errors)
        assert np.all(np.abs(orders - 2.0) < 0.15), (channel, orders)
