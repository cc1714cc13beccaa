"""Identification of rigs measured as the maintainers measure them (issue 26): the inputs played
by a D/A converter and held between samples (zero-order hold), the outputs sampled at the same
1 kHz instants with no filter, 0.5-100 Hz noise, 1 % sensor noise, 16 bits.

An H1 estimate of such a test reads the rig's transfer functions times the hold's
``exp(-jwT/2) sinc(wT/2)``: half a sample of delay, 10.8 degrees at 60 Hz, which a rational fit
cannot represent and absorbed into its poles and zeros (worst at the deep command -> force notches
of CSI) until the identification took the hold out (``hold="auto"``, docs/identification.md).
The kinds of rig the maintainers hold: four stories with the actuator under floor 2 (900 s, 20
averages), and two stories heavily damped (every mode at 3 % or more) with a fast actuator (2 ms)
and a band to 90 Hz. Each is identified with equal weights and with ``u`` weighted x10, and judged
as test_unseen_rigs.py judges (1 dB, 10 degrees, natural frequencies within 0.2 %, damping 15 %).
"""

import dataclasses
import functools

import numpy as np
import pytest
from test_unseen_rigs import DAMPING_RANGE, acceptance, draw_actuator, draw_building, in_range

from aseismic.identify import CsiOption, identify_linear, modal_properties
from aseismic.lab import shake_table_test
from aseismic.measure import estimate_transfer

FS = 1000.0
DRIVE = (0.5, 100.0)
KINDS = {
    # stories, actuator floor (None: drawn), damping of the bare building, actuator time constant (s),
    # duration (s), averages
    "four-story-floor-2": (4, 2, DAMPING_RANGE, (0.002, 0.015), 900.0, 20),
    "two-story-damped": (2, None, (0.03, 0.06), 0.002, 600.0, 36),
}
SEEDS = 4
IN_EVERY_RUN = 1


def held_rig(kind: str, seed: int):
    """The rig, its outputs and its fit band: the first stable draw whose modes' damping is within
    the issue's 0.2-3 % (four stories) or at 3 % or more (two stories)."""
    stories, floor, damping, tau, _, _ = KINDS[kind]
    for attempt in range(40):
        rng = np.random.default_rng([26, seed, attempt, stories])
        building = draw_building(rng, stories, damping, f"{kind}-{seed}")
        under = floor or int(rng.integers(1, stories + 1))
        plant = draw_actuator(rng, building, under, tau)
        if np.max(np.linalg.eigvals(plant.A).real) >= 0:
            continue
        frequencies, zeta = modal_properties(plant)
        if in_range(plant) if stories == 4 else np.all(zeta >= 0.03):
            top = 90.0 if stories == 2 else round(1.6 * frequencies[-1], 1)
            outputs = [f"d{under}", *(f"a{i}" for i in range(1, min(stories, 3) + 1)), "f"]
            return plant, outputs, (round(0.25 * frequencies[0], 2), top)
    raise AssertionError("no rig drawn")


@functools.cache
def measured_rig(kind: str, seed: int):
    """The rig, its outputs, its band and its measured responses (once per session)."""
    plant, outputs, band = held_rig(kind, seed)
    return plant, outputs, band, measure_held(plant, outputs, kind, seed)


def measure_held(plant, outputs, kind: str, seed: int):
    """The estimates of the two tests, from records that, like the maintainers', do not say how
    their inputs were recorded (the test bed's statement of the hold is taken off): the data decide."""
    duration, averages = KINDS[kind][4:]
    tests = [shake_table_test(plant, "xg_dd", outputs, duration, FS, 1.0, DRIVE, seed=2 * seed + 1, hold="zoh"),
             shake_table_test(plant, "u", outputs, duration, FS, 1e-3, DRIVE, seed=2 * seed + 2, hold="zoh")]
    return [estimate_transfer(dataclasses.replace(test, calibration={}), outputs, averages=averages) for test in tests]


def _marks(seed: int) -> list:
    return [pytest.mark.slow] if seed >= IN_EVERY_RUN else []


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("seed", [pytest.param(s, marks=_marks(s)) for s in range(SEEDS)])
def test_held_rig(kind, seed):
    plant, outputs, band, measured = measured_rig(kind, seed)
    n = plant.nstates
    for weights in ({"xg_dd": 1.0, "u": 1.0}, {"xg_dd": 1.0, "u": 10.0}):
        found = identify_linear(measured, {"xg_dd": n, "u": n}, n, band=band, weights=weights,
                                csi=CsiOption("f", ("u",)))
        assert found.holds == {"xg_dd": "zoh", "u": "zoh"}
        db, deg, frequency, damping = acceptance(found.reduced, measured, plant, band)
        assert db < 1.0 and deg < 10.0, (weights, db, deg)
        assert frequency < 0.2 and damping < 15.0, (weights, frequency, damping)


def test_the_hold_left_in_misses():
    """The cause, measured: on the first rig of each kind, the model fitted to the estimates as
    they are (``hold="none"``) misses the acceptance in phase and in the modes' frequencies."""
    for kind in KINDS:
        plant, outputs, band, measured = measured_rig(kind, 0)
        n = plant.nstates
        found = identify_linear(measured, {"xg_dd": n, "u": n}, n, band=band, csi=CsiOption("f", ("u",)),
                                hold="none")
        db, deg, frequency, _ = acceptance(found.reduced, measured, plant, band)
        assert db > 1.0 or deg > 10.0 or frequency > 0.2, (kind, db, deg, frequency)
