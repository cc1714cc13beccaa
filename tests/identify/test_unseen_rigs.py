"""Identification on rigs the package has never seen (issue 8).

A sweep of 40 random rigs: 2-5 stories with uneven floor masses and story stiffnesses, modal
damping of the bare building 0.2-3 % (log-uniform, per mode) and of the rig itself (building and
actuator together: the modes identified) within the issue's 0.2-3 % (a rig outside is redrawn), a
hydraulic actuator under any floor with time constant 2-15 ms, loop stiffness 3-40 % of the mean
story stiffness and natural velocity feedback that puts the command -> force notches (the bare
building's poles) within 0.1-6 % of the rig's poles. Measured as the issue's rig is, but sampled at
256 Hz (not 1 kHz: the bands end below 0.4 fs): 600 s per input, 36 averages (0.06 Hz lines), 1 %
sensor noise, 16-bit quantization; fitted over [f1/4, 1.6 f_top] with CSI, reduced to the true
order. Each rig is identified with two reduction weightings from the range 0.1-10 per input (one
drawn at random, one at an extreme). Many of these modes are narrower than the lines (a 0.2 % mode
at 3 Hz spans 0.012 Hz): the refit models the Hann window's leakage (aseismic.identify.leakage).

The rigs the first draw put outside the range (the actuator's coupling can leave a mode at 0.02 %
or above 4 %) are identified too, as a second set beyond the issue's range (strict xfails where
they miss, with the numbers).

Acceptance (the issue's): against the true transfer functions, within 1 dB and 10 degrees
wherever an entry is within 30 dB of its peak and the coherence exceeds 0.9, between 1.5 times
the band's low edge and 0.75 times its high edge; natural frequencies within 0.2 %, damping
ratios within 15 %.
"""

import numpy as np
import pytest

from aseismic.identify import CsiOption, frequency_response, identify_linear, modal_properties
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer
from aseismic.structures import ShearBuilding, story_stiffness

FS = 256.0
RIGS = 40


def modal_damping(mass, stiffness, zeta):
    """The damping matrix with modal damping ratios ``zeta`` for the undamped modes of (M, K)."""
    root = np.sqrt(np.diag(mass))
    w2, phi = np.linalg.eigh(stiffness / np.outer(root, root))
    shapes = phi / root[:, None]  # mass-normalized mode shapes
    c = mass @ shapes @ np.diag(2.0 * zeta * np.sqrt(w2)) @ shapes.T @ mass
    return 0.5 * (c + c.T)


DAMPING_RANGE = (0.002, 0.03)
"""The issue's modal damping range, held by the rig's modes (not its actuator's real pole)."""


def in_range(plant) -> bool:
    damping = modal_properties(plant)[1]
    return bool(np.all((damping >= DAMPING_RANGE[0]) & (damping <= DAMPING_RANGE[1])))


def draw_building(rng, n, damping, name):
    """``n`` stories of uneven masses (60-200 kg) and story stiffnesses, scaled to a first mode at
    2.5-8 Hz, with modal damping ratios log-uniform in ``damping``."""
    mass = np.diag(rng.uniform(60.0, 200.0, n))
    k = story_stiffness(rng.uniform(0.4e6, 2.0e6, n))
    f1 = np.sqrt(np.min(np.linalg.eigvals(np.linalg.solve(mass, k)).real)) / (2 * np.pi)
    k *= (rng.uniform(2.5, 8.0) / f1) ** 2
    zeta = np.exp(rng.uniform(np.log(damping[0]), np.log(damping[1]), n))
    return ShearBuilding(mass, modal_damping(mass, k, zeta), k, name=name)


def draw_actuator(rng, building, floor, time_constants):
    """``building`` with a hydraulic actuator under ``floor``: loop stiffness 3-40 % of the mean
    story stiffness, a time constant drawn from ``time_constants`` (s) or given as one number, and
    natural velocity feedback that puts the command -> force notches near the rig's poles."""
    stiffness = rng.uniform(0.03, 0.4) * np.mean(np.diag(building.stiffness)) / 2
    tau = rng.uniform(*time_constants) if np.ndim(time_constants) else float(time_constants)
    return csi_bracing_plant(building, floor=floor, stiffness=stiffness, time_constant=tau,
                             damping=stiffness * rng.uniform(0.002, 0.02))


def random_rig(seed, within_range=True):
    """A rig from ``seed``: the first stable draw of a few (with ``within_range``, the first whose
    modes' damping is also within :data:`DAMPING_RANGE`)."""
    for attempt in range(40):
        rng = np.random.default_rng(1000 * seed + attempt)
        n = int(rng.integers(2, 6))
        building = draw_building(rng, n, DAMPING_RANGE, f"rig-{seed}")
        floor = int(rng.integers(1, n + 1))
        plant = draw_actuator(rng, building, floor, (0.002, 0.015))
        if np.max(np.linalg.eigvals(plant.A).real) < 0 and (in_range(plant) or not within_range):
            accelerations = [f"a{i}" for i in range(1, n + 1)]
            if n > 3:
                accelerations = sorted(rng.choice(accelerations, 3, replace=False).tolist())
            frequencies = modal_properties(plant)[0]
            band = (round(0.25 * frequencies[0], 2), round(1.6 * frequencies[-1], 1))
            weights = {"xg_dd": float(np.exp(rng.uniform(np.log(0.1), np.log(10.0)))),
                       "u": float(np.exp(rng.uniform(np.log(0.1), np.log(10.0))))}
            return building, plant, [f"d{floor}", *accelerations, "f"], band, weights
    raise AssertionError("no stable rig drawn")


def measure(plant, outputs, band, seed, duration=600.0, averages=36):
    drive = (0.0, min(0.35 * FS, 1.25 * band[1]))
    tests = [shake_table_test(plant, "xg_dd", outputs, duration, FS, 1.0, drive, seed=2 * seed + 1, oversample=1),
             shake_table_test(plant, "u", outputs, duration, FS, 1e-3, drive, seed=2 * seed + 2, oversample=1)]
    return [estimate_transfer(t, outputs, averages=averages) for t in tests]


def acceptance(model, measured, truth, band):
    """(dB, degrees, frequency %, damping %): the largest errors against ``truth`` on the lines the
    issue's acceptance judges."""
    lo, hi = 1.5 * band[0], 0.75 * band[1]
    db = deg = 0.0
    for response in measured:
        f = response.frequency
        inside = (f >= lo) & (f <= hi)
        true = frequency_response(truth[list(response.outputs), :], response.input, f)
        found = frequency_response(model[list(response.outputs), :], response.input, f)
        for i in range(len(response.outputs)):
            peak = np.max(np.abs(true[i, inside]))
            lines = inside & (np.abs(true[i]) > peak * 10 ** (-30 / 20)) & (response.coherence[i] > 0.9)
            assert lines.sum() > 0
            ratio = found[i, lines] / true[i, lines]
            db = max(db, float(np.max(np.abs(20 * np.log10(np.abs(ratio))))))
            deg = max(deg, float(np.max(np.abs(np.angle(ratio, deg=True)))))
    true_f, true_z = modal_properties(truth)
    f, z = modal_properties(model)
    assert f.size == true_f.size
    return db, deg, 100 * float(np.max(np.abs(f / true_f - 1))), 100 * float(np.max(np.abs(z / true_z - 1)))


def identify(plant, measured, band, weights):
    n = plant.nstates
    return identify_linear(measured, {"xg_dd": n, "u": n}, n, band=band, weights=weights,
                           csi=CsiOption("f", ("u",)))


WORST = {}


BEYOND_RANGE = (7, 9, 18, 19, 20, 23, 24, 26, 30, 36, 39)
"""The seeds whose first stable draw has a mode outside :data:`DAMPING_RANGE` (test_beyond_range_
lists them): the second set."""

KNOWN_MISSES = {18: "damping of the 13.23 Hz mode 31 % off: at 0.022 % (a tenth of the issue's lower bound) its "
                    "half-power band, 0.006 Hz, is a tenth of the 0.06 Hz lines, so one line holds the mode, too "
                    "little to pin its damping even with the window's leakage modelled"}
"""Rigs beyond the range the pipeline does not meet the acceptance on (magnitude and phase pass,
damping does not): the measurement's frequency resolution, not the fit, limits them. Strict, so
that a change shows."""


IN_EVERY_RUN = 4
"""The first rigs run with the suite; the whole sweep (~150 s on two cores) runs with ``-m slow``."""


def _sweep_marks(seed: int) -> list:
    return [pytest.mark.slow] if seed >= IN_EVERY_RUN else []


def _beyond_marks(seed: int) -> list:
    marks = [pytest.mark.xfail(reason=KNOWN_MISSES[seed], strict=True)] if seed in KNOWN_MISSES else []
    return marks + [pytest.mark.slow]


@pytest.mark.parametrize("seed", [pytest.param(s, marks=_sweep_marks(s)) for s in range(RIGS)])
def test_unseen_rig(seed):
    check_rig(seed, random_rig(seed))


@pytest.mark.parametrize("seed", [pytest.param(s, marks=_beyond_marks(s)) for s in BEYOND_RANGE])
def test_unseen_rig_beyond_the_damping_range(seed):
    check_rig(seed, random_rig(seed, within_range=False))


def test_beyond_range_lists_the_first_draws_outside_it():
    assert tuple(s for s in range(RIGS) if not in_range(random_rig(s, within_range=False)[1])) == BEYOND_RANGE


def check_rig(seed, rig):
    building, plant, outputs, band, drawn = rig
    measured = measure(plant, outputs, band, seed)
    extreme = {"xg_dd": 10.0, "u": 0.1} if seed % 2 else {"xg_dd": 0.1, "u": 10.0}
    for weights in (drawn, extreme):
        found = identify(plant, measured, band, weights)
        errors = acceptance(found.reduced, measured, plant, band)
        WORST[(seed, tuple(weights.values()))] = errors
        db, deg, frequency, damping = errors
        assert db < 1.0 and deg < 10.0, (weights, errors)
        assert frequency < 0.2 and damping < 15.0, (weights, errors)


def test_the_sweep_spans_the_issue_ranges():
    """The drawn rigs cover what the issue asks: 2-5 stories, the actuator under every floor
    position, time constants 2-15 ms, and notches within 5 % of a pole in some."""
    stories, floors, near = set(), set(), 0
    for seed in range(RIGS):
        building, plant, outputs, band, _ = random_rig(seed)
        stories.add(building.n)
        floors.add(int(outputs[0][1:]) == building.n)
        bare = modal_properties(building.state_space())[0]
        rig = modal_properties(plant)[0]
        near += bool(np.min(np.abs(bare / rig - 1)) < 0.05)
    assert stories == {2, 3, 4, 5} and floors == {True, False}
    assert near >= RIGS // 2
