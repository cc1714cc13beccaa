"""The chapter 5 experiment: the NCEER tendon rig's procedure (seed 5.2–5.4, Tables 5.1–5.5)."""

from __future__ import annotations

from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.dissertation.chapter_5.rig import TEST_BAND_HZ, TEST_DRIFT, TEST_PERIOD_S, nceer_tendon
from aseismic.dissertation.study import shared_experiment
from aseismic.excitation import el_centro
from aseismic.lab.experiment import (
    BroadbandTest,
    DesignSpec,
    EarthquakeTest,
    ExperimentSpec,
    IdentificationPlan,
    LoopGainRule,
    RollOff,
)
from aseismic.signals import GROUND_ACCELERATION
from aseismic.units import INCH

__all__ = ["TENDON_ROLLOFF", "TENDON_STROKE_WEIGHT", "result", "spec"]

TENDON_STROKE_WEIGHT = 0.1
"""The "small weighting on the actuator displacement" of designs A and B (Table 5.1), per metre of
stroke against one per metre of floor displacement (not printed: assumed)."""
TENDON_ROLLOFF = RollOff(15.0, 30.0)
"""Every chapter 5 design rolls its effort off toward 20 Hz, where the model stops (L1392–1394: "the
techniques used to roll-off the control effort were discussed in Chapter 2"); the filter is not
printed: the effort costs 1 + 30² times more above 15 Hz (assumed; the form of chapter 6's B at the
stated 20 Hz, ×10, lets the rule stop A–D at 0.071–0.100 V, short of their printed commands, and
leaves E at its printed command unstable on the rig: docs/laboratory.md section 9)."""


def spec() -> ExperimentSpec:
    """The chapter 5 experiment on :func:`~.rig.nceer_tendon` (seed 5.2–5.4, Tables 5.1–5.5): the 0–50 Hz
    identification of both columns, 6 + 11 states reduced to 10; designs A–E of Table 5.1, each
    measuring x_a and ẍa1–ẍa3 (E also ẍg), a Kanai–Tajimi ground filter, each authority calibrated to
    its rms command of Table 5.2; A and B weight relative displacements derived from the model's
    accelerations; the −5 dB rule above 20 Hz, where the model stops (L1392); the 0–10 Hz broadband
    test at Table 5.2's uncontrolled ẍa3 (53.0 in/s²); El Centro at 2× speed and ¼ of its recorded
    amplitude (not calibrated). Uncontrolled is the tendons in place with u = 0 (L1478); the tests
    run on the rig softened by 1 % (L1460). The authority search runs the test itself (its drive and
    length): the uncontrolled level is set by a 1 %-damped peak, which a different line spacing
    samples differently (a 15 s search for a 30 s test left every command 8 % short).

    Returns
    -------
    ExperimentSpec
        The procedure, for :func:`~aseismic.lab.experiment.run_experiment`.
    """
    rig = nceer_tendon()
    mm = 1000.0  # displacements weighted per mm, so the authority search's range of r fits both kinds
    stroke = mm * TENDON_STROKE_WEIGHT / rig.sensors["x_a"].gain  # the model's x_a is in volts
    measured = ("x_a", "a1", "a2", "a3")
    ground = (2.0 * 15.6, 0.6)
    targets = {"A": 0.162, "B": 0.125, "C": 0.168, "D": 0.210, "E": 0.220}
    weights = {
        "A": {"x1": mm, "x2": mm, "x3": mm, "x_a": stroke},
        "B": {"x1": mm, "d2": {"x2": mm, "x1": -mm}, "d3": {"x3": mm, "x2": -mm}, "x_a": stroke},
        "C": {"a1": 1.0, "a2": 1.0, "a3": 1.0},
        "D": {"a3": 1.0},
        "E": {"a3": 1.0},
    }
    designs = tuple(DesignSpec(name, weights[name], (*measured, GROUND_ACCELERATION) if name == "E" else measured,
                               target=("u", targets[name]), ground_filter=ground, rolloff=TENDON_ROLLOFF)
                    for name in targets)
    identification = IdentificationPlan(fs=128.0, duration=800.0, band=(0.0, 50.0), command_rms=0.1,
                                        n_poles={GROUND_ACCELERATION: 6, "u": 11}, order=10, fit_band=(0.5, 50.0),
                                        csi=False)
    return ExperimentSpec(rig=rig, identification=identification, designs=designs, rule=LoopGainRule(above_hz=20.0),
                          test=BroadbandTest(rms=53.0 * INCH, band=TEST_BAND_HZ, channel="a3",
                                             period=TEST_PERIOD_S, settle=8.0,
                                             search_period=20.0, search_settle=8.0, search_tolerance=0.02),
                          earthquake=EarthquakeTest(el_centro(), "a3", None, speed=2.0, amplitude=0.25, period=50.0),
                          uncontrolled="zeroed", drift=TEST_DRIFT, relative_displacements=True, board=SEED_BOARD)


result = shared_experiment(spec)
