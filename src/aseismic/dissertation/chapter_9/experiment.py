"""The chapter 9 experiment's structure identification (seed 9.2 step 1) on the MR damper rig."""

from __future__ import annotations

from aseismic.lab.experiment import IdentificationPlan
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["identification_plan"]


def identification_plan() -> IdentificationPlan:
    """The structure identification of seed 9.2 step 1 on :func:`~.rig.notre_dame_damper`: 0–50 Hz
    noise, 20 averages, each column 6 poles (three modes); the numerators' degrees follow the physics: the force
    column's accelerations 6 (a force on a floor accelerates it at once: biproper), the ground column's 5 (an
    absolute acceleration lags the table's through the frame's springs and dampers), x_d's 4 in both (a displacement
    lags a force or an acceleration by two integrations); 6 + 6 → 6 states. The fit stops at 30 Hz: above the third
    mode the torsional mode (47.8 Hz), which no 6-state model of the frame holds, shapes ẍa3's antiresonance.

    Returns
    -------
    IdentificationPlan
        The plan, for :func:`~aseismic.lab.damper_structure.identify_structure`.
    """
    return IdentificationPlan(fs=512.0, duration=200.0, band=(0.0, 50.0), ground_rms=1.0, command_rms=0.01,
                              averages=20, n_poles={GROUND_ACCELERATION: 6, "f": 6},
                              zeros={GROUND_ACCELERATION: {"x_p": 4}, "f": {"x_p": 4, "a1": 6, "a2": 6, "a3": 6}},
                              fit_band=(0.5, 30.0), order=6, csi=False,
                              force_column=True)
