"""Acceptance of the linear identification (issue 4): simulated tests of a known structure plus
actuator with CSI, 2 inputs and 5 outputs as in the seed's chapter 4, 600 s of band-limited white
noise per test, 1 % rms sensor noise, 16-bit quantization. The reduced model (order that of the
true model, from a stack of twice that; balanced truncation, then refitted to the measurements)
must match the true transfer functions within 1 dB and 10 degrees over the band wherever the
coherence exceeds 0.9, natural frequencies within 0.5 %, damping ratios within 20 %."""

import numpy as np
import pytest

from aseismic.dissertation.chapter_7_8.structure import three_story_mr_benchmark
from aseismic.identify import CsiOption, identify_linear, modal_properties, response_errors
from aseismic.identify.refit import weighted_error
from aseismic.lab import csi_bracing_plant, shake_table_test
from aseismic.measure import estimate_transfer
from aseismic.structures import ShearBuilding, story_stiffness

FS = 256.0


def identify(plant, outputs, duration, band, order, averages=36, csi=True, poles=None):
    n = plant.nstates
    tests = [shake_table_test(plant, "xg_dd", outputs, duration, FS, 1.0, (0.0, 50.0), seed=11),
             shake_table_test(plant, "u", outputs, duration, FS, 1e-3, (0.0, 50.0), seed=12)]
    measured = [estimate_transfer(t, outputs, averages=averages, overlap=0.5) for t in tests]
    option = CsiOption("f", ("u",), n - 1) if csi else None
    found = identify_linear(measured, poles or {"xg_dd": n, "u": n}, order, zeros=n - 1, band=band, csi=option)
    return found, measured


def check(plant, found, measured, band):
    for response in measured:
        errors = response_errors(found.reduced, response, band, 0.9, truth=plant)
        for output, e in errors.items():
            assert e["lines"] > 50, (response.input, output)
            assert e["max_magnitude_db"] < 1.0, (response.input, output, e)
            assert e["max_phase_deg"] < 10.0, (response.input, output, e)
    true_f, true_z = modal_properties(plant)
    f, z = modal_properties(found.reduced)
    assert f.size == true_f.size
    np.testing.assert_allclose(f, true_f, rtol=0.005)
    np.testing.assert_allclose(z, true_z, rtol=0.20)


def test_chapter_4_setup_at_the_acceptance_settings():
    plant = csi_bracing_plant(three_story_mr_benchmark())
    outputs = ["x1", "a1", "a2", "a3", "f"]
    found, measured = identify(plant, outputs, 600.0, (0.5, 40.0), plant.nstates)
    assert found.full.nstates == 2 * plant.nstates and found.reduced.nstates == plant.nstates
    assert found.refit and found.truncated.nstates == plant.nstates
    check(plant, found, measured, (0.5, 40.0))
    # the CSI zeros of u -> f are the structure's poles
    structure = modal_properties(three_story_mr_benchmark().state_space())
    np.testing.assert_allclose(modal_properties(found.fits["u"].zeros("f"))[0], structure[0], rtol=0.002)


@pytest.mark.parametrize("stories, floor, duration", [(2, 2, 300.0), (2, 2, 600.0), (4, 1, 300.0), (4, 1, 600.0)])
def test_other_structures_and_orders(stories, floor, duration):
    """Two- and four-story buildings (orders 5 and 9), the actuator under another floor."""
    mass = np.full(stories, 150.0)
    k = 8e5 * (np.diag([2.0] * (stories - 1) + [1.0]) - np.eye(stories, k=1) - np.eye(stories, k=-1))
    building = ShearBuilding(mass, 1e-3 * k + 0.5 * np.diag(mass), k, name=f"{stories}-story")
    plant = csi_bracing_plant(building, floor=floor, stiffness=8e4, time_constant=0.008, damping=1.2e3)
    outputs = [f"d{floor}", *(f"a{i}" for i in range(1, stories + 1)), "f"]
    top = 1.4 * building.natural_frequencies_hz()[-1]
    found, measured = identify(plant, outputs, duration, (0.5, top), plant.nstates)
    check(plant, found, measured, (0.5, top))


def story_building(masses, stiffnesses, alpha, beta, name):
    """A shear building from floor masses (kg) and story stiffnesses (N/m), ground up, with Rayleigh
    damping ``alpha M + beta K``."""
    k = story_stiffness(stiffnesses)
    return ShearBuilding(np.diag(masses), alpha * np.diag(masses) + beta * k, k, name=name)


@pytest.mark.parametrize("masses, stiffnesses, alpha, beta, floor, actuator, outputs", [
    # the actuator near a node of mode 2 (10.4 Hz): the command column hardly sees it, and the
    # balanced truncation alone moves it by 0.5 % and misses by 2.8 dB
    ([153.0, 157.0, 91.0, 84.0], [6.2e5, 6.4e5, 6.7e5, 3.7e5], 0.35, 4.2e-4, 2, (1.44e5, 0.0103, 1.64e3),
     ["d2", "a2", "a3", "a4", "f"]),
    # five stories, 11 states (the truncation alone: 1.2 dB off on ground -> a3)
    ([120.0, 120.0, 110.0, 100.0, 90.0], [1.5e6, 1.3e6, 1.1e6, 9e5, 7e5], 0.3, 8e-4, 2, (1e5, 0.008, 1.5e3),
     ["d2", "a1", "a3", "a5", "f"]),
], ids=["4-story-node", "5-story"])
def test_structures_of_the_sweep(masses, stiffnesses, alpha, beta, floor, actuator, outputs):
    """Two of the cases swept when the refit went in (uneven masses and stiffnesses), at 300 s."""
    building = story_building(masses, stiffnesses, alpha, beta, f"{len(masses)}-story")
    stiffness, time_constant, damping = actuator
    plant = csi_bracing_plant(building, floor=floor, stiffness=stiffness, time_constant=time_constant,
                              damping=damping)
    band = (0.5, 1.4 * building.natural_frequencies_hz()[-1])
    found, measured = identify(plant, outputs, 300.0, band, plant.nstates)
    check(plant, found, measured, band)
    assert weighted_error(found.reduced, measured, found.band) < weighted_error(found.truncated, measured, found.band)
