"""Seed Table 8.1 reproduced from the models: tolerances of the acceptance, and the seed's claims.

Where we stand (package El Centro, default step): uncontrolled 4-6% low; passive-on and
clipped-optimal forces and upper-floor accelerations 16-18% low. The seed's simulation details
(integrator, record digitization, the SIMULINK damper block) are not given; the differences are
recorded in the README and the closing note rather than tuned away.
"""

import pytest

from aseismic.dissertation.chapter_7_8 import table_8_1
from aseismic.excitation import load_record
from aseismic.simulation.strategies import STRATEGIES, run_strategies
from aseismic.units import CM

DISPLACEMENTS = [f"{p}{i}" for p in "xd" for i in (1, 2, 3)]
ACCELERATIONS = ["a1", "a2", "a3"]


@pytest.fixture(scope="module")
def result():
    return table_8_1.run()


@pytest.fixture(scope="module")
def peaks(result):
    """strategy → channel → peak in the seed's units (cm, cm/s², N)."""
    return {s: {c: v / (1.0 if c == "f" else CM) for c, v in case["peaks"].items()}
            for s, case in result.data["cases"].items()}


def seed(strategy: str, channel: str) -> float:
    return table_8_1.SEED[channel][STRATEGIES.index(strategy)]


def stated(result, strategy: str, channel: str) -> float | None:
    """The tolerance the table states for a peak, as a fraction (it is in percent)."""
    row_ = next(r for r in result.tables[0].rows if r.label == table_8_1.LABELS[channel])
    percent = row_.tolerances()[STRATEGIES.index(strategy)]
    return None if percent is None else percent / 100


def test_uncontrolled_displacements_within_6_percent(result, peaks):
    for channel in ("x1", "x2", "x3"):
        assert stated(result, "none", channel) == 0.06
        assert peaks["none"][channel] == pytest.approx(seed("none", channel), rel=0.06), channel
    assert all(stated(result, "none", channel) is None for channel in ("d2", "d3", "a1", "a2", "a3"))


@pytest.mark.parametrize("strategy", ["passive-off", "passive-on", "clipped-optimal", "ideal-active"])
def test_controlled_peaks_within_the_acceptance(result, peaks, strategy):
    acceleration_tolerance = 0.50 if strategy == "ideal-active" else 0.35  # the seed gives no active weights
    for channel in DISPLACEMENTS + ["f"]:
        assert stated(result, strategy, channel) == 0.25, channel
        assert peaks[strategy][channel] == pytest.approx(seed(strategy, channel), rel=0.25), channel
    for channel in ACCELERATIONS:
        assert stated(result, strategy, channel) == acceleration_tolerance, channel
        assert peaks[strategy][channel] == pytest.approx(seed(strategy, channel), rel=acceleration_tolerance), channel


def test_clipped_optimal_beats_both_passive_cases(peaks):
    clipped, off, on = peaks["clipped-optimal"], peaks["passive-off"], peaks["passive-on"]
    assert clipped["x3"] < min(off["x3"], on["x3"])
    largest_drift = {s: max(peaks[s][f"d{i}"] for i in (1, 2, 3)) for s in peaks}
    assert largest_drift["clipped-optimal"] < min(largest_drift["passive-off"], largest_drift["passive-on"])
    assert clipped["f"] < on["f"]


def test_ideal_active_matches_the_clipped_optimal_peak_force(peaks):
    assert peaks["ideal-active"]["f"] == pytest.approx(peaks["clipped-optimal"]["f"], rel=2e-3)


def test_clipped_optimal_displacements_below_ideal_active(peaks):
    """Seed: x3 10% and the largest drift 15% smaller with the MR damper than with the active system."""
    assert peaks["clipped-optimal"]["x3"] < peaks["ideal-active"]["x3"]
    largest = {s: max(peaks[s][f"d{i}"] for i in (1, 2, 3)) for s in ("clipped-optimal", "ideal-active")}
    assert largest["clipped-optimal"] < largest["ideal-active"]


def test_table_json_layout(result):
    table = result.tables[0].to_json()
    assert table["table"] == "8.1"
    assert table["columns"] == ["Uncontrolled", "Passive-Off", "Passive-On", "Clipped-Optimal", "Ideal Active"]
    labels = [row["label"] for row in table["rows"]]
    assert labels[:3] == ["x1 (cm)", "x2 (cm)", "x3 (cm)"] and labels[-1] == "f (N)"
    force = table["rows"][-1]
    assert force["values"][0] is None and force["seed"][0] is None
    assert all(len(row["values"]) == len(row["seed"]) == 5 for row in table["rows"])


def test_figures_and_provenance(result):
    assert set(result.figures) == {"figure-8.5", "figure-8.6"}
    assert result.provenance["record"] == "el-centro"
    assert result.provenance["time_scale"] == 5.0


def test_peknold_record_uncontrolled_within_4_percent(peknold_path):
    record = load_record(peknold_path, dt=0.02, units="g")
    setup = table_8_1.setup(table_8_1.Options(record=record))
    response = run_strategies(setup, ["none"])["none"].response
    for channel in ("x1", "x2", "x3"):
        assert response.peaks([channel])[channel] / CM == pytest.approx(seed("none", channel), rel=0.04), channel


def test_el_centro_spacing_of_0_01_s_is_what_reproduces_the_uncontrolled_row():
    """The record's file says dt = 0.02 s; read that way the uncontrolled x3 would be ~80% above the seed."""
    from aseismic.excitation import GroundMotion, el_centro

    corrected = el_centro()
    as_labelled = GroundMotion("el-centro-as-labelled", 0.02, corrected.acceleration)
    x3 = {}
    for name, record in (("0.01", corrected), ("0.02", as_labelled)):
        setup = table_8_1.setup(table_8_1.Options(record=record))
        x3[name] = run_strategies(setup, ["none"])["none"].response.peaks(["x3"])["x3"] / CM
    assert x3["0.01"] == pytest.approx(seed("none", "x3"), rel=0.06)
    assert x3["0.02"] > 1.5 * seed("none", "x3")
