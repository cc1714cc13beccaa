"""Hydraulic actuators and control–structure interaction (seed chapter 3).

A :class:`HydraulicActuator` (eqs. 3.5–3.20), or a :class:`ClosedLoopActuator` known by its
closed-loop constants, attached to a :class:`Mechanism` gives the seed's
Models 1, 2 and 3 (:func:`model_1`, :func:`model_2`, :func:`model_3`) as named ``StateSpace``
systems with inputs ``xg_dd`` and ``u`` (command). The configurations of section 3.3 are
:func:`active_bracing`, :class:`Tendons` (on any shear building's floor 1: :meth:`Tendons.mechanism`)
and :class:`MassDriver` (on its top floor: :meth:`MassDriver.mechanism`; the seed's examples are
:mod:`aseismic.dissertation.chapter_3.actuators`). The one actuator model also takes the lab's
options (a servo valve's spool lag, an analog differentiator in the velocity loop): the
laboratory's rigs are built from it (:mod:`aseismic.lab.rig`).
"""

from aseismic.actuators.configurations import MassDriver, Tendons, active_bracing, building_alone
from aseismic.actuators.csi import MODELS, csi_models, dc_force_gain, model_1, model_2, model_3
from aseismic.actuators.hydraulic import ClosedLoopActuator, ForceLaw, HydraulicActuator
from aseismic.actuators.mechanism import Mechanism
from aseismic.signals import COMMAND, FORCE

__all__ = ["COMMAND", "FORCE", "MODELS", "ClosedLoopActuator", "ForceLaw", "HydraulicActuator", "MassDriver",
           "Mechanism", "Tendons", "active_bracing", "building_alone", "csi_models", "dc_force_gain", "model_1",
           "model_2", "model_3"]
