"""The chapter 6 experiment: the active mass driver rig's procedure (seed 6.2–6.4, Tables 6.2–6.3)."""

from __future__ import annotations

from aseismic.dissertation.chapter_2.board import SEED_BOARD
from aseismic.dissertation.chapter_6.rig import notre_dame_amd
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

__all__ = ["result", "spec"]


def spec() -> ExperimentSpec:
    """The chapter 6 experiment on :func:`~.rig.notre_dame_amd` (seed 6.2–6.4, Tables 6.2–6.3): the
    0–100 Hz identification, 10 + 14 states reduced to 14; controllers A and B, equal weights on ẍa2 and ẍa3,
    measurements ẍam and ẍa1–ẍa3, B with the control effort rolled off above 35 Hz, each authority calibrated to its
    rms command of Table 6.2; the −5 dB rule above 35 Hz; the 0–50 Hz broadband test at the level of Table 6.2's
    uncontrolled ẍa3 (76.0 in/s²); El Centro at 5× speed at the amplitude of the uncontrolled peak ẍa3 that Table
    6.3's percentages imply (274 in/s²). Uncontrolled is the mass driver in place with the command at zero (L1886).

    Returns
    -------
    ExperimentSpec
        The procedure, for :func:`~aseismic.lab.experiment.run_experiment`.
    """
    weights, measurements = {"a2": 1.0, "a3": 1.0}, ("a_m", "a1", "a2", "a3")
    ground = (5.0 * 15.6, 0.6)
    designs = (DesignSpec("Controller A", weights, measurements, target=("u", 0.057), ground_filter=ground),
               DesignSpec("Controller B", weights, measurements, target=("u", 0.055), rolloff=RollOff(35.0, 10.0),
                          ground_filter=ground))
    identification = IdentificationPlan(band=(0.0, 100.0), n_poles={GROUND_ACCELERATION: 10, "u": 14}, order=14,
                                        fit_band=(2.0, 80.0), csi=False)
    return ExperimentSpec(rig=notre_dame_amd(), identification=identification, designs=designs,
                          rule=LoopGainRule(above_hz=35.0), test=BroadbandTest(rms=76.0 * INCH, band=(0.0, 50.0),
                                                                               channel="a3"),
                          earthquake=EarthquakeTest(el_centro(), "a3", 274.0 * INCH, speed=5.0),
                          uncontrolled="zeroed", board=SEED_BOARD)


result = shared_experiment(spec)
