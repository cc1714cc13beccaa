"""The rig issue 8 was filed on, measured and fitted as the issue describes, meets the issue's
acceptance with both weightings it names (equal, and the command weighted 10×).

Three stories of 85 kg, stories 1.10/0.95/0.80 MN/m with dampers 60/40/30 N·s/m, a hydraulic
actuator under floor 1 (time constant 4 ms, loop stiffness 3·10⁵ N/m, natural velocity feedback
3000 N·s/m): modes 8.14/21.64/31.10 Hz at 1.4–2.5 %, a real pole at −235 rad/s. 600 s per input at
1 kHz, 1 % sensor noise, 16 bits; ``band = [1, 60]``, 36 averages, 7 + 7 poles, CSI on f, reduced to
7 states. Judged against the true transfer functions wherever an entry is within 30 dB of its peak
and the coherence exceeds 0.9, between 1.5 and 45 Hz.
"""

import numpy as np
import pytest

from aseismic.identify import CsiOption, frequency_response, identify_linear, modal_properties
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer
from aseismic.structures import ShearBuilding, story_stiffness

FS, DURATION, BAND, AVERAGES = 1000.0, 600.0, (1.0, 60.0), 36
OUTPUTS = ["d1", "a1", "a2", "a3", "f"]


@pytest.fixture(scope="module")
def rig():
    building = ShearBuilding(np.diag([85.0] * 3), story_stiffness([60.0, 40.0, 30.0]),
                             story_stiffness([1.10e6, 0.95e6, 0.80e6]), name="issue-8-rig")
    return csi_bracing_plant(building, floor=1, stiffness=3e5, time_constant=0.004, damping=3000.0)


@pytest.fixture(scope="module")
def measured(rig):
    drive = (0.0, 0.35 * FS)
    tests = [shake_table_test(rig, "xg_dd", OUTPUTS, DURATION, FS, 1.0, drive, seed=81, oversample=1),
             shake_table_test(rig, "u", OUTPUTS, DURATION, FS, 1e-3, drive, seed=82, oversample=1)]
    return [estimate_transfer(test, OUTPUTS, averages=AVERAGES) for test in tests]


def test_the_rig_is_the_issues(rig):
    frequencies, damping = modal_properties(rig)
    np.testing.assert_allclose(frequencies, [8.14, 21.64, 31.10], rtol=5e-4)
    assert np.all((damping > 0.013) & (damping < 0.025))


def worst_errors(model, measured, truth):
    db = deg = 0.0
    for response in measured:
        f = response.frequency
        inside = (f >= 1.5 * BAND[0]) & (f <= 0.75 * BAND[1])
        true = frequency_response(truth[OUTPUTS, :], response.input, f)
        found = frequency_response(model[OUTPUTS, :], response.input, f)
        for i in range(len(OUTPUTS)):
            lines = (inside & (np.abs(true[i]) > np.max(np.abs(true[i, inside])) * 10 ** (-30 / 20))
                     & (response.coherence[i] > 0.9))
            ratio = found[i, lines] / true[i, lines]
            db = max(db, float(np.max(np.abs(20 * np.log10(np.abs(ratio))))))
            deg = max(deg, float(np.max(np.abs(np.angle(ratio, deg=True)))))
    return db, deg


@pytest.mark.parametrize("weights", [{"xg_dd": 1.0, "u": 1.0}, {"xg_dd": 1.0, "u": 10.0}])
def test_meets_the_acceptance_with_both_weightings(rig, measured, weights):
    found = identify_linear(measured, {"xg_dd": 7, "u": 7}, 7, band=BAND, weights=weights,
                            csi=CsiOption("f", ("u",)))
    db, deg = worst_errors(found.reduced, measured, rig)
    assert db < 1.0 and deg < 10.0, (db, deg)
    true_f, true_z = modal_properties(rig)
    f, z = modal_properties(found.reduced)
    assert np.max(np.abs(f / true_f - 1)) < 0.002 and np.max(np.abs(z / true_z - 1)) < 0.15, (f, z)
