"""The chapter 4 experiment: the active bracing rig's procedure (seed 4.2–4.4, Table 4.1)."""

from __future__ import annotations

from aseismic.dissertation.chapter_4.rig import bracing_experiment
from aseismic.dissertation.study import shared_experiment
from aseismic.lab.experiment import DesignSpec, ExperimentSpec

__all__ = ["result", "spec"]


def spec() -> ExperimentSpec:
    """The chapter 4 experiment on :func:`~aseismic.dissertation.chapter_4.rig.notre_dame_bracing` (seed 4.2–4.4,
    Table 4.1): the rig's calibration (:func:`~aseismic.dissertation.chapter_4.rig.bracing_experiment`: the attached
    oil-column peak at 41.5 Hz and the uncontrolled rms ẍa3 of 232.0 cm/s²); one design with equal
    weights on ẍa1–ẍa3, measurements x_p, ẍa1–ẍa3 and f, its authority calibrated to the controlled
    rms force of 167 N.

    Returns
    -------
    ExperimentSpec
        The procedure, for :func:`~aseismic.lab.experiment.run_experiment`.
    """
    design = DesignSpec("Controlled", weights={"a1": 1.0, "a2": 1.0, "a3": 1.0}, target=("f", 167.0))
    return bracing_experiment((design,))


result = shared_experiment(spec)
